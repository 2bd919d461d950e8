#pragma once
// metrics.json, the file `camnet eval` writes: one object per map with the keys below (units in
// the names; NaN becomes null), plus the innovation statistics.
//
//   {
//     "format": "camnet-metrics", "version": 1, "dataset": "...",
//     "estimate": {
//       "source": "ekf",
//       "robot_ate_m", "robot_ate_max_m", "robot_ate_aligned_m", "robot_alignment_deg",
//       "robot_num_poses", "robot_final_position_error_m",
//       "robot_final_heading_error_deg", "robot_final_nees", "robot_final_nees_dof": 3,
//       "robot_max_jump_m",
//       "camera_position_rmse_m", "camera_position_max_m", "camera_position_rmse_aligned_m",
//       "camera_orientation_rmse_deg", "camera_orientation_max_deg", "camera_nees_mean",
//       "camera_nees_dof": 6, "camera_nees_floor_mean" (the same NEES in the floor chart,
//       camnet/eval/nees.h), "ellipse_area_3sigma_sum_m2", "num_cameras_mapped",
//       "unmapped_cameras": [...], "cameras": [{"cam", "position_error_m", "orientation_error_deg",
//       "nees", "nees_floor",
//                    "ellipse_area_3sigma_m2", "error_box_minus": [6], "position_std_m": [3],
//                    "orientation_std_deg": [3]}, ...]
//     },
//     "dead_reckoning": { same keys } (when the results have it),
//     "innovations": {"num_observations", "num_accepted", "num_rejected", "mean_chi2",
//                     "mean_chi2_accepted"},
//     "camera_moves": [{"cam", "new_cam", "t_onset_ns", "t_detected_ns", "window", "gated",
//                       "median_chi2"}, ...]   (cameras found moved; docs/reliability.md)
//   }

#include <filesystem>
#include <string>

#include "camnet/eval/metrics.h"

namespace camnet {

// One map's object (the "estimate" value above), as JSON text, so tools that build larger
// reports (camnet compare) can embed it.
std::string MapMetricsJson(const MapMetrics& metrics);

// The whole document, pretty-printed with two-space indentation.
std::string EvaluationJson(const Evaluation& evaluation);

// Writes EvaluationJson atomically (temporary file renamed over `path`). Throws
// std::runtime_error on I/O failure.
void WriteMetricsJson(const std::filesystem::path& path, const Evaluation& evaluation);

}  // namespace camnet
