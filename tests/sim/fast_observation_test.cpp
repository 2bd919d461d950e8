// The fast observation path: noise statistics against the noise-free
// projection, determinism, and the seam shared with other sources.

#include "camnet/sim/fast_observation_source.h"

#include <gtest/gtest.h>

#include <cmath>

#include "camnet/target/target_config.h"
#include "test_support.h"

namespace camnet {
namespace {

struct ViewSetup {
  TargetModel target = LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
  WorldCamera camera;
  Pose2 robot{2.0, 1.0, 0.3};
  ViewSetup() {
    camera.id = 3;
    camera.camera = DefaultWebcam();
    camera.camera.params[kIndexK1] = -0.08;
    camera.camera.params[kIndexK2] = 0.03;
    camera.T_world_cam =
        LookAtPose(Eigen::Vector3d(2.0 + 1.4 * std::sin(0.3), 1.0 - 1.4 * std::cos(0.3), 2.1),
                   Eigen::Vector3d(2.0, 1.0, 0.49));
  }
};

TEST(FastObservation, CornerNoiseHasTheConfiguredSigma) {
  const ViewSetup s;
  FastObservationOptions options;
  options.pixel_sigma = 0.3;
  const FastObservationSource source({s.camera}, s.target, options);
  const std::vector<ProjectedTag> truth = source.visibility().Visible(s.camera, Lift(s.robot));
  ASSERT_GE(truth.size(), 9u);
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  for (int k = 0; k < 400; ++k) {
    ObservationRequest r{3, 1000 + k, s.robot, ImageSeed(11, 3, 1000 + k)};
    const ImageObservation obs = source.Observe(r);
    ASSERT_EQ(obs.tags.size(), truth.size());
    EXPECT_EQ(obs.cam, 3);
    EXPECT_EQ(obs.t_ns, 1000 + k);
    for (std::size_t i = 0; i < truth.size(); ++i) {
      ASSERT_EQ(obs.tags[i].tag_id, truth[i].tag_id) << "sorted by id, like the detector";
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector2d e = obs.tags[i].corners[c] - truth[i].corners[c];
        sum += e.x() + e.y();
        sum_sq += e.squaredNorm();
        n += 2;
      }
    }
  }
  const double mean = sum / n;
  const double sigma = std::sqrt(sum_sq / n);
  // n > 14000 draws: the mean's standard error is 0.3 / sqrt(n) < 0.0025 px,
  // the sample sigma's relative error about 1 / sqrt(2n) < 0.6 %.
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(sigma, 0.3, 0.3 * 0.03);
}

TEST(FastObservation, SameRequestSameObservation) {
  const ViewSetup s;
  const FastObservationSource source({s.camera}, s.target, FastObservationOptions{});
  const ObservationRequest r{3, 5, s.robot, 1234};
  const ImageObservation a = source.Observe(r);
  const ImageObservation b = source.Observe(r);
  ASSERT_EQ(a.tags.size(), b.tags.size());
  for (std::size_t i = 0; i < a.tags.size(); ++i) {
    for (int c = 0; c < 4; ++c) EXPECT_EQ(a.tags[i].corners[c], b.tags[i].corners[c]);
  }
  const std::vector<ImageObservation> all = source.ObserveAll({r, r});
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[1].tags.front().corners[0], a.tags.front().corners[0]);
}

TEST(FastObservation, ZeroSigmaGivesTheProjection) {
  const ViewSetup s;
  FastObservationOptions options;
  options.pixel_sigma = 0.0;
  const FastObservationSource source({s.camera}, s.target, options);
  const ImageObservation obs = source.Observe({3, 0, s.robot, 1});
  ASSERT_GE(obs.tags.size(), 9u);
  const Eigen::Isometry3d T_cam_robot = s.camera.T_world_cam.inverse() * Lift(s.robot);
  for (const TagObservation& tag : obs.tags) {
    const auto corners = s.target.CornersInRobot(tag.tag_id);
    for (int c = 0; c < 4; ++c) {
      Eigen::Vector2d uv;
      ASSERT_TRUE(s.camera.camera.Project(T_cam_robot * corners[c], &uv));
      EXPECT_LT((uv - tag.corners[c]).norm(), 1e-9);
    }
  }
}

TEST(FastObservation, UnknownCameraAndBadOptions) {
  const ViewSetup s;
  const FastObservationSource source({s.camera}, s.target, FastObservationOptions{});
  EXPECT_THROW(source.Observe({9, 0, s.robot, 1}), std::out_of_range);
  FastObservationOptions bad;
  bad.pixel_sigma = -1;
  EXPECT_THROW(FastObservationSource({s.camera}, s.target, bad), std::invalid_argument);
  EXPECT_THROW(FastObservationSource({s.camera, s.camera}, s.target, FastObservationOptions{}),
               std::invalid_argument);
}

TEST(FastObservation, ImageSeedsDiffer) {
  EXPECT_NE(ImageSeed(1, 0, 100), ImageSeed(1, 0, 101));
  EXPECT_NE(ImageSeed(1, 0, 100), ImageSeed(1, 1, 100));
  EXPECT_NE(ImageSeed(1, 0, 100), ImageSeed(2, 0, 100));
  EXPECT_EQ(ImageSeed(1, 0, 100), ImageSeed(1, 0, 100));
}

}  // namespace
}  // namespace camnet
