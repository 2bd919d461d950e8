// The smoother's solves for the moved-camera test (camnet/pipeline/smoother_move_test.h): the plain
// solve, the per-pass solve and the test, and the solve split at the moves found.

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "camnet/pipeline/pipeline_options.h"
#include "pipeline/smoothing_internal.h"

namespace camnet::pipeline_internal {
namespace {

// The preparation with each measurement (and detection) of a camera relabelled to
// id_of(cam, t_ns); every new identity shares its camera's calibration and lens.
template <typename IdOf>
PreparedRun Relabelled(PreparedRun prepared, const IdOf& id_of) {
  const auto relabel = [&](int* cam, std::int64_t t_ns) {
    const int id = id_of(*cam, t_ns);
    if (id == *cam) return;
    if (prepared.calibrations.count(id) == 0) {
      // The outcome keeps the camera's id: the results name the new identity's lens by it.
      prepared.calibrations[id] = prepared.calibrations.at(*cam);
    }
    prepared.same_lens[id] = *cam;
    *cam = id;
  };
  for (RelativePoseMeasurement& z : prepared.measurements) relabel(&z.cam, z.t_ns);
  for (ImageObservation& detection : prepared.detections) relabel(&detection.cam, detection.t_ns);
  return prepared;
}

// `estimate` with a copy of camera `from`'s entry as camera `to` (when it has `from`).
void CopyCamera(MapEstimate* estimate, int from, int to, const Pose3* pose = nullptr) {
  for (const CameraPoseEstimate& c : estimate->cameras) {
    if (c.cam != from) continue;
    CameraPoseEstimate copy = c;
    copy.cam = to;
    if (pose != nullptr) copy.T_world_cam = *pose;
    estimate->cameras.push_back(copy);
    return;
  }
}

}  // namespace

SmoothingRun RunSmoothingWithMoveTest(const MappingPipeline& pipeline, const Dataset& dataset,
                                      const PreparedRun& prepared, const TargetModel& target,
                                      const SmoothingOptions& options,
                                      const MapEstimate* filter_estimate,
                                      const PipelineProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  SmoothingOptions once = options;
  once.move_test.enabled = false;
  // 1. The plain solve (every start): the answer when nothing moved, and the start of the
  // per-pass solve, so that one begins in the plain solve's basin.
  SmoothingRun plain =
      RunSmoothingOnce(pipeline, dataset, prepared, target, once, filter_estimate, progress);
  const auto test_start = std::chrono::steady_clock::now();
  // 2. Every pass of every camera its own pose (same lens), the calibration images measured.
  const PreparedRun measured = SmootherInput(pipeline, target, prepared, options);
  const std::vector<CameraPass> passes = FindCameraPasses(measured.measurements, options.move_test);
  const PreparedRun per_pass = Relabelled(
      measured, [&](int cam, std::int64_t t_ns) { return PassIdentity(passes, cam, t_ns); });
  SmoothingOptions per_pass_options = once;
  per_pass_options.use_calibration_images = false;  // measured above
  per_pass_options.joint_camera_covariance = true;
  per_pass_options.smoother.compute_covariance = true;
  MapEstimate per_pass_start = plain.run.results.estimate;
  per_pass_start.source = "plain";
  for (const CameraPass& p : passes) {
    if (p.index > 0) CopyCamera(&per_pass_start, p.cam, p.id);
  }
  // A start Ceres rejects (a corner behind its camera there) falls back to every start, the
  // filter's map given each new identity its camera's pose.
  const auto solve_from = [&](const PreparedRun& run, const SmoothingOptions& run_options,
                              const MapEstimate& warm) {
    try {
      return RunSmoothingOnce(pipeline, dataset, run, target, run_options, nullptr, {}, &warm);
    } catch (const std::runtime_error&) {
      if (filter_estimate == nullptr) {
        return RunSmoothingOnce(pipeline, dataset, run, target, run_options, nullptr, {});
      }
      MapEstimate filter_start = *filter_estimate;
      for (const auto& [id, cam] : run.same_lens) CopyCamera(&filter_start, cam, id);
      return RunSmoothingOnce(pipeline, dataset, run, target, run_options, &filter_start, {});
    }
  };
  const SmoothingRun pass_run = solve_from(per_pass, per_pass_options, per_pass_start);
  if (pass_run.camera_joint_covariance.size() == 0) {
    throw std::runtime_error("smoother move test: the per-pass solve gave no covariance (" +
                             pass_run.summary.message + "), so no camera can be tested");
  }
  // 3. The test, on the cameras the solve mapped with every pass.
  std::vector<int> ids;
  std::vector<Pose3> poses;
  for (const CameraPoseEstimate& c : pass_run.run.results.estimate.cameras) {
    ids.push_back(c.cam);
    poses.push_back(c.T_world_cam);
  }
  std::vector<CameraPass> mapped = passes;
  std::erase_if(mapped, [&](const CameraPass& p) {
    return std::any_of(passes.begin(), passes.end(), [&](const CameraPass& q) {
      return q.cam == p.cam && std::find(ids.begin(), ids.end(), q.id) == ids.end();
    });
  });
  // The likelihood ratios, from solves of the whole run with the splits found so far (F0) and
  // with the candidate's too (F1), each kept by its set of splits: a candidate accepted is the
  // next round's F0, and the last one's solve starts the answer.
  SmoothingOptions ratio_options = once;
  ratio_options.use_calibration_images = false;       // measured above
  ratio_options.smoother.compute_covariance = false;  // the costs are all they give
  ratio_options.joint_camera_covariance = false;
  using SplitKey = std::set<std::pair<int, std::int64_t>>;  // (camera, onset), in any order
  const auto relabelled = [&](const SplitKey& key) {
    return Relabelled(measured, [&key](int cam, std::int64_t t_ns) {
      for (const auto& [c, t_onset_ns] : key) {
        if (c == cam && t_ns >= t_onset_ns) return cam + kMovedCameraIdStride;
      }
      return cam;
    });
  };
  const auto pass_pose = [&](const CameraSplit& split) -> const Pose3* {
    for (const CameraPass& p : passes) {
      if (p.cam != split.cam || p.t_begin_ns != split.t_onset_ns) continue;
      const auto it = std::find(ids.begin(), ids.end(), p.id);
      return it == ids.end() ? nullptr : &poses[it - ids.begin()];
    }
    return nullptr;
  };
  std::map<SplitKey, SmoothingRun> ratio_solves;
  const SplitLikelihoodRatio likelihood_ratio = [&](const std::vector<CameraSplit>& found,
                                                    const CameraSplit& candidate) {
    SplitKey key;
    for (const CameraSplit& s : found) key.emplace(s.cam, s.t_onset_ns);
    if (key.empty() && ratio_solves.count(key) == 0) {
      ratio_solves.emplace(key, solve_from(measured, ratio_options, plain.run.results.estimate));
    }
    const SmoothingRun& h0 = ratio_solves.at(key);  // a found set was a candidate's before
    key.emplace(candidate.cam, candidate.t_onset_ns);
    if (ratio_solves.count(key) == 0) {
      // Two starts, the lower cost is F1: F0's answer with the candidate's later measurements on
      // a copy of its camera's pose (where the cost is F0, so F1 <= F0), and the same with them
      // at the per-pass solve's pose of that pass (the better start for a large move).
      const PreparedRun run = relabelled(key);
      const int new_id = candidate.cam + kMovedCameraIdStride;
      MapEstimate same = h0.run.results.estimate;
      CopyCamera(&same, candidate.cam, new_id);
      SmoothingRun best = solve_from(run, ratio_options, same);
      if (const Pose3* moved_pose = pass_pose(candidate)) {
        MapEstimate moved = h0.run.results.estimate;
        CopyCamera(&moved, candidate.cam, new_id, moved_pose);
        SmoothingRun other = solve_from(run, ratio_options, moved);
        if (other.summary.final_cost < best.summary.final_cost) best = std::move(other);
      }
      ratio_solves.emplace(key, std::move(best));
    }
    return 2.0 * (h0.summary.final_cost - ratio_solves.at(key).summary.final_cost);
  };
  PassMoveTest test = DecideMoves(mapped, ids, poses, pass_run.camera_joint_covariance,
                                  options.move_test, likelihood_ratio);
  const double test_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - test_start).count();

  // 4. With moves, the run again, split where the test found one and nowhere else, from the
  // likelihood ratio's solve of those splits (its lower-cost start).
  SmoothingRun out;
  if (test.moves.empty()) {
    out = std::move(plain);
  } else {
    SplitKey key;
    for (const CameraMoveReport& m : test.moves) key.emplace(m.cam, m.t_onset_ns);
    MapEstimate split_start = ratio_solves.at(key).run.results.estimate;
    split_start.source = "split";
    SmoothingOptions split_options = once;
    split_options.use_calibration_images = false;  // measured above
    out = solve_from(relabelled(key), split_options, split_start);
    out.starts.insert(out.starts.begin(), plain.starts.begin(), plain.starts.end());
  }
  out.run.results.camera_moves = test.moves;
  out.move_test = std::move(test);
  out.move_test_seconds = test_seconds;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace camnet::pipeline_internal
