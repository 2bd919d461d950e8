#include "camnet/experiment/compare_report.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "camnet/eval/intrinsics_errors.h"
#include "camnet/eval/metrics_json.h"

namespace camnet {
namespace {

using Json = nlohmann::ordered_json;

// The intrinsics errors against the ground truth as JSON (px for fx, fy, cx, cy).
Json IntrinsicsErrorsJson(const MapEstimate& estimate, const GroundTruth& truth) {
  const IntrinsicsErrors errors = ComputeIntrinsicsErrors(estimate, truth);
  Json cameras = Json::array();
  for (const CameraIntrinsicsError& c : errors.cameras) {
    cameras.push_back(
        {{"cam", c.cam},
         {"error", std::vector<double>(c.error.data(), c.error.data() + kNumIntrinsics)}});
  }
  return Json{{"focal_rmse_px", errors.focal_rmse_px},
              {"principal_point_rmse_px", errors.principal_point_rmse_px},
              {"cameras", cameras}};
}

double Ratio(double a, double b) { return a != 0.0 ? b / a : NAN; }

}  // namespace

CompareReport MakeCompareReport(const Dataset& dataset, const MappingOutcome& outcome) {
  if (!dataset.groundtruth) {
    throw std::invalid_argument("dataset '" + dataset.name + "' has no ground truth");
  }
  if (!outcome.session.smoother) {
    throw std::invalid_argument("MakeCompareReport: the run was mapped without the smoother");
  }
  const GroundTruth& truth = *dataset.groundtruth;
  CompareReport report;
  report.ekf = ComputeMapMetrics(truth, outcome.session.ekf.results.estimate, &dataset.odometry);
  report.smoother =
      ComputeMapMetrics(truth, outcome.session.smoother->run.results.estimate, &dataset.odometry);
  report.ekf_seconds = outcome.session.ekf.statistics.seconds;
  report.prepare_seconds = outcome.detect_seconds + outcome.replay_seconds - report.ekf_seconds;
  report.smoother_seconds = outcome.session.smoother->seconds;
  return report;
}

std::string CompareReportJson(const Dataset& dataset, const MappingOutcome& outcome,
                              const SmoothingOptions& smoothing, const CompareReport& report) {
  const GroundTruth& truth = *dataset.groundtruth;
  const SmoothingRun& smoothed = *outcome.session.smoother;
  const SmootherSummary& summary = smoothed.summary;
  Json ekf_json = Json::parse(MapMetricsJson(report.ekf));
  ekf_json["run_time_s"] = report.ekf_seconds;
  ekf_json["intrinsics"] = IntrinsicsErrorsJson(outcome.session.ekf.results.estimate, truth);
  Json smoother_json = Json::parse(MapMetricsJson(report.smoother));
  smoother_json["run_time_s"] = report.smoother_seconds;
  smoother_json["solve_time_s"] = summary.solve_seconds;
  smoother_json["covariance_time_s"] = summary.covariance_seconds;
  smoother_json["iterations"] = summary.iterations;
  smoother_json["converged"] = summary.usable;
  smoother_json["covariance_ok"] = summary.covariance_ok;
  smoother_json["num_robot_poses"] = summary.num_robot_poses;
  smoother_json["num_corner_residuals"] = summary.num_corner_residuals;
  smoother_json["num_pose_residuals"] = summary.num_pose_residuals;
  smoother_json["num_measurements"] = smoothed.num_measurements;
  smoother_json["uses_calibration_images"] = smoothing.use_calibration_images;
  Json starts = Json::array();
  for (const SmootherStart& start : smoothed.starts) {
    starts.push_back({{"name", start.name},
                      {"usable", start.usable},
                      {"final_cost", start.final_cost},
                      {"iterations", start.iterations},
                      {"message", start.message}});
  }
  smoother_json["starts"] = starts;
  smoother_json["chosen_start"] = smoothed.chosen_start;
  smoother_json["intrinsics"] = IntrinsicsErrorsJson(smoothed.run.results.estimate, truth);
  const MapMetrics& e = report.ekf;
  const MapMetrics& s = report.smoother;
  const Json document{
      {"format", "camnet-compare"},
      {"version", 1},
      {"dataset", dataset.name},
      {"prepare_time_s", report.prepare_seconds},
      {"robot_max_jump_definition",
       "max over odometry steps k of |p_k - position of (pose_{k-1} o odometry_k)| (m)"},
      {"ekf", ekf_json},
      {"smoother", smoother_json},
      {"ratios_smoother_over_ekf",
       {{"robot_ate_m", Ratio(e.robot.ate_rmse_m, s.robot.ate_rmse_m)},
        {"robot_max_jump_m", Ratio(e.robot.max_jump_m, s.robot.max_jump_m)},
        {"camera_position_rmse_m", Ratio(e.camera_position_rmse_m, s.camera_position_rmse_m)},
        {"camera_orientation_rmse_deg",
         Ratio(e.camera_orientation_rmse_deg, s.camera_orientation_rmse_deg)}}}};
  return document.dump(2) + "\n";
}

}  // namespace camnet
