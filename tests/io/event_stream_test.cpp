// The live event line format: a dataset written as events and parsed back gives its odometry
// and detections exactly; malformed lines are errors naming their line, and the parser goes
// on after one; detection rows group into images.

#include "camnet/io/event_stream.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "camnet/config/config_error.h"
#include "dataset_test_util.h"

namespace camnet {
namespace {

std::vector<StreamEvent> ParseAll(const std::string& text) {
  EventStreamParser parser("test");
  std::vector<StreamEvent> events;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) parser.Line(line, &events);
  parser.Finish(&events);
  return events;
}

// The message of the ConfigError `text` raises (fails the test when none).
std::string ErrorOf(const std::string& text) {
  try {
    ParseAll(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

TEST(EventStream, ADatasetRoundTripsThroughItsEvents) {
  Dataset d = testing::MakeSyntheticDataset(7);
  std::ostringstream out;
  WriteDatasetEvents(d, "data", false, out);
  const std::vector<StreamEvent> events = ParseAll(out.str());
  std::vector<OdometryRecord> odometry;
  std::vector<ImageObservation> detections;
  std::int64_t t_prev = -1;
  for (const StreamEvent& e : events) {
    const std::int64_t t =
        e.kind == StreamEvent::Kind::kOdometry ? e.odometry.t_ns : e.detections.t_ns;
    EXPECT_GE(t, t_prev);
    t_prev = t;
    if (e.kind == StreamEvent::Kind::kOdometry) odometry.push_back(e.odometry);
    if (e.kind == StreamEvent::Kind::kDetections) detections.push_back(e.detections);
  }
  ASSERT_EQ(odometry.size(), d.odometry.size());
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    EXPECT_EQ(odometry[i].t_ns, d.odometry[i].t_ns);
    EXPECT_EQ(odometry[i].increment.x, d.odometry[i].increment.x);  // bit for bit
    EXPECT_EQ(odometry[i].increment.theta, d.odometry[i].increment.theta);
  }
  std::vector<ImageObservation> expected;
  for (const ImageObservation& obs : *d.detections) {
    if (!obs.tags.empty()) expected.push_back(obs);  // an image without tags has no rows
  }
  // Events come by time, then camera.
  std::stable_sort(expected.begin(), expected.end(),
                   [](const ImageObservation& a, const ImageObservation& b) {
                     return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.cam < b.cam;
                   });
  ASSERT_EQ(detections.size(), expected.size());
  for (std::size_t i = 0; i < detections.size(); ++i) {
    EXPECT_EQ(detections[i].cam, expected[i].cam);
    EXPECT_EQ(detections[i].t_ns, expected[i].t_ns);
    ASSERT_EQ(detections[i].tags.size(), expected[i].tags.size());
    for (std::size_t t = 0; t < detections[i].tags.size(); ++t) {
      EXPECT_EQ(detections[i].tags[t].tag_id, expected[i].tags[t].tag_id);
      for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(detections[i].tags[t].corners[k], expected[i].tags[t].corners[k]);
      }
    }
  }
}

TEST(EventStream, ImageEventsNameTheFilesUnderTheDataset) {
  Dataset d = testing::MakeSyntheticDataset(3);
  std::ostringstream out;
  WriteDatasetEvents(d, "data", true, out);
  int images = 0;
  for (const StreamEvent& e : ParseAll(out.str())) {
    if (e.kind != StreamEvent::Kind::kImage) continue;
    ++images;
    EXPECT_EQ(e.file.rfind("data/cam" + std::to_string(e.cam) + "/data/", 0), 0u) << e.file;
  }
  std::size_t expected = 0;
  for (const auto& [cam, records] : d.images) expected += records.size();
  EXPECT_EQ(images, static_cast<int>(expected));
}

TEST(EventStream, RowsOfOneImageGroupUntilAnotherLine) {
  const std::string text =
      "# a comment\n"
      "odometry,100,0.1,0,0\n"
      "detection,2,100,5,0,1,2\ndetection,2,100,5,1,3,4\n"
      "detection,2,100,5,2,5,6\ndetection,2,100,5,3,7,8\n"
      "\n"
      "detection,1,150,6,0,1,1\ndetection,1,150,6,1,2,2\n"
      "detection,1,150,6,2,3,3\ndetection,1,150,6,3,4,4\n"
      "map\nsolve\n";
  const std::vector<StreamEvent> e = ParseAll(text);
  ASSERT_EQ(e.size(), 5u);
  EXPECT_EQ(e[0].kind, StreamEvent::Kind::kOdometry);
  EXPECT_EQ(e[1].kind, StreamEvent::Kind::kDetections);
  EXPECT_EQ(e[1].line, 3u);
  EXPECT_EQ(e[1].detections.cam, 2);
  EXPECT_EQ(e[1].detections.tags.at(0).corners[3], Eigen::Vector2d(7, 8));
  EXPECT_EQ(e[2].detections.cam, 1);
  EXPECT_EQ(e[3].kind, StreamEvent::Kind::kMapRequest);
  EXPECT_EQ(e[4].kind, StreamEvent::Kind::kSolveRequest);
}

TEST(EventStream, BadLinesNameTheirLine) {
  EXPECT_NE(ErrorOf("odometry,1,0,0,0\nodometry,2,0,0\n").find("test:2: 'odometry' needs 4"),
            std::string::npos);
  EXPECT_NE(ErrorOf("odometry,1,0,x,0\n").find("test:1: dy: expected a finite number, got 'x'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("odometry,1,0,nan,0\n").find("test:1: dy"), std::string::npos);
  EXPECT_NE(ErrorOf("odometry,5,0,0,0\nodometry,4,0,0,0\n")
                .find("test:2: odometry at 4 ns: time "
                      "goes backwards"),
            std::string::npos);
  EXPECT_NE(ErrorOf("teleport,1\n").find("test:1: unknown event 'teleport'"), std::string::npos);
  EXPECT_NE(ErrorOf("detection,0,1,5,4,1,1\n").find("test:1: corner must be 0..3"),
            std::string::npos);
  EXPECT_NE(ErrorOf("detection,0,1,5,0,1,1\ndetection,0,1,5,0,1,1\n")
                .find("test:2: corner 0 of "
                      "tag 5 repeated"),
            std::string::npos);
  EXPECT_NE(ErrorOf("detection,0,1,5,0,1,1\nodometry,2,0,0,0\n")
                .find("test:1: tag 5 of image "
                      "(cam 0, t_ns 1) lacks "
                      "corner 1"),
            std::string::npos);
  EXPECT_NE(ErrorOf("image,0,1,\n").find("test:1: image: the file name is empty"),
            std::string::npos);
  EXPECT_NE(ErrorOf("image,-3,1,a.png\n").find("test:1: cam must be"), std::string::npos);
}

TEST(EventStream, TheParserGoesOnAfterABadLine) {
  EventStreamParser parser("test");
  std::vector<StreamEvent> events;
  parser.Line("odometry,1,0,0,0", &events);
  EXPECT_THROW(parser.Line("odometry,2,zero,0,0", &events), ConfigError);
  parser.Line("odometry,3,0.5,0,0", &events);
  // An image whose last tag lacks corners keeps its complete tags; the line that closes it is
  // still read.
  parser.Line("detection,0,4,1,0,1,1", &events);
  parser.Line("detection,0,4,1,1,1,1", &events);
  parser.Line("detection,0,4,1,2,1,1", &events);
  parser.Line("detection,0,4,1,3,1,1", &events);
  parser.Line("detection,0,4,2,0,1,1", &events);
  EXPECT_THROW(parser.Line("odometry,5,0,0,0", &events), ConfigError);
  parser.Finish(&events);
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[1].odometry.t_ns, 3);
  ASSERT_EQ(events[2].kind, StreamEvent::Kind::kDetections);
  EXPECT_EQ(events[2].detections.tags.size(), 1u);
  EXPECT_EQ(events[3].odometry.t_ns, 5);
}

}  // namespace
}  // namespace camnet
