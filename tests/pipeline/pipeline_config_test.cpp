// The mapping config YAML: every section optional, values land in the structs, and mistakes
// are ConfigErrors at the offending place.

#include "camnet/pipeline/pipeline_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace camnet {
namespace {

using ::testing::MatchesRegex;

std::string Error(const std::string& yaml) {
  try {
    LoadMappingConfigFromString(yaml, "map.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(MappingConfig, EmptySectionsKeepTheDefaults) {
  const MappingConfig c = LoadMappingConfigFromString("{}", "map.yaml");
  EXPECT_EQ(c.pipeline.calibration_images, MappingPipelineOptions{}.calibration_images);
  EXPECT_EQ(c.ekf.gate_chi2, EkfOptions{}.gate_chi2);
}

TEST(MappingConfig, ValuesLandInTheirFields) {
  const MappingConfig c = LoadMappingConfigFromString(
      "pipeline:\n"
      "  detection_source: images\n"
      "  calibration_images: 20\n"
      "  intrinsics_in_measurement_covariance: false\n"
      "  delayed_camera_placement: false\n"
      "  max_detection_odometry_gap_ns: 5000000\n"
      "detector: {quad_decimate: 1.0}\n"
      "pose_estimate: {max_rms_px: 1.5}\n"
      "ekf: {gate_chi2: 1.0e12, shared_error: per_measurement, first_estimate_jacobians: false, "
      "iterated_mean: true}\n",
      "map.yaml");
  EXPECT_EQ(c.pipeline.detection_source, DetectionSource::kImages);
  EXPECT_EQ(c.pipeline.calibration_images, 20);
  EXPECT_FALSE(c.pipeline.intrinsics_in_measurement_covariance);
  EXPECT_EQ(c.pipeline.max_detection_odometry_gap_ns, 5'000'000);
  EXPECT_EQ(c.pipeline.detector.quad_decimate, 1.0);
  EXPECT_EQ(c.pipeline.pose_estimate.max_rms_px, 1.5);
  EXPECT_FALSE(c.pipeline.delayed_camera_placement);
  EXPECT_EQ(c.ekf.gate_chi2, 1.0e12);
  EXPECT_EQ(c.ekf.shared_error, SharedErrorModel::kPerMeasurement);
  EXPECT_FALSE(c.ekf.first_estimate_jacobians);
  EXPECT_TRUE(c.ekf.iterated_mean);
  EXPECT_FALSE(MappingConfig().ekf.iterated_mean);  // the paper's one step by default
}

TEST(MappingConfig, MistakesNameTheirPlace) {
  EXPECT_THAT(Error("pipelin: {}\n"), MatchesRegex("map\\.yaml:1:1: .*unknown key 'pipelin'.*"));
  EXPECT_THAT(Error("pipeline:\n  calibration_images: 2\n"),
              MatchesRegex("map\\.yaml:2:3: .*calibration_images must be >= 3.*"));
  EXPECT_THAT(Error("pipeline:\n  detection_source: camera\n"),
              MatchesRegex("map\\.yaml:2:21: .*detection_source must be one of.*"));
  EXPECT_THAT(Error("ekf:\n  gate_chi2: -1\n"), MatchesRegex("map\\.yaml:2:3: .*gate_chi2.*"));
  EXPECT_THAT(Error("ekf:\n  shared_error: shared\n"),
              MatchesRegex("map\\.yaml:2:17: .*shared_error must be one of.*"));
}

TEST(MappingPipelineOptions, ValidateNamesTheField) {
  MappingPipelineOptions o;
  o.detection_workers = 0;
  EXPECT_THAT([&] { o.Validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                         ::testing::HasSubstr("detection_workers")));
  o = MappingPipelineOptions{};
  o.pose_estimate.min_points = 0;
  EXPECT_THAT([&] { o.Validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                         ::testing::HasSubstr("pose_estimate")));
}

}  // namespace
}  // namespace camnet
