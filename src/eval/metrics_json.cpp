// metrics.json (camnet/eval/metrics_json.h).

#include "camnet/eval/metrics_json.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <system_error>

#include "camnet/io/atomic_file.h"

namespace camnet {
namespace {

using nlohmann::json;

constexpr int kMetricsFormatVersion = 1;

json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

template <typename Vec>
json Numbers(const Vec& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(Number(v[i]));
  return a;
}

json MapObject(const MapMetrics& m) {
  json j;
  j["source"] = m.source;
  j["robot_ate_m"] = Number(m.robot.ate_rmse_m);
  j["robot_ate_max_m"] = Number(m.robot.ate_max_m);
  j["robot_ate_aligned_m"] = Number(m.robot.ate_aligned_rmse_m);
  j["robot_alignment_deg"] = m.robot.alignment
                                 ? Number(m.robot.alignment->theta * 180.0 / std::numbers::pi)
                                 : json(nullptr);
  j["robot_num_poses"] = m.robot.num_poses;
  j["robot_final_position_error_m"] = Number(m.robot.final_position_error_m);
  j["robot_final_heading_error_deg"] = Number(m.robot.final_heading_error_deg);
  j["robot_final_nees"] = Number(m.robot.final_nees);
  j["robot_final_nees_dof"] = 3;
  j["robot_max_jump_m"] = Number(m.robot.max_jump_m);
  j["camera_position_rmse_m"] = Number(m.camera_position_rmse_m);
  j["camera_position_max_m"] = Number(m.camera_position_max_m);
  j["camera_position_rmse_aligned_m"] = Number(m.camera_position_rmse_aligned_m);
  j["camera_orientation_rmse_deg"] = Number(m.camera_orientation_rmse_deg);
  j["camera_orientation_max_deg"] = Number(m.camera_orientation_max_deg);
  j["camera_nees_mean"] = Number(m.camera_nees_mean);
  j["camera_nees_dof"] = 6;
  j["camera_nees_floor_mean"] = Number(m.camera_nees_floor_mean);
  j["ellipse_area_3sigma_sum_m2"] = Number(m.ellipse_area_3sigma_sum_m2);
  j["num_cameras_mapped"] = m.cameras.size();
  j["unmapped_cameras"] = m.unmapped_cameras;
  json cameras = json::array();
  for (const CameraMetrics& c : m.cameras) {
    json cj;
    cj["cam"] = c.cam;
    cj["position_error_m"] = Number(c.position_error_m);
    cj["orientation_error_deg"] = Number(c.orientation_error_deg);
    cj["nees"] = Number(c.nees);
    cj["nees_floor"] = Number(c.nees_floor);
    cj["ellipse_area_3sigma_m2"] = Number(c.ellipse_area_3sigma_m2);
    cj["error_box_minus"] = Numbers(c.error);
    cj["position_std_m"] = Numbers(c.position_std_m);
    cj["orientation_std_deg"] = Numbers(c.orientation_std_deg);
    cameras.push_back(cj);
  }
  j["cameras"] = cameras;
  return j;
}

}  // namespace

std::string MapMetricsJson(const MapMetrics& metrics) { return MapObject(metrics).dump(2); }

std::string EvaluationJson(const Evaluation& e) {
  json j;
  j["format"] = "camnet-metrics";
  j["version"] = kMetricsFormatVersion;
  j["dataset"] = e.dataset_name;
  j["estimate"] = MapObject(e.estimate);
  if (e.dead_reckoning) j["dead_reckoning"] = MapObject(*e.dead_reckoning);
  json inn;
  inn["num_observations"] = e.innovations.num_observations;
  inn["num_accepted"] = e.innovations.num_accepted;
  inn["num_rejected"] = e.innovations.num_rejected;
  inn["mean_chi2"] = Number(e.innovations.mean_chi2);
  inn["mean_chi2_accepted"] = Number(e.innovations.mean_chi2_accepted);
  j["innovations"] = inn;
  json moves = json::array();
  for (const CameraMoveReport& m : e.camera_moves) {
    moves.push_back({{"cam", m.cam},
                     {"new_cam", m.new_cam},
                     {"t_onset_ns", m.t_onset_ns},
                     {"t_detected_ns", m.t_detected_ns},
                     {"window", m.window},
                     {"gated", m.gated},
                     {"median_chi2", Number(m.median_chi2)}});
  }
  j["camera_moves"] = moves;
  return j.dump(2) + "\n";
}

void WriteMetricsJson(const std::filesystem::path& path, const Evaluation& evaluation) {
  WriteFileAtomically(path, EvaluationJson(evaluation));
}

}  // namespace camnet
