#pragma once
// Step 1 of CalibrateCamera: plane homographies of every planar view with enough points, camera
// matrices to start from, and a first target pose per image for a given camera matrix.
// Internal to the calib module.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <vector>

#include "camnet/calib/calibration_data.h"
#include "camnet/calib/calibration_options.h"
#include "camnet/calib/zhang_intrinsics.h"

namespace camnet::calib_internal {

struct PlanarView {
  std::size_t image = 0;  // index into CalibrationData::images
  std::size_t patch = 0;  // index into that image's patches
  Eigen::Matrix3d H_image_plane;
};

// Homographies of every (image, patch) with at least options.min_points_per_view points whose
// layout admits one.
std::vector<PlanarView> EstimatePlanarViews(const CalibrationData& data,
                                            const CalibrationOptions& options);

// The camera matrix with the principal point at the image centre and fx, fy from the two
// constraints per view (OpenCV's initialization, cvInitIntrinsicParams2D): a start that does not
// depend on Zhang's principal point, which noise can throw far off. nullopt when the least
// squares give a non-positive 1/f^2.
std::optional<Eigen::Matrix3d> CentredPrincipalPointCamera(const std::vector<PlanarView>& views,
                                                           int width, int height);

// One target pose per image for the camera matrix K: the homography pose of the image's largest
// view, polished by PnP on all of the image's points. nullopt for images without a view.
std::vector<std::optional<Eigen::Isometry3d>> InitialTargetPoses(
    const CalibrationData& data, const std::vector<PlanarView>& views, const Eigen::Matrix3d& K);

}  // namespace camnet::calib_internal
