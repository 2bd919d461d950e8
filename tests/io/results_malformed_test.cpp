// Malformed results files are refused with ConfigError "file:line[:col]: what is wrong", and the
// writers refuse results that could not be read back.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "camnet/config/config_node.h"
#include "camnet/io/results.h"
#include "camnet/io/tum.h"
#include "results_test_util.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;

class MalformedResults : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        testing::FreshResultsDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    WriteMappingResults(dir_, testing::RandomResults(1));
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Error() const {
    try {
      ReadMappingResults(dir_);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  void Edit(const std::string& file, const std::string& from, const std::string& to) {
    std::string text = testing::ReadAll(dir_ / file);
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from << " not in " << file;
    text.replace(at, from.size(), to);
    testing::WriteAll(dir_ / file, text);
  }
  std::string Line(const std::string& file, int n) const {
    const std::string text = testing::ReadAll(dir_ / file);
    std::size_t begin = 0;
    for (int i = 1; i < n; ++i) begin = text.find('\n', begin) + 1;
    return text.substr(begin, text.find('\n', begin) - begin);
  }
  void ReplaceLine(const std::string& file, int n, const std::string& with) {
    Edit(file, Line(file, n) + "\n", with + "\n");
  }
  fs::path dir_;
};

TEST_F(MalformedResults, IntactResultsRead) { EXPECT_EQ(Error(), ""); }

TEST_F(MalformedResults, TumWrongFieldCount) {
  ReplaceLine("trajectory.tum", 3, "1.5 0 0 0 0 0 1");
  EXPECT_THAT(Error(), MatchesRegex(".*trajectory\\.tum:3: expected 8 fields.*got 7"));
}

TEST_F(MalformedResults, TumCutShort) {
  std::string text = testing::ReadAll(dir_ / "trajectory.tum");
  text.resize(text.size() - 4);
  testing::WriteAll(dir_ / "trajectory.tum", text);
  EXPECT_THAT(Error(), MatchesRegex(".*trajectory\\.tum:41: missing newline.*"));
}

TEST_F(MalformedResults, TumBadNumberAndNonUnitQuaternion) {
  const std::string line = Line("trajectory.tum", 5);
  ReplaceLine("trajectory.tum", 5, line.substr(0, line.find(' ')) + " x 0 0 0 0 0 1");
  EXPECT_THAT(Error(), MatchesRegex(".*trajectory\\.tum:5: field 2 \\(x\\): expected a finite "
                                    "number, got 'x'"));
  ReplaceLine("trajectory.tum", 5, line.substr(0, line.find(' ')) + " 0 0 0 0 0 0.5 0.5");
  EXPECT_THAT(Error(), MatchesRegex(".*trajectory\\.tum:5: quaternion is not unit length.*"));
}

TEST_F(MalformedResults, TumTimeGoesBackwards) {
  const std::string line = Line("trajectory.tum", 6);
  ReplaceLine("trajectory.tum", 6, "0.5" + line.substr(line.find(' ')));
  EXPECT_THAT(Error(), MatchesRegex(".*trajectory\\.tum:6: time 0.5 is not after.*"));
}

TEST_F(MalformedResults, TumNotPlanarForARobot) {
  const std::string line = Line("trajectory.tum", 2);
  ReplaceLine("trajectory.tum", 2, line.substr(0, line.find(' ')) + " 0 0 0.5 0 0 0 1");
  EXPECT_THAT(Error(), MatchesRegex(".*trajectory\\.tum:2: not a planar pose.*"));
}

TEST_F(MalformedResults, TrajectoryEndsElsewhereThanTheFinalPose) {
  const std::string last = Line("trajectory.tum", 41);
  Edit("trajectory.tum", last + "\n", "");
  EXPECT_THAT(Error(), MatchesRegex(".*cameras\\.yaml: robot\\.t_ns .* is not the last time of "
                                    "trajectory\\.tum.*"));
}

TEST_F(MalformedResults, CamerasYamlAsymmetricCovariance) {
  // The second entry of the first camera's first covariance row becomes 0.5.
  const std::string text = testing::ReadAll(dir_ / "cameras.yaml");
  const std::size_t cov = text.find("    covariance:\n", text.find("cameras:"));
  const std::size_t begin = text.find(", ", cov) + 2;
  const std::size_t end = text.find(",", begin);
  Edit("cameras.yaml", text.substr(cov, end - cov), text.substr(cov, begin - cov) + "0.5");
  EXPECT_THAT(Error(), MatchesRegex(".*cameras\\.yaml:[0-9]+:[0-9]+: .*covariance is not "
                                    "symmetric"));
}

TEST_F(MalformedResults, CamerasYamlUnknownKeyAndVersion) {
  Edit("cameras.yaml", "num_rejected:", "num_rejectd:");
  EXPECT_THAT(Error(),
              MatchesRegex(".*cameras\\.yaml:[0-9]+:[0-9]+: .*unknown key 'num_rejectd'.*"));
  Edit("cameras.yaml", "num_rejectd:", "num_rejected:");
  Edit("cameras.yaml", "version: 1", "version: 9");
  EXPECT_THAT(Error(), MatchesRegex(".*cameras\\.yaml:[0-9]+:[0-9]+: .*unsupported version 9.*"));
}

TEST_F(MalformedResults, CamerasYamlNotARotation) {
  const std::string text = testing::ReadAll(dir_ / "cameras.yaml");
  const std::size_t T = text.find("T_world_cam:\n");
  const std::size_t row = text.find("[", T) + 1;
  Edit("cameras.yaml", text.substr(row, text.find(",", row) - row), "2");
  EXPECT_THAT(Error(), MatchesRegex(".*cameras\\.yaml:[0-9]+:[0-9]+: .*not a rotation"));
}

TEST_F(MalformedResults, MissingIntrinsicsFile) {
  fs::remove(dir_ / "intrinsics" / "cam5.yaml");
  EXPECT_THAT(Error(), HasSubstr("cam5.yaml"));
}

TEST_F(MalformedResults, InnovationsBadAcceptedFlag) {
  const std::string line = Line("innovations.csv", 3);
  const std::size_t second = line.find(',', line.find(',') + 1);
  ReplaceLine("innovations.csv", 3, line.substr(0, second + 1) + "2" + line.substr(second + 2));
  EXPECT_THAT(Error(), MatchesRegex(".*innovations\\.csv:3: field 3 \\(accepted\\): expected 0 "
                                    "or 1"));
}

TEST_F(MalformedResults, InnovationsWrongHeader) {
  ReplaceLine("innovations.csv", 1, "#cam,t_ns");
  EXPECT_THAT(Error(), MatchesRegex(".*innovations\\.csv:1: expected the header.*"));
}

TEST(ResultsWriter, RefusesResultsThatCouldNotBeReadBack) {
  const fs::path dir = testing::FreshResultsDir("refused");
  MappingResults r = testing::RandomResults(2);
  r.estimate.final_robot.t_ns += 1;
  EXPECT_THAT([&] { WriteMappingResults(dir, r); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                                        HasSubstr("not the last trajectory")));
  r = testing::RandomResults(2);
  r.estimate.cameras[1].covariance(0, 1) += 1.0;
  EXPECT_THAT([&] { WriteMappingResults(dir, r); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("not symmetric")));
  r = testing::RandomResults(2);
  r.estimate.cameras[1].covariance(2, 2) = -1.0;
  EXPECT_THROW(WriteMappingResults(dir, r), std::invalid_argument);
  r = testing::RandomResults(2);
  std::swap(r.estimate.cameras[0], r.estimate.cameras[1]);
  EXPECT_THAT([&] { WriteMappingResults(dir, r); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("ascending")));
  r = testing::RandomResults(2);
  r.estimate.trajectory.clear();
  EXPECT_THROW(WriteMappingResults(dir, r), std::invalid_argument);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace camnet
