// The adaptive and bound strategies (camnet/explore/adaptive_strategy.h). The candidate routes
// come from camnet/explore/candidate_plans.h; this file forecasts and scores them.

#include "camnet/explore/adaptive_strategy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "camnet/explore/candidate_plans.h"
#include "camnet/geometry/relative_position.h"

namespace camnet {

Eigen::MatrixXd CameraPositionCovariance(const BeliefSnapshot& b, int origin) {
  const int n = b.NumCameras();
  const int o = origin < 0 ? -1 : b.IndexOf(origin);
  if (origin >= 0 && o < 0) {
    throw std::invalid_argument("CameraPositionCovariance: origin camera " +
                                std::to_string(origin) + " is not in the snapshot");
  }
  std::vector<int> rows;
  for (int i = 0; i < n; ++i) {
    if (i != o) rows.push_back(i);
  }
  const int m = static_cast<int>(rows.size());
  // W = A P A^T with A picking each position (world) or the relative position (own frame).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3 * m, b.Dimension());
  for (int k = 0; k < m; ++k) {
    const int i = rows[k];
    if (o < 0) {
      A.block<3, 3>(3 * k, BeliefSnapshot::Row(i)).setIdentity();
      continue;
    }
    const Eigen::Matrix<double, 3, 12> J =
        RelativePositionJacobian(b.T_world_cam[i].translation() - b.T_world_cam[o].translation());
    A.block<3, 6>(3 * k, BeliefSnapshot::Row(o)) = J.leftCols<6>();
    A.block<3, 6>(3 * k, BeliefSnapshot::Row(i)) = J.rightCols<6>();
  }
  return A * b.covariance * A.transpose();
}

namespace {

double LogDet(const Eigen::MatrixXd& M) {
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(M);
  double sum = 0.0;
  for (int i = 0; i < M.rows(); ++i) {
    sum += std::log(std::max(ldlt.vectorD()(i), 1e-300));
  }
  return sum;
}

// The largest 3-sigma x-y axis of each block of a 3m x 3m position covariance.
std::vector<double> Sigma3Axes(const Eigen::MatrixXd& W) {
  std::vector<double> out;
  for (int k = 0; 3 * k < W.rows(); ++k) {
    const Mat2 xy = W.block<2, 2>(3 * k, 3 * k);
    const Eigen::SelfAdjointEigenSolver<Mat2> eig(xy);
    out.push_back(3.0 * std::sqrt(std::max(eig.eigenvalues()(1), 0.0)));
  }
  return out;
}

double RobotSigma(const BeliefSnapshot& b) {
  const Eigen::SelfAdjointEigenSolver<Mat2> eig(Mat2(b.covariance.topLeftCorner<2, 2>()));
  return std::sqrt(std::max(eig.eigenvalues()(1), 0.0));
}

double PositionTraceOf(const BeliefSnapshot& b, int from, int to) {
  double t = 0.0;
  for (int i = from; i < to; ++i) {
    t += b.covariance.block<3, 3>(BeliefSnapshot::Row(i), BeliefSnapshot::Row(i)).trace();
  }
  return t;
}

class Adaptive final : public Strategy {
 public:
  Adaptive(std::shared_ptr<const TargetModel> target, const AdaptiveOptions& options)
      : options_(options), planner_(std::move(target), options) {
    options_.Validate();
  }

  std::string name() const override { return bound_mode() ? "bound" : "adaptive"; }
  bool NeedsBelief() const override { return true; }
  bool StopsWhenAllFound() const override { return !bound_mode(); }
  std::string Verdict() const override { return verdict_; }

  std::optional<Plan> Next(const ExplorationState& state, const Estimator& belief) override {
    const BeliefSnapshot now = BeliefSnapshot::Of(belief);
    const int mapped = static_cast<int>(state.camera_node.size());
    const bool all_found = state.network_size > 0 && mapped >= state.network_size;
    if (!all_found) {
      if (std::optional<Plan> plan = Explore(state, now)) return plan;
      if (!bound_mode()) return std::nullopt;
    }
    return Revisit(state, now);
  }

 private:
  bool bound_mode() const { return options_.bound_sigma3_m > 0.0; }

  double Lambda(const ExplorationState& state) const {
    const double f =
        state.network_size > 0
            ? std::min(1.0, static_cast<double>(state.camera_node.size()) / state.network_size)
            : 0.0;
    return options_.lambda_start * (1.0 - f) + options_.lambda_end * f;
  }

  double Uncertainty(const BeliefSnapshot& b) const {
    const Eigen::MatrixXd W = CameraPositionCovariance(b);
    switch (options_.criterion) {
      case InformationCriterion::kLogDet:
        return LogDet(W);
      case InformationCriterion::kTrace:
        return W.trace();
      case InformationCriterion::kMarginalLogDet: {
        double sum = 0.0;
        for (int k = 0; 3 * k < W.rows(); ++k) sum += LogDet(W.block(3 * k, 3 * k, 3, 3));
        return sum;
      }
      case InformationCriterion::kArea:
        break;
    }
    double sum = 0.0;
    for (int k = 0; 3 * k < W.rows(); ++k) {
      const Mat2 xy = W.block<2, 2>(3 * k, 3 * k);
      sum += 9.0 * std::numbers::pi * std::sqrt(std::max(xy.determinant(), 0.0));
    }
    return sum;
  }

  std::optional<Plan> Explore(const ExplorationState& state, const BeliefSnapshot& now) {
    const bool forced = RobotSigma(now) > options_.robot_sigma_cap_m;
    double lambda = Lambda(state);
    if (options_.lambda_relative) {
      // Per world diameter, the diameter of n places of uniform density taken as sqrt(n)
      // times their spacing: lambda_eff = lambda sqrt(n) / spacing.
      const int n = std::max<int>(state.network_size, static_cast<int>(state.camera_node.size()));
      lambda *= std::sqrt(std::max(n, 1)) / std::max(state.graph.Spacing(), 1e-3);
    }
    std::optional<Plan> best;
    double best_cost = std::numeric_limits<double>::infinity();
    for (const CandidatePlan& c : planner_.ExplorationCandidates(state, now)) {
      if (forced && c.stops == 0 && planner_.HasDetours()) continue;
      const BeliefSnapshot after = planner_.Forecast(state, now, c);
      const double cost = Uncertainty(after) + lambda * c.route.length_m;
      if (cost < best_cost) {
        best_cost = cost;
        best = MakePlan(c, now, after);
      }
    }
    return best;
  }

  // Bound mode, every camera found: the revisit that removes the most excess per metre.
  std::optional<Plan> Revisit(const ExplorationState& state, const BeliefSnapshot& now) {
    const int origin = OriginCamera(state);
    const double excess = Excess(now, origin);
    if (excess <= 0.0) {
      verdict_ = "bound reached: every camera within " + std::to_string(options_.bound_sigma3_m) +
                 " m (3 sigma, own frame; " + Summary(now, origin) + ")";
      return std::nullopt;
    }
    // The floor no revisit lowers: the first camera's and each camera's own bias (its
    // intrinsics' error, held irreducible below). A camera over the bound on that alone puts
    // the bound out of reach before any driving.
    if (excess_history_.empty()) {
      BeliefSnapshot floor = now;
      floor.covariance.setZero();
      const std::vector<Mat6> bias = planner_.CameraBiases(state, now);
      for (int i = 0; i < now.NumCameras(); ++i) {
        floor.covariance.block<6, 6>(BeliefSnapshot::Row(i), BeliefSnapshot::Row(i)) = bias[i];
      }
      if (Excess(floor, origin) > 0.0) {
        verdict_ = "bound out of reach: the cameras' own intrinsics errors alone leave " +
                   Summary(floor, origin) + " (now: " + Summary(now, origin) + ")";
        return std::nullopt;
      }
    }
    // What the revisits so far achieved: three that together removed less than 0.1 % of the
    // excess mean the map no longer shrinks as forecast.
    excess_history_.push_back(excess);
    const std::size_t h = excess_history_.size();
    if (h >= 4 && excess_history_[h - 4] - excess < 1e-3 * excess_history_[h - 4]) {
      verdict_ = "bound out of reach: the last three revisits did not shrink the map (" +
                 Summary(now, origin) + ")";
      return std::nullopt;
    }
    std::optional<Plan> best;
    double best_rate = 0.0;
    for (const CandidatePlan& c : planner_.RevisitCandidates(state, now)) {
      // A camera's intrinsics error is a constant error of its frame that no revisit of it
      // removes: the bound mode forecasts with it held out, so it does not chase it.
      const BeliefSnapshot after = planner_.Forecast(state, now, c, /*irreducible=*/true);
      const double rate = (excess - Excess(after, origin)) / std::max(c.route.length_m, 1e-3);
      if (rate > best_rate) {
        best_rate = rate;
        best = MakePlan(c, now, after);
      }
    }
    // A revisit must be forecast to remove at least 0.1 % of the excess to be worth driving.
    if (!best || best_rate * best->route.length_m < 1e-3 * excess) {
      verdict_ = "bound out of reach: no revisit is forecast to shrink the map further (" +
                 Summary(now, origin) + ")";
      return std::nullopt;
    }
    return best;
  }

  std::string Summary(const BeliefSnapshot& b, int origin) const {
    const std::vector<double> axes = Sigma3Axes(CameraPositionCovariance(b, origin));
    if (axes.empty()) return "no camera but the first";
    int over = 0;
    for (double a : axes) over += a > options_.bound_sigma3_m;
    return std::to_string(over) + " of " + std::to_string(axes.size()) +
           " cameras over; largest 3-sigma axis " +
           std::to_string(*std::max_element(axes.begin(), axes.end())) + " m, bound " +
           std::to_string(options_.bound_sigma3_m) + " m";
  }

  double Excess(const BeliefSnapshot& b, int origin) const {
    double e = 0.0;
    for (double s : Sigma3Axes(CameraPositionCovariance(b, origin))) {
      e += std::max(0.0, s - options_.bound_sigma3_m);
    }
    return e;
  }

  static int OriginCamera(const ExplorationState& state) {
    for (const auto& [cam, node] : state.camera_node) {
      if (node == state.origin_node) return cam;
    }
    return state.camera_node.begin()->first;
  }

  static Plan MakePlan(const CandidatePlan& c, const BeliefSnapshot& now,
                       const BeliefSnapshot& after) {
    Plan plan;
    plan.route = c.route;
    plan.reason = c.reason;
    PlanForecast f;
    f.cams = now.cams;
    f.map_position_trace_before = PositionTraceOf(now, 0, now.NumCameras());
    f.map_position_trace = PositionTraceOf(after, 0, now.NumCameras());
    f.robot_position_trace = after.covariance.topLeftCorner<2, 2>().trace();
    f.new_camera_position_trace =
        after.NumCameras() > now.NumCameras()
            ? PositionTraceOf(after, now.NumCameras(), now.NumCameras() + 1)
            : std::numeric_limits<double>::quiet_NaN();
    plan.forecast = f;
    return plan;
  }

  AdaptiveOptions options_;
  CandidatePlanner planner_;
  std::string verdict_;
  std::vector<double> excess_history_;  // at each revisit decision (bound mode)
};

}  // namespace

void AdaptiveOptions::Validate() const {
  auto nonneg = [](double v, const char* name) {
    if (!(v >= 0.0) || std::isnan(v)) {
      throw std::invalid_argument(std::string("AdaptiveOptions: ") + name + " must be >= 0");
    }
  };
  nonneg(lambda_start, "lambda_start");
  nonneg(lambda_end, "lambda_end");
  nonneg(bound_sigma3_m, "bound_sigma3_m");
  nonneg(unknown_turn_rad, "unknown_turn_rad");
  if (!(robot_sigma_cap_m > 0.0)) {
    throw std::invalid_argument("AdaptiveOptions: robot_sigma_cap_m must be > 0");
  }
  if (horizon < 1 || horizon > 4) {
    throw std::invalid_argument("AdaptiveOptions: horizon must be in [1, 4]");
  }
  if (frontiers < 1) throw std::invalid_argument("AdaptiveOptions: frontiers < 1");
  if (detour_cameras < 1) throw std::invalid_argument("AdaptiveOptions: detour_cameras < 1");
  if (arrivals < 1) throw std::invalid_argument("AdaptiveOptions: arrivals < 1");
  if (!(pixel_sigma_px > 0.0)) {
    throw std::invalid_argument("AdaptiveOptions: pixel_sigma_px must be > 0");
  }
  prediction.Validate();
}

InformationCriterion ParseInformationCriterion(const std::string& name) {
  if (name == "d") return InformationCriterion::kLogDet;
  if (name == "a") return InformationCriterion::kTrace;
  if (name == "area") return InformationCriterion::kArea;
  if (name == "m") return InformationCriterion::kMarginalLogDet;
  throw std::invalid_argument("unknown criterion '" + name + "' (known: d, a, area, m)");
}

std::string InformationCriterionName(InformationCriterion c) {
  switch (c) {
    case InformationCriterion::kLogDet:
      return "d";
    case InformationCriterion::kTrace:
      return "a";
    case InformationCriterion::kArea:
      return "area";
    case InformationCriterion::kMarginalLogDet:
      return "m";
  }
  return "d";
}

std::unique_ptr<Strategy> MakeAdaptiveStrategy(std::shared_ptr<const TargetModel> target,
                                               const AdaptiveOptions& options) {
  if (!target) throw std::invalid_argument("MakeAdaptiveStrategy: no target");
  return std::make_unique<Adaptive>(std::move(target), options);
}

}  // namespace camnet
