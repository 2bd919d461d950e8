#include "camnet/experiment/fault_study.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "camnet/eval/chi2.h"
#include "camnet/eval/metrics.h"
#include "camnet/experiment/study_statistics.h"
#include "camnet/geometry/pose3.h"
#include "camnet/pipeline/run_mapping.h"
#include "camnet/pipeline/smoothing.h"
#include "camnet/sim/scenario_runner.h"

namespace camnet {
namespace {

using Json = nlohmann::ordered_json;

struct Mapped {
  FaultRunResult result;
  std::vector<Simulator::AppliedMove> applied;
};

Mapped MapRun(const FaultStudyOptions& study, const Scenario& scenario, int seed) {
  const ScenarioRun run = RunScenario(scenario, seed);
  const Dataset& dataset = run.dataset;
  SessionOptions options;
  options.config = study.config;
  const MappingOutcome outcome = RunMapping(dataset, {}, options, study.smoother);
  const SessionResults& session = outcome.session;
  Mapped m;
  m.applied = run.camera_moves;
  FaultRunResult& r = m.result;
  r.outlier_tags = run.outlier_tags;
  const MapMetrics ekf =
      ComputeMapMetrics(*dataset.groundtruth, session.ekf.results.estimate, nullptr);
  r.ekf_camera_rmse_m = ekf.camera_position_rmse_m;
  r.ekf_camera_rmse_aligned_m = ekf.camera_position_rmse_aligned_m;
  if (session.smoother) {
    const MapMetrics smoothed =
        ComputeMapMetrics(*dataset.groundtruth, session.smoother->run.results.estimate, nullptr);
    r.smoother_camera_rmse_m = smoothed.camera_position_rmse_m;
    r.smoother_camera_rmse_aligned_m = smoothed.camera_position_rmse_aligned_m;
  }
  r.ekf_accepted = session.ekf.statistics.num_accepted;
  r.ekf_rejected = session.ekf.statistics.num_rejected;
  r.pose_failures = session.prepared.num_pose_failures;
  r.moves = session.ekf.results.camera_moves;
  if (session.smoother && session.smoother->move_test) {
    const PassMoveTest& test = *session.smoother->move_test;
    r.moves = test.moves;
    r.smoother_move_test = true;
    r.move_threshold = test.num_tests > 0 ? test.threshold : r.move_threshold;
    for (const PassMoveTest::Camera& camera : test.cameras) {
      for (const ChangePointSplit& split : camera.splits) {
        r.split_statistics.push_back(split.statistic);
        r.split_likelihood_ratios.push_back(split.likelihood_ratio);
      }
    }
    for (const Simulator::AppliedMove& move : run.camera_moves) {
      const CameraTruth* before = dataset.groundtruth->FindCamera(move.cam);
      for (const PassMoveTest::Camera& camera : test.cameras) {
        if (camera.cam != move.cam || before == nullptr) continue;
        for (std::size_t k = 0; k < camera.splits.size(); ++k) {
          const ChangePointSplit& split = camera.splits[k];
          const CameraPass& after = camera.passes[split.first_after];
          const CameraPass& last_before = camera.passes[split.first_after - 1];
          if (!(last_before.t_end_ns < move.t_ns && after.t_begin_ns >= move.t_ns)) continue;
          const Vec6 applied = BoxMinus(move.T_world_cam_after, before->T_world_cam);
          r.move_statistic = split.statistic;
          r.move_likelihood_ratio = split.likelihood_ratio;
          r.move_sigma_x_m = std::sqrt(split.covariance(0, 0));
          r.move_sigma_y_m = std::sqrt(split.covariance(1, 1));
          r.move_sigma_z_m = std::sqrt(split.covariance(2, 2));
          r.move_noncentrality = applied.dot(split.covariance.ldlt().solve(applied));
          if (std::isfinite(r.move_threshold) && std::isfinite(r.move_noncentrality)) {
            r.move_detection_probability =
                NoncentralChi2Sf(r.move_threshold, 6.0, std::max(0.0, r.move_noncentrality));
          }
          r.move_split_reported = camera.split == static_cast<int>(k);
        }
      }
    }
  }
  return m;
}

double Mean(const std::vector<FaultSeedResult>& results, double (*get)(const FaultSeedResult&)) {
  std::vector<double> values;
  for (const FaultSeedResult& r : results) values.push_back(get(r));
  return FiniteMean(values);
}

Json RunJson(const FaultRunResult& r) {
  Json moves = Json::array();
  for (const CameraMoveReport& m : r.moves) {
    moves.push_back({{"cam", m.cam},
                     {"new_cam", m.new_cam},
                     {"t_onset_ns", m.t_onset_ns},
                     {"t_detected_ns", m.t_detected_ns},
                     {"gated", m.gated},
                     {"window", m.window},
                     {"median_chi2", m.median_chi2}});
  }
  const auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json statistics = Json::array();
  for (double t : r.split_statistics) statistics.push_back(number(t));
  Json ratios = Json::array();
  for (double t : r.split_likelihood_ratios) ratios.push_back(number(t));
  return {{"ekf_camera_position_rmse_m", number(r.ekf_camera_rmse_m)},
          {"smoother_camera_position_rmse_m", number(r.smoother_camera_rmse_m)},
          {"ekf_camera_position_rmse_aligned_m", number(r.ekf_camera_rmse_aligned_m)},
          {"smoother_camera_position_rmse_aligned_m", number(r.smoother_camera_rmse_aligned_m)},
          {"ekf_accepted", r.ekf_accepted},
          {"ekf_rejected", r.ekf_rejected},
          {"pose_failures", r.pose_failures},
          {"outlier_tags", r.outlier_tags},
          {"camera_moves", moves},
          {"move_test", r.smoother_move_test ? "smoother_passes" : "ekf_gate"},
          {"move_threshold", number(r.move_threshold)},
          {"split_statistics", statistics},
          {"split_likelihood_ratios", ratios},
          {"move_statistic", number(r.move_statistic)},
          {"move_likelihood_ratio", number(r.move_likelihood_ratio)},
          {"move_sigma_m",
           {number(r.move_sigma_x_m), number(r.move_sigma_y_m), number(r.move_sigma_z_m)}},
          {"move_noncentrality", number(r.move_noncentrality)},
          {"move_detection_probability", number(r.move_detection_probability)},
          {"move_split_reported", r.move_split_reported}};
}

}  // namespace

FaultSeedResult RunFaultSeed(const FaultStudyOptions& options, int seed) {
  Scenario clean = options.scenario;
  clean.options.faults = FaultOptions{};
  FaultSeedResult out;
  out.seed = seed;
  out.clean = MapRun(options, clean, seed).result;
  const Mapped faulty = MapRun(options, options.scenario, seed);
  out.faulty = faulty.result;
  out.false_alarms_clean = static_cast<int>(out.clean.moves.size());
  out.moves_applied = static_cast<int>(faulty.applied.size());
  std::vector<bool> explained(out.faulty.moves.size(), false);
  for (const Simulator::AppliedMove& move : faulty.applied) {
    for (std::size_t i = 0; i < out.faulty.moves.size(); ++i) {
      const CameraMoveReport& report = out.faulty.moves[i];
      if (explained[i] || report.cam != move.cam || report.t_detected_ns < move.t_ns) continue;
      explained[i] = true;
      ++out.moves_detected;
      const double delay = static_cast<double>(report.t_detected_ns - move.t_ns) * 1e-9;
      out.max_delay_s = std::isnan(out.max_delay_s) ? delay : std::max(out.max_delay_s, delay);
      break;
    }
  }
  for (const bool e : explained) out.false_alarms_faulty += e ? 0 : 1;
  return out;
}

FaultStudySummary SummarizeFaultStudy(const std::vector<FaultSeedResult>& results) {
  FaultStudySummary s;
  s.seeds = static_cast<int>(results.size());
  s.ekf_clean_m = Mean(results, [](const FaultSeedResult& r) { return r.clean.ekf_camera_rmse_m; });
  s.ekf_faulty_m =
      Mean(results, [](const FaultSeedResult& r) { return r.faulty.ekf_camera_rmse_m; });
  s.smoother_clean_m =
      Mean(results, [](const FaultSeedResult& r) { return r.clean.smoother_camera_rmse_m; });
  s.smoother_faulty_m =
      Mean(results, [](const FaultSeedResult& r) { return r.faulty.smoother_camera_rmse_m; });
  s.ekf_clean_aligned_m =
      Mean(results, [](const FaultSeedResult& r) { return r.clean.ekf_camera_rmse_aligned_m; });
  s.ekf_faulty_aligned_m =
      Mean(results, [](const FaultSeedResult& r) { return r.faulty.ekf_camera_rmse_aligned_m; });
  s.smoother_clean_aligned_m = Mean(
      results, [](const FaultSeedResult& r) { return r.clean.smoother_camera_rmse_aligned_m; });
  s.smoother_faulty_aligned_m = Mean(
      results, [](const FaultSeedResult& r) { return r.faulty.smoother_camera_rmse_aligned_m; });
  for (const FaultSeedResult& r : results) {
    if (r.moves_applied > 0) {
      ++s.seeds_with_moves;
      if (r.moves_detected == r.moves_applied) ++s.seeds_all_moves_detected;
    }
    if (r.false_alarms_clean > 0) ++s.seeds_false_alarm_clean;
    if (r.false_alarms_faulty > 0) ++s.seeds_false_alarm_faulty;
  }
  return s;
}

std::string FaultStudyJson(const std::string& scenario_file, const std::string& faults_file,
                           int first_seed, const FaultStudyOptions& options,
                           const std::vector<FaultSeedResult>& results,
                           const FaultStudySummary& summary) {
  const FaultOptions& f = options.scenario.options.faults;
  Json j;
  j["format"] = "camnet-fault-study";
  j["scenario"] = scenario_file;
  j["faults_file"] = faults_file;
  j["first_seed"] = first_seed;
  j["seeds"] = summary.seeds;
  j["faults"] = {{"wrong_tag_id_fraction", f.wrong_tag_id_fraction},
                 {"corrupted_corner_fraction", f.corrupted_corner_fraction},
                 {"corner_displacement_px", f.corner_displacement_px},
                 {"camera_moves", static_cast<int>(f.camera_moves.size())},
                 {"image_gaps", static_cast<int>(f.image_gaps.size())},
                 {"clock_jumps", static_cast<int>(f.clock_jumps.size())}};
  j["move_window"] = options.config.pipeline.move_window;
  j["move_min_gated"] = options.config.pipeline.move_min_gated;
  const SmootherMoveTestOptions& mt = options.config.smoothing.move_test;
  j["smoother_move_test"] = {{"enabled", mt.enabled && options.smoother},
                             {"pass_gap_s", mt.pass_gap_s},
                             {"false_alarm_rate", mt.false_alarm_rate},
                             {"min_pass_measurements", mt.min_pass_measurements}};
  j["summary"] = {
      {"ekf_camera_position_rmse_clean_m", summary.ekf_clean_m},
      {"ekf_camera_position_rmse_faulty_m", summary.ekf_faulty_m},
      {"ekf_ratio", summary.ekf_faulty_m / summary.ekf_clean_m},
      {"smoother_camera_position_rmse_clean_m", summary.smoother_clean_m},
      {"smoother_camera_position_rmse_faulty_m", summary.smoother_faulty_m},
      {"smoother_ratio", summary.smoother_faulty_m / summary.smoother_clean_m},
      {"ekf_camera_position_rmse_aligned_clean_m", summary.ekf_clean_aligned_m},
      {"ekf_camera_position_rmse_aligned_faulty_m", summary.ekf_faulty_aligned_m},
      {"smoother_camera_position_rmse_aligned_clean_m", summary.smoother_clean_aligned_m},
      {"smoother_camera_position_rmse_aligned_faulty_m", summary.smoother_faulty_aligned_m},
      {"seeds_with_moves", summary.seeds_with_moves},
      {"seeds_all_moves_detected", summary.seeds_all_moves_detected},
      {"seeds_false_alarm_clean", summary.seeds_false_alarm_clean},
      {"seeds_false_alarm_faulty", summary.seeds_false_alarm_faulty}};
  Json seeds = Json::array();
  for (const FaultSeedResult& r : results) {
    seeds.push_back(
        {{"seed", r.seed},
         {"clean", RunJson(r.clean)},
         {"faulty", RunJson(r.faulty)},
         {"moves_applied", r.moves_applied},
         {"moves_detected", r.moves_detected},
         {"max_delay_s", std::isfinite(r.max_delay_s) ? Json(r.max_delay_s) : Json(nullptr)},
         {"false_alarms_clean", r.false_alarms_clean},
         {"false_alarms_faulty", r.false_alarms_faulty}});
  }
  j["runs"] = seeds;
  return j.dump(2) + "\n";
}

}  // namespace camnet
