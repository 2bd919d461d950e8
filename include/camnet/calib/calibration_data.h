#pragma once
// The calibrator's input: images of a known rigid point target. Each image lists the target points
// it sees, grouped by the planar patch they lie on. A point is given in the rigid target frame
// (what the nonlinear refinement uses: one target pose per image, all patches together) and each
// patch carries its own plane frame (what the homography initialization uses: points on z = 0).
//
// Two producers: the robot's multi-panel tag target (target frame = robot frame, patches =
// panels) and a planar chessboard (one patch whose plane frame is the target frame).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "camnet/core/image_observation.h"
#include "camnet/io/dataset.h"
#include "camnet/target/target_model.h"

namespace camnet {

// One planar patch as seen in one image.
struct PatchView {
  int patch_id = 0;  // panel index for the tag target, 0 for a chessboard
  // The patch's plane frame in the target frame: the patch is the plane z = 0 of this frame.
  Eigen::Isometry3d T_target_patch = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> points_target;  // target frame (metres, or the board's unit)
  std::vector<Eigen::Vector2d> pixels;         // observed, OpenCV pixel convention

  std::size_t size() const { return points_target.size(); }
  // The points in the plane frame (x, y); z is dropped after the check in Validate().
  std::vector<Eigen::Vector2d> PointsOnPlane() const;
  // Throws std::invalid_argument when the sizes differ, a value is not finite, or a point lies
  // off the patch plane by more than 1e-6 of the patch's extent.
  void Validate() const;
};

struct CalibrationImage {
  std::int64_t t_ns = 0;  // image time (or any identifier: the chessboard producer uses the index)
  std::vector<PatchView> patches;
  std::size_t NumPoints() const;
};

struct CalibrationData {
  int width = 0;  // image size, pixels
  int height = 0;
  std::vector<CalibrationImage> images;
  // Throws std::invalid_argument for a non-positive image size or an invalid patch.
  void Validate() const;
};

// Groups one image's tag detections by the panel each tag is printed on. Tags that are not on
// the target are skipped and counted in *num_unknown_tags (if given); a tag id seen twice in one
// image is ambiguous, so every copy of it is skipped and counted in *num_duplicate_tags.
CalibrationImage MakeTagCalibrationImage(const TargetModel& target,
                                         const ImageObservation& observation,
                                         int* num_unknown_tags = nullptr,
                                         int* num_duplicate_tags = nullptr);

// Builds one camera's calibration input from its detections (time-ordered, other cameras'
// observations are ignored): the first `max_images` images with at least `min_points` target
// corners (max_images <= 0 takes all).
CalibrationData MakeTagCalibrationData(const TargetModel& target,
                                       const std::vector<ImageObservation>& observations, int cam,
                                       int width, int height, int max_images, int min_points);

// The detections to calibrate camera `cam` from: its images inside the dataset's calibration
// segment for it (the manoeuvre the robot performed in front of it) when the dataset records
// one, otherwise all of its images; time-ordered. Needs dataset.detections (empty otherwise).
std::vector<ImageObservation> CalibrationObservations(const Dataset& dataset, int cam);

// The inner corners of a chessboard with `cols` x `rows` inner corners and square side
// `square_size`, in OpenCV's findChessboardCorners order (row by row, x fastest): point
// (i, j) = (i * square, j * square, 0).
std::vector<Eigen::Vector3d> ChessboardPoints(int cols, int rows, double square_size);

// One image of a planar chessboard: a single patch whose plane frame is the target frame.
// Throws std::invalid_argument when corners.size() != cols * rows.
CalibrationImage MakeChessboardCalibrationImage(const std::vector<Eigen::Vector2d>& corners,
                                                int cols, int rows, double square_size,
                                                std::int64_t id = 0);

}  // namespace camnet
