// The change-point test on per-pass camera poses (camnet/pipeline/smoother_move_test.h);
// derivation in docs/reliability.md ("A moved camera").

#include "camnet/pipeline/smoother_move_test.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "camnet/eval/chi2.h"
#include "camnet/geometry/pose3.h"
#include "camnet/pipeline/pipeline_options.h"

namespace camnet {

void SmootherMoveTestOptions::Validate() const {
  if (!(pass_gap_s > 0.0 && std::isfinite(pass_gap_s))) {
    throw std::invalid_argument("smoother move test: move_pass_gap_s must be positive and finite");
  }
  if (!(false_alarm_rate > 0.0 && false_alarm_rate < 1.0)) {
    throw std::invalid_argument("smoother move test: move_false_alarm_rate must be in (0, 1)");
  }
  if (min_pass_measurements < 1) {
    throw std::invalid_argument("smoother move test: move_min_pass_measurements must be >= 1");
  }
}

std::vector<CameraPass> FindCameraPasses(const std::vector<RelativePoseMeasurement>& measurements,
                                         const SmootherMoveTestOptions& options) {
  options.Validate();
  const auto gap_ns = static_cast<std::int64_t>(std::llround(options.pass_gap_s * 1e9));
  std::map<int, std::vector<CameraPass>> by_cam;
  for (const RelativePoseMeasurement& z : measurements) {
    if (z.cam >= kMovedCameraIdStride || z.cam < 0) {
      throw std::invalid_argument("smoother move test: camera id " + std::to_string(z.cam) +
                                  " is outside [0, " + std::to_string(kMovedCameraIdStride) +
                                  "), which the pass identities need");
    }
    std::vector<CameraPass>& passes = by_cam[z.cam];
    if (passes.empty() || z.t_ns - passes.back().t_end_ns > gap_ns) {
      CameraPass pass;
      pass.cam = z.cam;
      pass.t_begin_ns = z.t_ns;
      passes.push_back(pass);
    }
    passes.back().t_end_ns = z.t_ns;
    ++passes.back().num_measurements;
  }
  std::vector<CameraPass> out;
  for (auto& [cam, passes] : by_cam) {
    // A pass of a few images is merged into its neighbour (the one before, the next for the
    // first), so every pose of the per-pass solve rests on several images.
    std::vector<CameraPass> merged;
    for (const CameraPass& p : passes) {
      if (!merged.empty() && (p.num_measurements < options.min_pass_measurements ||
                              merged.back().num_measurements < options.min_pass_measurements)) {
        merged.back().t_end_ns = p.t_end_ns;
        merged.back().num_measurements += p.num_measurements;
      } else {
        merged.push_back(p);
      }
    }
    for (std::size_t k = 0; k < merged.size(); ++k) {
      merged[k].index = static_cast<int>(k);
      merged[k].id = cam + static_cast<int>(k) * kMovedCameraIdStride;
      out.push_back(merged[k]);
    }
  }
  return out;
}

int PassIdentity(const std::vector<CameraPass>& passes, int cam, std::int64_t t_ns) {
  int id = cam;
  for (const CameraPass& p : passes) {
    if (p.cam == cam && t_ns >= p.t_begin_ns) id = p.id;
  }
  return id;
}

PassPoseModel::PassPoseModel(std::vector<Pose3> poses, std::vector<int> camera,
                             std::vector<int> pass, const Eigen::MatrixXd& covariance)
    : camera_(std::move(camera)), pass_(std::move(pass)) {
  const int n = static_cast<int>(poses.size());
  if (n < 1 || static_cast<int>(camera_.size()) != n || static_cast<int>(pass_.size()) != n ||
      covariance.rows() != 6 * n || covariance.cols() != 6 * n) {
    throw std::invalid_argument("PassPoseModel: need n >= 1 poses, cameras, pass indices and a " +
                                std::to_string(6 * n) + " x " + std::to_string(6 * n) +
                                " covariance");
  }
  std::map<int, int> first;  // camera -> its pass 0
  for (int i = 0; i < n; ++i) {
    if (camera_[i] < 0) throw std::invalid_argument("PassPoseModel: negative camera index");
    num_cameras_ = std::max(num_cameras_, camera_[i] + 1);
    if (pass_[i] == 0) first[camera_[i]] = i;
  }
  for (int i = 0; i < n; ++i) {
    if (first.count(camera_[i]) == 0 || pass_[i] < 0 || pass_[i] >= NumPasses(camera_[i])) {
      throw std::invalid_argument("PassPoseModel: camera " + std::to_string(camera_[i]) +
                                  "'s pass indices are not 0, 1, ...");
    }
  }
  const Eigen::MatrixXd S = 0.5 * (covariance + covariance.transpose());
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (!S.allFinite() || llt.info() != Eigen::Success) {
    throw std::invalid_argument("PassPoseModel: the covariance is not positive definite");
  }
  W_ = llt.solve(Eigen::MatrixXd::Identity(6 * n, 6 * n));
  x_.resize(6 * n);
  for (int i = 0; i < n; ++i) x_.segment<6>(6 * i) = BoxMinus(poses[i], poses[first[camera_[i]]]);
}

int PassPoseModel::NumPasses(int g) const {
  return static_cast<int>(std::count(camera_.begin(), camera_.end(), g));
}

std::vector<ChangePointSplit> PassPoseModel::Splits(int g, const std::map<int, int>& moved) const {
  const int n = static_cast<int>(camera_.size());
  // Parameter slots: one pose per camera, then a later pose per camera found moved, then the
  // tested camera's later pose.
  std::map<int, int> later;
  int slots = num_cameras_;
  for (const auto& [cam, first_after] : moved) {
    if (cam != g) later[cam] = slots++;
  }
  const int tested = slots++;
  std::vector<ChangePointSplit> splits;
  for (int k = 1; k < NumPasses(g); ++k) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(6 * n, 6 * slots);
    for (int i = 0; i < n; ++i) {
      const int c = camera_[i];
      int slot = c;
      if (c == g && pass_[i] >= k) slot = tested;
      if (const auto it = later.find(c); it != later.end() && pass_[i] >= moved.at(c)) {
        slot = it->second;
      }
      H.block<6, 6>(6 * i, 6 * slot).setIdentity();
    }
    const Eigen::MatrixXd N = H.transpose() * W_ * H;
    const Eigen::LLT<Eigen::MatrixXd> n_llt(N);
    if (n_llt.info() != Eigen::Success) {
      throw std::invalid_argument("PassPoseModel: the split's normal equations are singular");
    }
    const Eigen::MatrixXd N_inv = n_llt.solve(Eigen::MatrixXd::Identity(6 * slots, 6 * slots));
    const Eigen::VectorXd theta = N_inv * (H.transpose() * (W_ * x_));
    ChangePointSplit s;
    s.first_after = k;
    const int a = 6 * g, b = 6 * tested;
    s.difference = theta.segment<6>(b) - theta.segment<6>(a);
    const Mat6 C = N_inv.block<6, 6>(b, b) + N_inv.block<6, 6>(a, a) - N_inv.block<6, 6>(a, b) -
                   N_inv.block<6, 6>(b, a);
    s.covariance = 0.5 * (C + C.transpose());
    s.statistic = s.difference.dot(s.covariance.ldlt().solve(s.difference));
    splits.push_back(s);
  }
  return splits;
}

double ChangePointThreshold(double false_alarm_rate, int num_tests) {
  if (num_tests < 1 || !(false_alarm_rate > 0.0 && false_alarm_rate < 1.0)) {
    throw std::invalid_argument("ChangePointThreshold: need num_tests >= 1, rate in (0, 1)");
  }
  return Chi2Quantile(1.0 - false_alarm_rate / num_tests, 6.0);
}

PassMoveTest DecideMoves(const std::vector<CameraPass>& passes, const std::vector<int>& ids,
                         const std::vector<Pose3>& poses, const Eigen::MatrixXd& covariance,
                         const SmootherMoveTestOptions& options,
                         const SplitLikelihoodRatio& likelihood_ratio) {
  options.Validate();
  std::map<int, int> column;  // pass id -> its index in ids
  for (std::size_t i = 0; i < ids.size(); ++i) column[ids[i]] = static_cast<int>(i);
  PassMoveTest test;
  for (const CameraPass& p : passes) {
    if (column.count(p.id) == 0) {
      throw std::invalid_argument("DecideMoves: pass " + std::to_string(p.index) + " of camera " +
                                  std::to_string(p.cam) + " (identity " + std::to_string(p.id) +
                                  ") is not in the solve");
    }
    if (test.cameras.empty() || test.cameras.back().cam != p.cam) {
      test.cameras.push_back({});
      test.cameras.back().cam = p.cam;
    }
    test.cameras.back().passes.push_back(p);
  }
  std::vector<Pose3> pass_poses;
  std::vector<int> pass_camera, pass_index;
  for (std::size_t g = 0; g < test.cameras.size(); ++g) {
    for (const CameraPass& p : test.cameras[g].passes) {
      pass_poses.push_back(poses.at(column.at(p.id)));
      pass_camera.push_back(static_cast<int>(g));
      pass_index.push_back(p.index);
    }
  }
  if (pass_poses.empty()) return test;
  std::vector<int> order;  // covariance rows of the passes, in the model's order
  for (const PassMoveTest::Camera& camera : test.cameras) {
    for (const CameraPass& p : camera.passes) order.push_back(column.at(p.id));
  }
  Eigen::MatrixXd pass_covariance(6 * order.size(), 6 * order.size());
  for (std::size_t a = 0; a < order.size(); ++a) {
    for (std::size_t b = 0; b < order.size(); ++b) {
      pass_covariance.block<6, 6>(6 * a, 6 * b) =
          covariance.block<6, 6>(6 * order[a], 6 * order[b]);
    }
  }
  const PassPoseModel model(pass_poses, pass_camera, pass_index, pass_covariance);
  for (std::size_t g = 0; g < test.cameras.size(); ++g) {
    test.num_tests += std::max(0, model.NumPasses(static_cast<int>(g)) - 1);
  }
  if (test.num_tests == 0) return test;
  test.threshold = ChangePointThreshold(options.false_alarm_rate, test.num_tests);
  // Forward selection: the largest statistic above the threshold that its likelihood ratio
  // confirms is a move; the others are tested again with that camera split (a moved camera
  // biases the one-pose fit of the rest).
  std::map<int, int> moved;
  std::vector<CameraSplit> found;
  const auto candidate_of = [&](int g, const ChangePointSplit& split) {
    const PassMoveTest::Camera& camera = test.cameras[g];
    return CameraSplit{camera.cam, camera.passes[split.first_after].t_begin_ns};
  };
  for (bool first_round = true;; first_round = false) {
    std::vector<std::pair<int, int>> candidates;  // (camera, split) over the threshold
    for (std::size_t g = 0; g < test.cameras.size(); ++g) {
      PassMoveTest::Camera& camera = test.cameras[g];
      if (moved.count(static_cast<int>(g)) != 0) continue;
      camera.splits = model.Splits(static_cast<int>(g), moved);
      camera.split = -1;
      for (std::size_t s = 0; s < camera.splits.size(); ++s) {
        ChangePointSplit& split = camera.splits[s];
        if (likelihood_ratio && first_round && options.all_likelihood_ratios) {
          split.likelihood_ratio =
              likelihood_ratio(found, candidate_of(static_cast<int>(g), split));
        }
        if (split.statistic > test.threshold) {
          candidates.emplace_back(static_cast<int>(g), static_cast<int>(s));
        }
      }
    }
    std::sort(candidates.begin(), candidates.end(), [&](const auto& x, const auto& y) {
      return test.cameras[x.first].splits[x.second].statistic >
             test.cameras[y.first].splits[y.second].statistic;
    });
    bool accepted = false;
    for (const auto& [g, s] : candidates) {
      PassMoveTest::Camera& camera = test.cameras[g];
      ChangePointSplit& split = camera.splits[s];
      if (likelihood_ratio) {
        if (std::isnan(split.likelihood_ratio)) {
          split.likelihood_ratio = likelihood_ratio(found, candidate_of(g, split));
        }
        if (!(split.likelihood_ratio > test.threshold)) continue;
      }
      camera.split = s;
      moved[g] = split.first_after;
      found.push_back(candidate_of(g, split));
      accepted = true;
      break;
    }
    if (!accepted) break;
  }
  for (PassMoveTest::Camera& camera : test.cameras) {
    if (camera.split < 0) continue;
    const ChangePointSplit& split = camera.splits[camera.split];
    CameraMoveReport report;
    report.cam = camera.cam;
    report.new_cam = camera.cam + kMovedCameraIdStride;
    report.t_onset_ns = camera.passes[split.first_after].t_begin_ns;
    report.t_detected_ns = report.t_onset_ns;
    report.window = static_cast<int>(camera.passes.size());
    report.gated = split.first_after;
    report.median_chi2 = likelihood_ratio ? split.likelihood_ratio : split.statistic;
    test.moves.push_back(report);
  }
  return test;
}

}  // namespace camnet
