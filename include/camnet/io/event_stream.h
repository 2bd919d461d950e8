#pragma once
// The line format `camnet online` reads from standard input, and `camnet events` writes for a
// dataset (docs/online.md). One event per line, its fields those of the dataset's CSV files with
// the file's name in front:
//
//   odometry,<t_ns>,<dx>,<dy>,<dtheta>               a row of odometry.csv
//   image,<cam>,<t_ns>,<file>                        a row of cam<i>/data.csv: an image file to
//                                                    detect (relative paths: to --images)
//   detection,<cam>,<t_ns>,<tag_id>,<corner>,<u>,<v> a row of detections.csv (OpenCV pixels)
//   map                                              request: print the current map
//   solve                                            request: re-solve the live smoother
//
// Lines starting with '#' are comments. The detection rows of one image are consecutive (each
// tag's four corners together); the image is complete at the next line that is not one of its
// rows (an empty line is enough), or at the end of the stream. Times do not go backwards, and
// at equal times odometry comes first. Fields may have spaces around them and a trailing '\r'.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "camnet/core/image_observation.h"
#include "camnet/core/odometry_record.h"
#include "camnet/io/dataset.h"

namespace camnet {

struct StreamEvent {
  enum class Kind { kOdometry, kImage, kDetections, kMapRequest, kSolveRequest };
  Kind kind = Kind::kOdometry;
  std::size_t line = 0;         // the (first) line it came from, 1-based
  OdometryRecord odometry;      // kOdometry
  int cam = 0;                  // kImage
  std::int64_t t_ns = 0;        // kImage
  std::string file;             // kImage
  ImageObservation detections;  // kDetections
};

class EventStreamParser {
 public:
  // `source_name` names the stream in messages ("stdin").
  explicit EventStreamParser(std::string source_name = "stdin");

  // One line, without its newline. Appends the events it completes to *events: the image whose
  // detection rows it ends, then its own. Throws ConfigError "source:line: what is wrong" for a
  // line that is malformed or out of order (time going backwards, rows of an image that are
  // not together, a tag with a corner missing or repeated), after appending what it could
  // complete; the bad line (or the incomplete tag) is dropped and the parser can go on.
  void Line(std::string_view text, std::vector<StreamEvent>* events);
  // The end of the stream: appends the image still open, if any (throws as Line for a tag left
  // without its four corners, which is dropped).
  void Finish(std::vector<StreamEvent>* events);

  std::size_t line() const { return line_; }  // lines read so far

 private:
  // Closes the image being collected (if any) into *out; an incomplete last tag is dropped and
  // its error returned.
  std::optional<std::string> CloseImage(std::vector<StreamEvent>* out);
  // Reads one trimmed line split into fields; an error closing the open image goes to
  // *close_error.
  void Read(const std::string& line, const std::vector<std::string>& fields,
            std::vector<StreamEvent>* events, std::optional<std::string>* close_error);
  [[noreturn]] void Fail(const std::string& message) const;
  void CheckTime(std::int64_t t_ns, const char* what);

  std::string source_;
  std::size_t line_ = 0;
  std::optional<StreamEvent> image_;  // detection rows being collected
  std::array<bool, 4> have_corner_{};
  std::size_t tag_line_ = 0;
  std::set<std::pair<int, std::int64_t>> closed_images_;
  std::optional<std::int64_t> t_latest_ns_;
};

// The lines of one event, each ending with '\n'.
std::string OdometryEventLine(const OdometryRecord& record);
std::string ImageEventLine(int cam, std::int64_t t_ns, const std::string& file);
std::string DetectionEventLines(const ImageObservation& observation);

// A dataset's events in time order (odometry first at equal times): its odometry, and either
// its detections (detections.csv) or, with `images`, its image files (paths relative to
// dataset_dir's parent as given, i.e. dataset_dir / cam<i>/data/<file>). Throws
// std::invalid_argument when the dataset lacks what is asked for.
void WriteDatasetEvents(const Dataset& dataset, const std::filesystem::path& dataset_dir,
                        bool images, std::ostream& out);

}  // namespace camnet
