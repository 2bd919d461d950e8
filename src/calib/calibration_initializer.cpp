#include "calibration_initializer.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "camnet/calib/homography.h"
#include "camnet/geometry/so3.h"

namespace camnet::calib_internal {
namespace {

// Polishes a pose guess on all of an image's points with the (distortion-free) initial camera:
// one view's homography pose is noisy, and the other patches pin the rotation down.
Eigen::Isometry3d RefinePoseWithPnP(const CalibrationImage& image, const Eigen::Matrix3d& K,
                                    const Eigen::Isometry3d& T_cam_target_guess) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> pixels;
  for (const PatchView& patch : image.patches) {
    for (std::size_t i = 0; i < patch.size(); ++i) {
      object.emplace_back(patch.points_target[i].x(), patch.points_target[i].y(),
                          patch.points_target[i].z());
      pixels.emplace_back(patch.pixels[i].x(), patch.pixels[i].y());
    }
  }
  cv::Mat K_cv;
  cv::eigen2cv(K, K_cv);
  const Eigen::Vector3d r = LogSO3(T_cam_target_guess.linear());
  const Eigen::Vector3d t = T_cam_target_guess.translation();
  cv::Mat rvec = (cv::Mat_<double>(3, 1) << r.x(), r.y(), r.z());
  cv::Mat tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
  bool ok = false;
  try {
    ok =
        cv::solvePnP(object, pixels, K_cv, cv::noArray(), rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok || !cv::checkRange(rvec) || !cv::checkRange(tvec) || tvec.at<double>(2) <= 0.0) {
    return T_cam_target_guess;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = ExpSO3(Eigen::Vector3d(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2)));
  T.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return T;
}

}  // namespace

std::vector<PlanarView> EstimatePlanarViews(const CalibrationData& data,
                                            const CalibrationOptions& options) {
  std::vector<PlanarView> views;
  for (std::size_t i = 0; i < data.images.size(); ++i) {
    const CalibrationImage& image = data.images[i];
    for (std::size_t k = 0; k < image.patches.size(); ++k) {
      const PatchView& patch = image.patches[k];
      if (static_cast<int>(patch.size()) < options.min_points_per_view) continue;
      try {
        views.push_back({i, k, EstimateHomography(patch.PointsOnPlane(), patch.pixels)});
      } catch (const std::runtime_error&) {
        // Collinear or otherwise degenerate points: this view contributes nothing.
      }
    }
  }
  return views;
}

std::optional<Eigen::Matrix3d> CentredPrincipalPointCamera(const std::vector<PlanarView>& views,
                                                           int width, int height) {
  if (views.empty()) return std::nullopt;
  const double cx = 0.5 * (width - 1);
  const double cy = 0.5 * (height - 1);
  Eigen::Matrix3d shift;
  shift << 1.0, 0.0, -cx, 0.0, 1.0, -cy, 0.0, 0.0, 1.0;
  // With K = diag(fx, fy, 1) after the shift, B = diag(a, b, 1), a = 1/fx^2, b = 1/fy^2, and
  // Zhang's two constraints per view are linear in (a, b).
  Eigen::MatrixXd A(2 * views.size(), 2);
  Eigen::VectorXd rhs(2 * views.size());
  for (std::size_t k = 0; k < views.size(); ++k) {
    Eigen::Matrix3d H = shift * views[k].H_image_plane;
    H /= H.norm();
    A.row(2 * k) << H(0, 0) * H(0, 1), H(1, 0) * H(1, 1);
    rhs[2 * k] = -H(2, 0) * H(2, 1);
    A.row(2 * k + 1) << H(0, 0) * H(0, 0) - H(0, 1) * H(0, 1),
        H(1, 0) * H(1, 0) - H(1, 1) * H(1, 1);
    rhs[2 * k + 1] = -(H(2, 0) * H(2, 0) - H(2, 1) * H(2, 1));
  }
  const Eigen::Vector2d ab = A.colPivHouseholderQr().solve(rhs);
  if (!(ab[0] > 0.0) || !(ab[1] > 0.0) || !ab.allFinite()) return std::nullopt;
  Eigen::Matrix3d K;
  K << 1.0 / std::sqrt(ab[0]), 0.0, cx, 0.0, 1.0 / std::sqrt(ab[1]), cy, 0.0, 0.0, 1.0;
  return K;
}

std::vector<std::optional<Eigen::Isometry3d>> InitialTargetPoses(
    const CalibrationData& data, const std::vector<PlanarView>& views, const Eigen::Matrix3d& K) {
  // The view with the most points seeds each image's pose.
  std::vector<const PlanarView*> best(data.images.size(), nullptr);
  for (const PlanarView& view : views) {
    const PlanarView*& current = best[view.image];
    if (current == nullptr || data.images[view.image].patches[view.patch].size() >
                                  data.images[current->image].patches[current->patch].size()) {
      current = &view;
    }
  }
  std::vector<std::optional<Eigen::Isometry3d>> poses(data.images.size());
  for (std::size_t i = 0; i < data.images.size(); ++i) {
    if (best[i] == nullptr) continue;
    const PatchView& patch = data.images[i].patches[best[i]->patch];
    const Eigen::Isometry3d T_cam_patch = PoseFromHomography(K, best[i]->H_image_plane);
    const Eigen::Isometry3d guess = T_cam_patch * patch.T_target_patch.inverse();
    poses[i] = RefinePoseWithPnP(data.images[i], K, guess);
  }
  return poses;
}

}  // namespace camnet::calib_internal
