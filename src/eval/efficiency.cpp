#include "camnet/eval/efficiency.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "camnet/eval/mean_interval.h"
#include "camnet/eval/nees.h"
#include "camnet/geometry/floor_chart.h"
#include "camnet/geometry/pose3.h"

namespace camnet {
namespace {

// e^T B^-1 e over the entries `use` selects; NaN when B is not positive definite there.
double Whitened(const IntrinsicsVector& e, const IntrinsicsMatrix& B,
                const std::array<bool, kNumIntrinsics>& use, int* dof) {
  std::vector<int> idx;
  for (int k = 0; k < kNumIntrinsics; ++k) {
    if (use[k]) idx.push_back(k);
  }
  *dof = static_cast<int>(idx.size());
  if (idx.empty()) return kNaN;
  Eigen::VectorXd es(idx.size());
  Eigen::MatrixXd Bs(idx.size(), idx.size());
  for (std::size_t a = 0; a < idx.size(); ++a) {
    es[a] = e[idx[a]];
    for (std::size_t b = 0; b < idx.size(); ++b) Bs(a, b) = B(idx[a], idx[b]);
  }
  return Nees(es, Bs);
}

using Field = std::function<std::pair<double, double>(const CameraBoundComparison&)>;

// The efficiency of one quantity over the runs, for the cameras `keep` accepts.
Efficiency Pool(const std::vector<std::vector<CameraBoundComparison>>& runs, const Field& field,
                const std::function<bool(const CameraBoundComparison&)>& keep) {
  Efficiency out;
  double bound_sum = 0.0, error_sum = 0.0;
  std::vector<double> run_errors;
  for (const auto& run : runs) {
    double run_error = 0.0;
    int used = 0;
    for (const CameraBoundComparison& c : run) {
      if (!keep(c)) continue;
      const auto [error, bound] = field(c);
      if (!std::isfinite(error) || !std::isfinite(bound)) continue;
      bound_sum += bound;
      error_sum += error;
      run_error += error;
      ++used;
      ++out.samples;
    }
    if (used > 0) {
      run_errors.push_back(run_error / used);
      ++out.runs;
    }
  }
  if (out.samples == 0) return out;
  out.mean_bound = bound_sum / out.samples;
  out.mean_squared_error = error_sum / out.samples;
  out.efficiency = out.mean_bound / out.mean_squared_error;
  if (run_errors.size() >= 2) {
    const MeanInterval interval = StudentTMeanInterval(run_errors);
    out.lower = out.mean_bound / interval.upper;
    out.upper = interval.lower > 0.0 ? out.mean_bound / interval.lower
                                     : std::numeric_limits<double>::infinity();
  }
  return out;
}

EfficiencyRow Row(const std::vector<std::vector<CameraBoundComparison>>& runs,
                  const std::function<bool(const CameraBoundComparison&)>& keep) {
  EfficiencyRow row;
  row.position = Pool(
      runs,
      [](const auto& c) {
        return std::pair{c.position_sq_m2, c.position_bound_m2};
      },
      keep);
  row.position_aligned = Pool(
      runs,
      [](const auto& c) {
        return std::pair{c.position_aligned_sq_m2, c.position_aligned_bound_m2};
      },
      keep);
  row.orientation = Pool(
      runs,
      [](const auto& c) {
        return std::pair{c.orientation_sq_rad2, c.orientation_bound_rad2};
      },
      keep);
  row.focal = Pool(
      runs,
      [](const auto& c) {
        return std::pair{c.focal_sq_px2, c.focal_bound_px2};
      },
      keep);
  row.principal = Pool(
      runs,
      [](const auto& c) {
        return std::pair{c.principal_sq_px2, c.principal_bound_px2};
      },
      keep);
  double pose = 0.0, pose_floor = 0.0, intrinsics = 0.0;
  int pose_n = 0, pose_floor_n = 0, intrinsics_dof = 0;
  for (const auto& run : runs) {
    for (const CameraBoundComparison& c : run) {
      if (!keep(c)) continue;
      if (std::isfinite(c.pose_whitened)) {
        pose += c.pose_whitened;
        ++pose_n;
      }
      if (std::isfinite(c.pose_floor_whitened)) {
        pose_floor += c.pose_floor_whitened;
        ++pose_floor_n;
      }
      if (std::isfinite(c.intrinsics_whitened)) {
        intrinsics += c.intrinsics_whitened;
        intrinsics_dof += c.intrinsics_dof;
      }
    }
  }
  if (pose_n > 0) row.pose_whitened_per_dof = pose / (6.0 * pose_n);
  if (pose_floor_n > 0) row.pose_floor_whitened_per_dof = pose_floor / (6.0 * pose_floor_n);
  if (intrinsics_dof > 0) row.intrinsics_whitened_per_dof = intrinsics / intrinsics_dof;
  return row;
}

}  // namespace

std::vector<CameraBoundComparison> CompareWithBound(const GroundTruth& truth,
                                                    const MapEstimate& map,
                                                    const CramerRaoBound& bound,
                                                    const std::optional<Pose2>& alignment) {
  std::vector<CameraBoundComparison> out;
  for (const CameraPoseEstimate& estimate : map.cameras) {
    const CameraTruth* t = truth.FindCamera(estimate.cam);
    const CameraBound* b = bound.FindCamera(estimate.cam);
    if (t == nullptr || b == nullptr) continue;
    CameraBoundComparison c;
    c.cam = estimate.cam;
    const Vec6 e = CameraPoseError(estimate.T_world_cam, t->T_world_cam);
    c.position_sq_m2 = e.head<3>().squaredNorm();
    c.position_bound_m2 = b->pose.topLeftCorner<3, 3>().trace();
    c.orientation_sq_rad2 = e.tail<3>().squaredNorm();
    c.orientation_bound_rad2 = b->pose.bottomRightCorner<3, 3>().trace();
    c.pose_whitened = Nees(e, b->pose);
    c.pose_floor_whitened =
        Nees(FloorChartMinus(estimate.T_world_cam, t->T_world_cam), b->pose_floor);
    if (alignment && b->has_position_aligned) {
      const Vec3 moved = Lift(*alignment) * estimate.T_world_cam.translation();
      c.position_aligned_sq_m2 = (moved - t->T_world_cam.translation()).squaredNorm();
      c.position_aligned_bound_m2 = b->position_aligned.trace();
    }
    const bool focal = b->intrinsics_estimated[0] && b->intrinsics_estimated[1];
    const bool principal = b->intrinsics_estimated[2] && b->intrinsics_estimated[3];
    if (estimate.intrinsics && (focal || principal)) {
      const IntrinsicsVector ek = estimate.intrinsics->camera.params - t->camera.params;
      if (focal) {
        c.focal_sq_px2 = ek.head<2>().squaredNorm();
        c.focal_bound_px2 = b->intrinsics(0, 0) + b->intrinsics(1, 1);
      }
      if (principal) {
        c.principal_sq_px2 = ek.segment<2>(2).squaredNorm();
        c.principal_bound_px2 = b->intrinsics(2, 2) + b->intrinsics(3, 3);
      }
      c.intrinsics_whitened =
          Whitened(ek, b->intrinsics, b->intrinsics_estimated, &c.intrinsics_dof);
    }
    out.push_back(c);
  }
  return out;
}

EfficiencyReport SummarizeEfficiency(const std::vector<std::vector<CameraBoundComparison>>& runs) {
  EfficiencyReport report;
  std::map<int, bool> cams;
  for (const auto& run : runs) {
    for (const CameraBoundComparison& c : run) cams[c.cam] = true;
  }
  for (const auto& [cam, unused] : cams) {
    report.cameras[cam] =
        Row(runs, [cam = cam](const CameraBoundComparison& c) { return c.cam == cam; });
  }
  report.pooled = Row(runs, [](const CameraBoundComparison&) { return true; });
  return report;
}

namespace {

nlohmann::ordered_json EfficiencyJson(const Efficiency& e) {
  const auto number = [](double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
  };
  return {{"efficiency", number(e.efficiency)},
          {"interval", {number(e.lower), number(e.upper)}},
          {"mean_bound", number(e.mean_bound)},
          {"mean_squared_error", number(e.mean_squared_error)},
          {"runs", e.runs},
          {"samples", e.samples}};
}

nlohmann::ordered_json RowJson(const EfficiencyRow& row) {
  const auto number = [](double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
  };
  return {{"position", EfficiencyJson(row.position)},
          {"position_aligned", EfficiencyJson(row.position_aligned)},
          {"orientation", EfficiencyJson(row.orientation)},
          {"focal", EfficiencyJson(row.focal)},
          {"principal_point", EfficiencyJson(row.principal)},
          {"pose_whitened_per_dof", number(row.pose_whitened_per_dof)},
          {"pose_floor_whitened_per_dof", number(row.pose_floor_whitened_per_dof)},
          {"intrinsics_whitened_per_dof", number(row.intrinsics_whitened_per_dof)}};
}

std::string Cell(const Efficiency& e) {
  char buffer[64];
  if (!std::isfinite(e.efficiency)) return "          -          ";
  std::snprintf(buffer, sizeof buffer, "%5.3f [%5.3f, %5.3f]", e.efficiency, e.lower, e.upper);
  return buffer;
}

std::string Line(const std::string& label, const EfficiencyRow& row) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, "  %-7s %s %s %s %s %s %7.3f %7.3f\n", label.c_str(),
                Cell(row.position).c_str(), Cell(row.position_aligned).c_str(),
                Cell(row.orientation).c_str(), Cell(row.focal).c_str(), Cell(row.principal).c_str(),
                row.pose_whitened_per_dof, row.intrinsics_whitened_per_dof);
  return buffer;
}

}  // namespace

std::string EfficiencyReportJson(const EfficiencyReport& report) {
  nlohmann::ordered_json j;
  j["pooled"] = RowJson(report.pooled);
  nlohmann::ordered_json cameras = nlohmann::ordered_json::object();
  for (const auto& [cam, row] : report.cameras) cameras[std::to_string(cam)] = RowJson(row);
  j["cameras"] = cameras;
  return j.dump();
}

std::string EfficiencyRowJson(const EfficiencyRow& row) { return RowJson(row).dump(); }

std::string FormatEfficiencyTable(const std::string& name, const EfficiencyReport& report) {
  char header[512];
  std::snprintf(header, sizeof header,
                "efficiency (bound / mean squared error, 95%% interval) of the %s:\n  %-7s "
                "%-21s %-21s %-21s %-21s %-21s %7s %7s\n",
                name.c_str(), "camera", "position", "position aligned", "orientation", "fx, fy",
                "cx, cy", "pose w.", "K w.");
  std::string out = header;
  for (const auto& [cam, row] : report.cameras) out += Line(std::to_string(cam), row);
  out += Line("pooled", report.pooled);
  out +=
      "  (pose w., K w.: mean e^T B^-1 e per dof against the bound B; 1 for an efficient "
      "estimator)\n";
  return out;
}

}  // namespace camnet
