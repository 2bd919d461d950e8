#include "camnet/experiment/nees_study.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "camnet/eval/metrics.h"
#include "camnet/eval/nees.h"
#include "camnet/geometry/pose3.h"
#include "camnet/pipeline/ekf_ground_truth.h"
#include "camnet/pipeline/run_mapping.h"
#include "camnet/sim/scenario_runner.h"
#include "experiment/pooled_nees_json.h"

namespace camnet {
namespace {

using Json = nlohmann::ordered_json;

}  // namespace

NeesSeedResult RunNeesSeed(const NeesStudyOptions& study, int seed) {
  const auto start = std::chrono::steady_clock::now();
  const Dataset dataset = RunScenario(study.scenario, seed).dataset;
  const GroundTruth& truth = *dataset.groundtruth;
  SessionOptions options;
  options.config = study.config;
  if (study.config.ekf.truth_jacobians || study.linearity_probe) {
    options.ekf_truth = EkfTruthFromGroundTruth(truth);
  }
  options.ekf_linearity_probe = study.linearity_probe;
  if (study.true_intrinsics) {
    for (const CameraTruth& camera : truth.cameras) {
      options.known_intrinsics[camera.cam] = camera.camera;
    }
  }
  const MappingOutcome outcome = RunMapping(dataset, {}, options, false);
  const MappingRun& run = outcome.session.ekf;
  const Evaluation e = Evaluate(dataset, run.results);

  NeesSeedResult r;
  r.seed = seed;
  for (const CameraMetrics& c : e.estimate.cameras) r.camera_nees[c.cam] = c.nees;
  r.robot_nees = e.estimate.robot.final_nees;
  r.camera_rmse_m = e.estimate.camera_position_rmse_m;
  r.ate_m = e.estimate.robot.ate_rmse_m;
  r.dr_ate_m = e.dead_reckoning->robot.ate_rmse_m;
  r.dr_camera_rmse_m = e.dead_reckoning->camera_position_rmse_m;
  for (const CameraMetrics& c : e.dead_reckoning->cameras) r.dr_camera_nees[c.cam] = c.nees;
  r.dr_robot_nees = e.dead_reckoning->robot.final_nees;
  r.accepted = run.statistics.num_accepted;
  r.rejected = run.statistics.num_rejected;
  r.delayed_placements = run.statistics.num_delayed_placements;
  r.linearity = outcome.session.ekf_linearity;
  double sum = 0.0;
  const std::vector<RelativePoseMeasurement>& measurements = outcome.session.prepared.measurements;
  for (const RelativePoseMeasurement& z : measurements) {
    const Pose2 robot = *TruthAt(truth.robot, z.t_ns);
    const Pose3 T_world_cam = truth.FindCamera(z.cam)->T_world_cam;
    sum += Nees(BoxMinus(z.T_cam_robot, Inverse(T_world_cam) * Lift(robot)), z.covariance);
  }
  r.measurement_nees = measurements.empty() ? std::nan("") : sum / measurements.size();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

NeesStudySummary SummarizeNeesStudy(const std::vector<NeesSeedResult>& results) {
  NeesStudySummary s;
  std::map<int, std::vector<double>> per_camera, dr_per_camera;
  std::vector<double> pooled, robot, dr_pooled, dr_robot;
  std::vector<double> cam_rmse, ate, dr_ate, dr_cam, z_nees, rejected_fraction, seconds;
  for (const NeesSeedResult& r : results) {
    for (const auto& [cam, nees] : r.camera_nees) {
      per_camera[cam].push_back(nees);
      pooled.push_back(nees);
    }
    robot.push_back(r.robot_nees);
    for (const auto& [cam, nees] : r.dr_camera_nees) {
      dr_per_camera[cam].push_back(nees);
      dr_pooled.push_back(nees);
    }
    dr_robot.push_back(r.dr_robot_nees);
    s.gated_out += r.rejected;
    s.observations += r.accepted + r.rejected;
    s.delayed_placements += r.delayed_placements;
    cam_rmse.push_back(r.camera_rmse_m);
    ate.push_back(r.ate_m);
    dr_ate.push_back(r.dr_ate_m);
    dr_cam.push_back(r.dr_camera_rmse_m);
    z_nees.push_back(r.measurement_nees);
    rejected_fraction.push_back(static_cast<double>(r.rejected) /
                                std::max(1, r.accepted + r.rejected));
    seconds.push_back(r.seconds);
  }
  for (const auto& [cam, v] : per_camera) s.cameras[cam] = PoolNees(v, 6);
  s.cameras_pooled = PoolNees(pooled, 6);
  s.robot_final = PoolNees(robot, 3);
  for (const auto& [cam, v] : dr_per_camera) s.dead_reckoning_cameras[cam] = PoolNees(v, 6);
  s.dead_reckoning_cameras_pooled = PoolNees(dr_pooled, 6);
  s.dead_reckoning_robot_final = PoolNees(dr_robot, 3);
  s.camera_position_rmse_m = FiniteMean(cam_rmse);
  s.dead_reckoning_camera_position_rmse_m = FiniteMean(dr_cam);
  s.robot_ate_m = FiniteMean(ate);
  s.odometry_only_ate_m = FiniteMean(dr_ate);
  s.measurement_nees = FiniteMean(z_nees);
  s.gated_out_fraction = FiniteMean(rejected_fraction);
  s.seconds_per_seed = FiniteMean(seconds);
  return s;
}

std::string NeesStudyJson(const std::string& scenario_file, int seeds, int first_seed,
                          double odometry_noise_scale, const NeesStudyOptions& options,
                          const NeesStudySummary& s, const std::string& linearity_json) {
  const MappingPipelineOptions& pipeline = options.config.pipeline;
  const EkfOptions& ekf = options.config.ekf;
  Json j;
  j["scenario"] = scenario_file;
  j["seeds"] = seeds;
  j["first_seed"] = first_seed;
  j["odometry_noise_scale"] = odometry_noise_scale;
  const OdometryNoise& noise = options.scenario.options.odometry_noise;
  j["odometry_noise"] = {{"k_d", noise.k_d}, {"k_r", noise.k_r}, {"k_drift", noise.k_drift}};
  j["true_intrinsics"] = options.true_intrinsics;
  j["intrinsics_in_measurement_covariance"] = pipeline.intrinsics_in_measurement_covariance;
  j["gate_chi2"] = ekf.gate_chi2;
  j["shared_error"] = SharedErrorModelName(ekf.shared_error);
  j["delayed_camera_placement"] = pipeline.delayed_camera_placement;
  j["first_estimate_jacobians"] = ekf.first_estimate_jacobians;
  j["first_estimate_propagation"] = ekf.first_estimate_propagation;
  j["ekf_jacobians"] = EkfJacobiansName(ekf);
  for (const auto& [cam, pooled] : s.cameras)
    j["cameras"][std::to_string(cam)] = PooledNeesJson(pooled);
  j["cameras_pooled"] = PooledNeesJson(s.cameras_pooled);
  j["robot_final"] = PooledNeesJson(s.robot_final);
  for (const auto& [cam, pooled] : s.dead_reckoning_cameras)
    j["dead_reckoning_cameras"][std::to_string(cam)] = PooledNeesJson(pooled);
  j["dead_reckoning_cameras_pooled"] = PooledNeesJson(s.dead_reckoning_cameras_pooled);
  j["dead_reckoning_robot_final"] = PooledNeesJson(s.dead_reckoning_robot_final);
  j["gated_out"] = s.gated_out;
  j["observations"] = s.observations;
  j["delayed_placements"] = s.delayed_placements;
  j["camera_position_rmse_m"] = s.camera_position_rmse_m;
  j["dead_reckoning_camera_position_rmse_m"] = s.dead_reckoning_camera_position_rmse_m;
  j["robot_ate_m"] = s.robot_ate_m;
  j["odometry_only_ate_m"] = s.odometry_only_ate_m;
  j["measurement_nees"] = s.measurement_nees;
  j["gated_out_fraction"] = s.gated_out_fraction;
  j["seconds_per_seed"] = s.seconds_per_seed;
  if (!linearity_json.empty()) j["linearity"] = Json::parse(linearity_json);
  return j.dump(2) + "\n";
}

}  // namespace camnet
