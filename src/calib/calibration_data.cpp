#include "camnet/calib/calibration_data.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace camnet {

std::vector<Eigen::Vector2d> PatchView::PointsOnPlane() const {
  const Eigen::Isometry3d T_patch_target = T_target_patch.inverse();
  std::vector<Eigen::Vector2d> points;
  points.reserve(points_target.size());
  for (const Eigen::Vector3d& p_target : points_target) {
    points.push_back((T_patch_target * p_target).head<2>());
  }
  return points;
}

void PatchView::Validate() const {
  const std::string where = "patch " + std::to_string(patch_id) + ": ";
  if (points_target.size() != pixels.size()) {
    throw std::invalid_argument(where + std::to_string(points_target.size()) + " points but " +
                                std::to_string(pixels.size()) + " pixels");
  }
  if (!T_target_patch.matrix().allFinite()) {
    throw std::invalid_argument(where + "T_target_patch is not finite");
  }
  const Eigen::Isometry3d T_patch_target = T_target_patch.inverse();
  double extent = 0.0;
  for (std::size_t i = 0; i < points_target.size(); ++i) {
    if (!points_target[i].allFinite() || !pixels[i].allFinite()) {
      throw std::invalid_argument(where + "point " + std::to_string(i) + " is not finite");
    }
    extent = std::max(extent, (T_patch_target * points_target[i]).head<2>().norm());
  }
  // A point off the plane would make the homography initialization silently wrong.
  const double tolerance = 1e-6 * std::max(extent, 1e-12);
  for (std::size_t i = 0; i < points_target.size(); ++i) {
    const double z = (T_patch_target * points_target[i]).z();
    if (std::abs(z) > tolerance) {
      throw std::invalid_argument(where + "point " + std::to_string(i) + " is " +
                                  std::to_string(z) + " off the patch plane");
    }
  }
}

std::size_t CalibrationImage::NumPoints() const {
  std::size_t n = 0;
  for (const PatchView& patch : patches) n += patch.size();
  return n;
}

void CalibrationData::Validate() const {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("calibration data: image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is not positive");
  }
  for (const CalibrationImage& image : images) {
    for (const PatchView& patch : image.patches) patch.Validate();
  }
}

CalibrationImage MakeTagCalibrationImage(const TargetModel& target,
                                         const ImageObservation& observation, int* num_unknown_tags,
                                         int* num_duplicate_tags) {
  std::unordered_map<int, int> count_of_id;
  for (const TagObservation& tag : observation.tags) ++count_of_id[tag.tag_id];

  int unknown = 0;
  int duplicate = 0;
  // Ordered by panel so the output does not depend on detection order.
  std::map<int, PatchView> by_panel;
  for (const TagObservation& tag : observation.tags) {
    const TargetTag* model = target.FindTag(tag.tag_id);
    if (model == nullptr) {
      ++unknown;
      continue;
    }
    if (count_of_id[tag.tag_id] > 1) {
      ++duplicate;
      continue;
    }
    PatchView& view = by_panel[model->panel];
    view.patch_id = model->panel;
    view.T_target_patch = target.panels().at(model->panel).T_robot_panel;
    const std::array<Eigen::Vector3d, 4> corners_robot = target.CornersInRobot(tag.tag_id);
    for (int c = 0; c < 4; ++c) {
      view.points_target.push_back(corners_robot[c]);
      view.pixels.push_back(tag.corners[c]);
    }
  }
  if (num_unknown_tags != nullptr) *num_unknown_tags = unknown;
  if (num_duplicate_tags != nullptr) *num_duplicate_tags = duplicate;

  CalibrationImage image;
  image.t_ns = observation.t_ns;
  for (auto& [panel, view] : by_panel) image.patches.push_back(std::move(view));
  return image;
}

CalibrationData MakeTagCalibrationData(const TargetModel& target,
                                       const std::vector<ImageObservation>& observations, int cam,
                                       int width, int height, int max_images, int min_points) {
  CalibrationData data;
  data.width = width;
  data.height = height;
  for (const ImageObservation& observation : observations) {
    if (observation.cam != cam) continue;
    if (max_images > 0 && static_cast<int>(data.images.size()) >= max_images) break;
    CalibrationImage image = MakeTagCalibrationImage(target, observation);
    if (static_cast<int>(image.NumPoints()) < min_points) continue;
    data.images.push_back(std::move(image));
  }
  return data;
}

std::vector<ImageObservation> CalibrationObservations(const Dataset& dataset, int cam) {
  std::vector<ImageObservation> out;
  if (!dataset.detections) return out;
  const CalibrationSegment* segment = nullptr;
  for (const CalibrationSegment& s : dataset.calibration) {
    if (s.cam == cam) {
      segment = &s;
      break;  // the first manoeuvre in front of this camera is the one it was calibrated from
    }
  }
  for (const ImageObservation& observation : *dataset.detections) {
    if (observation.cam != cam) continue;
    if (segment != nullptr &&
        (observation.t_ns < segment->t_begin_ns || observation.t_ns > segment->t_end_ns)) {
      continue;
    }
    out.push_back(observation);
  }
  return out;
}

std::vector<Eigen::Vector3d> ChessboardPoints(int cols, int rows, double square_size) {
  if (cols < 2 || rows < 2 || !(square_size > 0.0)) {
    throw std::invalid_argument(
        "chessboard: need at least 2x2 inner corners and a positive square");
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<std::size_t>(cols) * rows);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) points.emplace_back(i * square_size, j * square_size, 0.0);
  }
  return points;
}

CalibrationImage MakeChessboardCalibrationImage(const std::vector<Eigen::Vector2d>& corners,
                                                int cols, int rows, double square_size,
                                                std::int64_t id) {
  std::vector<Eigen::Vector3d> points = ChessboardPoints(cols, rows, square_size);
  if (corners.size() != points.size()) {
    throw std::invalid_argument("chessboard: " + std::to_string(corners.size()) +
                                " corners for a " + std::to_string(cols) + "x" +
                                std::to_string(rows) + " board");
  }
  PatchView view;
  view.patch_id = 0;
  view.points_target = std::move(points);
  view.pixels = corners;
  CalibrationImage image;
  image.t_ns = id;
  image.patches.push_back(std::move(view));
  return image;
}

}  // namespace camnet
