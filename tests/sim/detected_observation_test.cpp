// The rendered path behind the ObservationSource seam: rendering plus the
// real AprilTag detector reports the same tags as the fast path, with corners
// within a fraction of a pixel of the projected truth.

#include "camnet/sim/detected_observation_source.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "camnet/detection/tag_detector.h"
#include "camnet/sim/fast_observation_source.h"
#include "camnet/target/target_config.h"
#include "test_support.h"

namespace camnet {
namespace {

struct Seam {
  TargetModel target = LoadTarget(testing::SourceDir() / "config" / "target_paper.yaml");
  std::vector<WorldCamera> cameras;
  Seam() {
    WorldCamera c;
    c.id = 1;
    c.camera = DefaultWebcam();
    c.camera.params[kIndexK1] = -0.05;
    c.camera.params[kIndexK2] = 0.02;
    // 1.9 m from the target, 40 deg above it: tags 18-25 px.
    c.T_world_cam = LookAtPose(Eigen::Vector3d(1.0, -1.45, 1.7), Eigen::Vector3d(1.0, 0.0, 0.49));
    cameras.push_back(c);
  }
  ImageDetector Detector() const {
    const TargetModel* t = &target;
    return [t](const GrayImage& image, int cam, std::int64_t t_ns) {
      DetectorOptions options;
      options.quad_decimate = 1.0;  // the 15-30 px tags need full resolution
      thread_local TagDetector detector(options);
      return detector.Detect(ViewOf(image), cam, t_ns, t).observation;
    };
  }
};

TEST(DetectedObservation, AgreesWithTheFastPath) {
  const Seam seam;
  auto renderer = std::make_shared<Renderer>(seam.target, RenderOptions{});
  const DetectedObservationSource rendered(seam.cameras, renderer, seam.Detector(), 2);
  FastObservationOptions exact;
  exact.pixel_sigma = 0.0;
  const FastObservationSource fast(seam.cameras, seam.target, exact);

  std::vector<ObservationRequest> requests;
  for (int k = 0; k < 4; ++k) {
    // Four headings 90 deg apart, as in the Rotation-only manoeuvre.
    requests.push_back({1, 1000 + k, Pose2{1.0, 0.0, 0.6 + k * M_PI / 2}, ImageSeed(5, 1, k)});
  }
  const std::vector<ImageObservation> detected = rendered.ObserveAll(requests);
  ASSERT_EQ(detected.size(), requests.size());
  // Truth for every tag the detector may find: a lenient model projects any
  // front-facing, unoccluded tag inside the image.
  VisibilityOptions lenient;
  lenient.max_view_angle_deg = 89.0;
  lenient.min_tag_side_px = 0.0;
  lenient.image_margin_px = 0.0;
  const VisibilityModel anything(seam.target, lenient);
  double sum_sq = 0.0;
  int corners = 0;
  int visible_total = 0;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const ImageObservation truth = fast.Observe(requests[i]);
    const std::vector<ProjectedTag> projected =
        anything.Visible(seam.cameras[0], Lift(requests[i].T_world_robot));
    EXPECT_EQ(detected[i].cam, 1);
    EXPECT_EQ(detected[i].t_ns, requests[i].t_ns);
    visible_total += static_cast<int>(truth.tags.size());
    for (const TagObservation& d : detected[i].tags) {
      const ProjectedTag* t = nullptr;
      for (const ProjectedTag& candidate : projected) {
        if (candidate.tag_id == d.tag_id) t = &candidate;
      }
      ASSERT_NE(t, nullptr) << "tag " << d.tag_id << " detected but not in view";
      for (int c = 0; c < 4; ++c) {
        sum_sq += (d.corners[c] - t->corners[c]).squaredNorm();
        ++corners;
      }
    }
    // The detector finds nearly every tag the fast path calls visible
    // (marginal 15 px tags may be missed).
    int found = 0;
    for (const TagObservation& t : truth.tags) {
      for (const TagObservation& d : detected[i].tags) found += d.tag_id == t.tag_id ? 1 : 0;
    }
    EXPECT_GE(found, static_cast<int>(truth.tags.size()) * 8 / 10) << "heading " << i;
  }
  ASSERT_GT(corners, 0);
  EXPECT_GT(visible_total, 20);
  const double rms = std::sqrt(sum_sq / corners);
  EXPECT_LE(rms, 0.3) << "corner RMS vs projected truth, px";
  RecordProperty("corner_rms_px", std::to_string(rms));
  RecordProperty("detected_corners", corners);
  RecordProperty("visible_tags", visible_total);
  // Parallel and serial give the same observations (each depends on its request only).
  const ImageObservation serial = rendered.Observe(requests[2]);
  ASSERT_EQ(serial.tags.size(), detected[2].tags.size());
  for (std::size_t k = 0; k < serial.tags.size(); ++k) {
    EXPECT_EQ(serial.tags[k].corners[0], detected[2].tags[k].corners[0]);
  }
}

TEST(DetectedObservation, RejectsMissingParts) {
  const Seam seam;
  EXPECT_THROW(DetectedObservationSource(seam.cameras, nullptr, seam.Detector()),
               std::invalid_argument);
  auto renderer = std::make_shared<Renderer>(seam.target, RenderOptions{});
  EXPECT_THROW(DetectedObservationSource(seam.cameras, renderer, ImageDetector{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace camnet
