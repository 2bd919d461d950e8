#include "camnet/experiment/compare_study.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <numbers>
#include <utility>

#include "camnet/eval/intrinsics_errors.h"
#include "camnet/eval/metrics.h"
#include "camnet/pipeline/cramer_rao.h"
#include "camnet/pipeline/ekf_ground_truth.h"
#include "camnet/pipeline/run_mapping.h"
#include "camnet/sim/scenario_runner.h"
#include "camnet/target/target_config.h"

namespace camnet {
namespace {

using Json = nlohmann::ordered_json;

BackendSeedResult Summarize(const MapMetrics& m) {
  BackendSeedResult r;
  r.ate_m = m.robot.ate_rmse_m;
  r.ate_aligned_m = m.robot.ate_aligned_rmse_m;
  r.alignment_turn_deg = m.robot.alignment
                             ? std::abs(m.robot.alignment->theta) * 180.0 / std::numbers::pi
                             : std::nan("");
  r.max_jump_m = m.robot.max_jump_m;
  r.camera_rmse_m = m.camera_position_rmse_m;
  r.camera_rmse_aligned_m = m.camera_position_rmse_aligned_m;
  r.camera_orientation_rmse_deg = m.camera_orientation_rmse_deg;
  r.robot_nees = m.robot.final_nees;
  r.camera_joint_nees = {std::nan(""), std::nan("")};
  r.focal_rmse_px = std::nan("");
  r.principal_rmse_px = std::nan("");
  r.seconds = std::nan("");
  for (const CameraMetrics& c : m.cameras) {
    r.camera_nees[0].push_back(c.nees);
    r.camera_nees[1].push_back(c.nees_floor);
    r.camera_nees_parts[0].push_back(c.nees_xy);
    r.camera_nees_parts[1].push_back(c.nees_z);
    r.camera_nees_parts[2].push_back(c.nees_tilt);
    r.camera_nees_parts[3].push_back(c.nees_yaw);
    r.camera_nees_parts[4].push_back(c.nees_floor_xy);
  }
  return r;
}

void SetIntrinsicsErrors(const MapEstimate& map, const GroundTruth& truth, BackendSeedResult* r) {
  const IntrinsicsErrors errors = ComputeIntrinsicsErrors(map, truth);
  r->focal_rmse_px = errors.focal_rmse_px;
  r->principal_rmse_px = errors.principal_point_rmse_px;
}

void SetJointNees(const GroundTruth& truth, const MapEstimate& map,
                  const Eigen::MatrixXd& joint_covariance, BackendSeedResult* r) {
  r->camera_joint_nees = {JointCameraNees(truth, map, joint_covariance),
                          JointCameraNees(truth, map, joint_covariance, PoseChart::kFloor)};
  r->camera_joint_dof = 6 * static_cast<int>(map.cameras.size());
}

// A metric of the means table and how to read it off one back-end's result.
struct RowSpec {
  const char* key;
  const char* label;
  const char* unit;
  double (*get)(const BackendSeedResult&);
};

const std::vector<RowSpec>& RowSpecs() {
  static const std::vector<RowSpec> rows = {
      {"robot_ate_m", "robot ATE", "m", [](const BackendSeedResult& b) { return b.ate_m; }},
      {"robot_ate_aligned_m", "  aligned (SE(2))", "m",
       [](const BackendSeedResult& b) { return b.ate_aligned_m; }},
      {"robot_alignment_turn_deg", "  |turn of that alignment|", "deg",
       [](const BackendSeedResult& b) { return b.alignment_turn_deg; }},
      {"robot_max_jump_m", "robot max jump", "m",
       [](const BackendSeedResult& b) { return b.max_jump_m; }},
      {"camera_position_rmse_m", "camera position RMSE", "m",
       [](const BackendSeedResult& b) { return b.camera_rmse_m; }},
      {"camera_position_rmse_aligned_m", "  aligned (SE(2))", "m",
       [](const BackendSeedResult& b) { return b.camera_rmse_aligned_m; }},
      {"camera_orientation_rmse_deg", "camera orientation RMSE", "deg",
       [](const BackendSeedResult& b) { return b.camera_orientation_rmse_deg; }},
      {"final_robot_nees", "final robot NEES (3 dof)", "",
       [](const BackendSeedResult& b) { return b.robot_nees; }},
      {"focal_rmse_px", "fx, fy error RMSE", "px",
       [](const BackendSeedResult& b) { return b.focal_rmse_px; }},
      {"principal_point_rmse_px", "cx, cy error RMSE", "px",
       [](const BackendSeedResult& b) { return b.principal_rmse_px; }},
      {"run_time_s", "run time", "s", [](const BackendSeedResult& b) { return b.seconds; }},
  };
  return rows;
}

const BackendSeedResult& Of(const CompareSeedResult& r, int backend) {
  return backend == 0 ? r.ekf : r.smoother;
}

Json TestsJson(const CameraNeesTests& t, const std::string& key, Json* j) {
  (*j)["camera_nees" + key + "_average"] = t.pooled.average;
  (*j)["camera_nees" + key + "_samples"] = t.pooled.samples;
  (*j)["camera_nees" + key + "_band"] = {t.pooled.band.lower, t.pooled.band.upper};
  (*j)["camera_nees" + key + "_inside_band"] = t.pooled.inside;
  if (t.joint.dof > 0) {
    (*j)["camera_joint_nees" + key] = {{"per_dof", t.joint.per_dof},
                                       {"seeds", t.joint.seeds},
                                       {"dof", t.joint.dof},
                                       {"band", {t.joint.lower, t.joint.upper}},
                                       {"inside_band", t.joint.inside}};
  }
  if (t.per_seed.interval.count >= 2) {
    (*j)["camera_nees" + key + "_per_seed"] = {
        {"seeds", t.per_seed.interval.count},
        {"mean", t.per_seed.interval.mean},
        {"interval", {t.per_seed.interval.lower, t.per_seed.interval.upper}},
        {"contains_6", t.per_seed.contains_dof},
        {"median", t.per_seed.median}};
  }
  return *j;
}

}  // namespace

const std::array<const char*, 5>& CameraNeesPartNames() {
  static const std::array<const char*, 5> names = {"xy", "z", "tilt", "yaw", "floor_xy"};
  return names;
}

const std::array<int, 5>& CameraNeesPartDof() {
  static const std::array<int, 5> dof = {2, 1, 2, 1, 2};
  return dof;
}

CompareSeedResult RunCompareSeed(const CompareStudyOptions& study, int seed) {
  const Dataset dataset = RunScenario(study.scenario, seed).dataset;
  const GroundTruth& truth = *dataset.groundtruth;
  SessionOptions options;
  options.config = study.config;
  options.config.smoothing.joint_camera_covariance = true;  // for the joint NEES
  options.ekf_joint_camera_covariance = true;
  if (study.config.ekf.truth_jacobians) options.ekf_truth = EkfTruthFromGroundTruth(truth);
  if (study.truth_intrinsics) {
    for (const CameraTruth& camera : truth.cameras) {
      options.known_intrinsics[camera.cam] = camera.camera;
    }
    options.config.smoothing.smoother.intrinsics = SmootherIntrinsics::kFixed;
  }
  const MappingOutcome outcome = RunMapping(dataset, {}, options, true);
  const SessionResults& session = outcome.session;
  const SmoothingRun& smoothed = *session.smoother;

  CompareSeedResult out;
  out.seed = seed;
  const MapEstimate& ekf_map = session.ekf.results.estimate;
  const MapMetrics ekf_metrics = ComputeMapMetrics(truth, ekf_map, &dataset.odometry);
  out.ekf = Summarize(ekf_metrics);
  out.ekf.seconds = session.ekf.statistics.seconds;
  SetJointNees(truth, ekf_map, session.ekf_camera_joint_covariance, &out.ekf);
  SetIntrinsicsErrors(ekf_map, truth, &out.ekf);

  const MapEstimate& smoothed_map = smoothed.run.results.estimate;
  const MapMetrics smoother_metrics = ComputeMapMetrics(truth, smoothed_map, &dataset.odometry);
  out.smoother = Summarize(smoother_metrics);
  out.smoother.seconds = smoothed.seconds;
  out.smoother.ok = smoothed.summary.usable && smoothed.summary.covariance_ok;
  SetJointNees(truth, smoothed_map, smoothed.camera_joint_covariance, &out.smoother);
  SetIntrinsicsErrors(smoothed_map, truth, &out.smoother);
  out.smoother_start = smoothed.chosen_start;
  out.starts = smoothed.starts;
  out.final_cost = smoothed.summary.final_cost;
  out.truth_start_cost = std::nan("");
  const MappingPipeline pipeline(options.config.pipeline);
  const TargetModel target = LoadTarget(dataset.target_config);
  if (study.check_optimum) {
    const SmootherStart from_truth =
        SolveFromStart(pipeline, session.run, session.prepared, target, options.config.smoothing,
                       MapEstimateFromTruth(truth));
    if (from_truth.usable) out.truth_start_cost = from_truth.final_cost;
  }
  out.odometry = Summarize(ComputeMapMetrics(truth, *session.ekf.results.dead_reckoning, nullptr));
  if (study.crlb) {
    // The bound of the problem the smoother solved: the session's calibrations and
    // measurements, with the simulated dataset's truth.
    const CramerRaoBound bound = ComputeCramerRaoBound(pipeline, dataset, session.prepared, target,
                                                       options.config.smoothing);
    out.ekf_bound = CompareWithBound(truth, ekf_map, bound, ekf_metrics.robot.alignment);
    out.smoother_bound =
        CompareWithBound(truth, smoothed_map, bound, smoother_metrics.robot.alignment);
  }
  return out;
}

CompareStudySummary SummarizeCompareStudy(const std::vector<CompareSeedResult>& results) {
  CompareStudySummary summary;
  for (const RowSpec& spec : RowSpecs()) {
    CompareStudyRow row{spec.key, spec.label, spec.unit};
    std::vector<double> e, s, o, ratio;
    for (const CompareSeedResult& r : results) {
      e.push_back(spec.get(r.ekf));
      s.push_back(spec.get(r.smoother));
      o.push_back(spec.get(r.odometry));
      ratio.push_back(spec.get(r.smoother) / spec.get(r.ekf));
    }
    row.ekf = FiniteMean(e);
    row.smoother = FiniteMean(s);
    row.odometry = FiniteMean(o);
    row.mean_of_ratios = FiniteMean(ratio);
    summary.rows.push_back(row);
  }
  for (int backend = 0; backend < 2; ++backend) {
    for (int chart = 0; chart < 2; ++chart) {
      std::vector<double> pooled, joint;
      std::vector<int> joint_dof;
      std::vector<std::vector<double>> per_seed;
      for (const CompareSeedResult& r : results) {
        const BackendSeedResult& b = Of(r, backend);
        pooled.insert(pooled.end(), b.camera_nees[chart].begin(), b.camera_nees[chart].end());
        per_seed.push_back(b.camera_nees[chart]);
        joint.push_back(b.camera_joint_nees[chart]);
        joint_dof.push_back(b.camera_joint_dof);
      }
      CameraNeesTests& tests = summary.camera_nees[backend][chart];
      tests.pooled = PoolNees(pooled, 6);
      tests.joint = SumJointNees(joint, joint_dof);
      tests.per_seed = PerSeedAverages(per_seed, 6);
    }
    for (int p = 0; p < 5; ++p) {
      std::vector<double> part;
      for (const CompareSeedResult& r : results) {
        const BackendSeedResult& b = Of(r, backend);
        part.insert(part.end(), b.camera_nees_parts[p].begin(), b.camera_nees_parts[p].end());
      }
      summary.camera_nees_parts[backend][p] = FiniteMean(part);
    }
  }
  std::vector<double> cost, truth_cost;
  for (const CompareSeedResult& r : results) {
    ++summary.chosen_starts[r.smoother_start];
    summary.smoother_failed_seeds += r.smoother.ok ? 0 : 1;
    cost.push_back(r.final_cost);
    truth_cost.push_back(r.truth_start_cost);
  }
  summary.optimum = OptimalityGapOf(cost, truth_cost);
  for (int backend = 0; backend < 2; ++backend) {
    std::vector<std::vector<CameraBoundComparison>> runs;
    for (const CompareSeedResult& r : results) {
      runs.push_back(backend == 0 ? r.ekf_bound : r.smoother_bound);
      summary.seed_efficiency[backend].push_back(SummarizeEfficiency({runs.back()}).pooled);
    }
    summary.efficiency[backend] = SummarizeEfficiency(runs);
  }
  return summary;
}

std::string CompareStudyJson(const std::string& scenario_file, int first_seed,
                             double odometry_noise_scale, const CompareStudyOptions& options,
                             const std::vector<CompareSeedResult>& results,
                             const CompareStudySummary& summary) {
  Json j;
  j["scenario"] = scenario_file;
  j["seeds"] = results.size();
  j["first_seed"] = first_seed;
  j["odometry_noise_scale"] = odometry_noise_scale;
  j["pixel_sigma"] = options.scenario.options.observation.pixel_sigma;
  j["truth_intrinsics"] = options.truth_intrinsics;
  j["ekf_jacobians"] = EkfJacobiansName(options.config.ekf);
  j["smoother_uses_calibration_images"] = options.config.smoothing.use_calibration_images;
  for (const CompareStudyRow& row : summary.rows) {
    j["ekf"][row.key] = row.ekf;
    j["smoother"][row.key] = row.smoother;
    j["odometry_only"][row.key] = row.odometry;
    j["ratio_of_means_smoother_over_ekf"][row.key] = row.smoother / row.ekf;
    j["mean_of_ratios_smoother_over_ekf"][row.key] = row.mean_of_ratios;
  }
  const char* names[] = {"ekf", "smoother"};
  for (int backend = 0; backend < 2; ++backend) {
    Json& b = j[names[backend]];
    TestsJson(summary.camera_nees[backend][0], "", &b);
    TestsJson(summary.camera_nees[backend][1], "_floor", &b);
    for (int p = 0; p < 5; ++p) {
      b["camera_nees_parts"][CameraNeesPartNames()[p]] = summary.camera_nees_parts[backend][p];
    }
  }
  if (options.crlb) {
    for (int backend = 0; backend < 2; ++backend) {
      j["crlb"][names[backend]] = Json::parse(EfficiencyReportJson(summary.efficiency[backend]));
    }
  }
  j["smoother_failed_seeds"] = summary.smoother_failed_seeds;
  j["smoother_chosen_starts"] = summary.chosen_starts;
  if (options.check_optimum) {
    j["optimum_check"] = {{"relative_tolerance", summary.optimum.relative_tolerance},
                          {"seeds_above_truth_start", summary.optimum.seeds_above},
                          {"largest_relative_gap", summary.optimum.largest_gap}};
  }
  Json per_seed = Json::array();
  for (std::size_t i = 0; i < results.size(); ++i) {
    const CompareSeedResult& r = results[i];
    Json row;
    row["seed"] = r.seed;
    for (const auto& [name, b] : {std::pair<const char*, const BackendSeedResult*>{"ekf", &r.ekf},
                                  {"smoother", &r.smoother},
                                  {"odometry_only", &r.odometry}}) {
      row[name] = {{"robot_ate_m", b->ate_m},
                   {"robot_ate_aligned_m", b->ate_aligned_m},
                   {"camera_position_rmse_m", b->camera_rmse_m},
                   {"camera_position_rmse_aligned_m", b->camera_rmse_aligned_m},
                   {"camera_nees_mean", FiniteMean(b->camera_nees[0])},
                   {"camera_nees_floor_mean", FiniteMean(b->camera_nees[1])}};
      if (b != &r.odometry) {
        row[name]["camera_joint_nees"] = b->camera_joint_nees[0];
        row[name]["camera_joint_nees_floor"] = b->camera_joint_nees[1];
      }
    }
    if (options.crlb) {
      for (int backend = 0; backend < 2; ++backend) {
        row[names[backend]]["crlb"] =
            Json::parse(EfficiencyRowJson(summary.seed_efficiency[backend].at(i)));
      }
    }
    row["smoother"]["start"] = r.smoother_start;
    row["smoother"]["final_cost"] = r.final_cost;
    if (options.check_optimum) row["smoother"]["truth_start_cost"] = r.truth_start_cost;
    for (const SmootherStart& start : r.starts) {
      row["smoother"]["start_costs"][start.name] = start.usable ? Json(start.final_cost) : Json();
    }
    per_seed.push_back(row);
  }
  j["per_seed"] = per_seed;
  return j.dump(2) + "\n";
}

}  // namespace camnet
