// `camnet online --setup FILE`: every key read, defaults kept, the image size per camera
// before the default, and every mistake a file:line:col error.

#include "camnet/pipeline/session_setup_config.h"

#include <gtest/gtest.h>

#include "camnet/config/config_error.h"
#include "test_support.h"

namespace camnet {
namespace {

SessionSetup Parse(const std::string& text) {
  return LoadSessionSetupFromString(text, "setup.yaml", testing::SourceDir() / "config");
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SessionSetupConfig, ReadsEveryKey) {
  const SessionSetup s = Parse(
      "name: lab\ntarget: target_paper.yaml\ninitial_pose: [1, 2, 0.5]\n"
      "odometry_noise: {k_d: 1.0e-4, k_r: 2.0e-4, k_drift: 3.0e-4}\npixel_sigma: 0.5\n"
      "image_size: [640, 480]\ncameras:\n  - {cam: 3, image_size: [1280, 720]}\n");
  EXPECT_EQ(s.name, "lab");
  ASSERT_NE(s.target, nullptr);
  EXPECT_EQ(s.target->panels().size(), 6u);
  EXPECT_EQ(s.initial_pose.x, 1.0);
  EXPECT_EQ(s.initial_pose.theta, 0.5);
  EXPECT_EQ(s.odometry_noise.k_r, 2.0e-4);
  EXPECT_EQ(s.pixel_sigma, 0.5);
  EXPECT_EQ(s.image_size(3).width, 1280);
  EXPECT_EQ(s.image_size(0).height, 480);
}

TEST(SessionSetupConfig, DefaultsAndAnUnknownSize) {
  const SessionSetup s = Parse("target: target_paper.yaml\n");
  EXPECT_EQ(s.name, "online");
  EXPECT_EQ(s.initial_pose.x, 0.0);
  EXPECT_EQ(s.odometry_noise.k_d, OdometryNoise{}.k_d);
  try {
    s.image_size(2);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("camera 2: image size unknown"), std::string::npos);
  }
}

TEST(SessionSetupConfig, MistakesNameTheirPlace) {
  EXPECT_NE(ErrorOf("initial_pose: [0, 0, 0]\n").find("missing key 'target'"), std::string::npos);
  EXPECT_NE(ErrorOf("target: target_paper.yaml\nspeed: 3\n")
                .find("setup.yaml:2:1: unknown key "
                      "'speed'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("target: target_paper.yaml\nimage_size: [640]\n").find("setup.yaml:2:13"),
            std::string::npos);
  EXPECT_NE(ErrorOf("target: target_paper.yaml\npixel_sigma: -1\n").find("pixel_sigma must be"),
            std::string::npos);
  EXPECT_NE(ErrorOf("target: target_paper.yaml\nodometry_noise: {k_d: -1}\n").find("setup.yaml:2"),
            std::string::npos);
  EXPECT_NE(ErrorOf("target: target_paper.yaml\ncameras:\n  - {cam: 1, image_size: [9, 9]}\n"
                    "  - {cam: 1, image_size: [9, 9]}\n")
                .find("listed twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf("target: no_such.yaml\n").find("no_such.yaml"), std::string::npos);
}

}  // namespace
}  // namespace camnet
