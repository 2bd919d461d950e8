#pragma once
// The adaptive strategy's candidate plans and their forecasts (docs/exploration.md, "The
// adaptive strategy"). An exploration candidate drives to one of the nearest frontiers and its
// shortest unexplored edge, optionally by way of up to horizon - 1 mapped cameras, each reached
// along one of its known edges (a different edge is a different direction of approach, and a
// different camera seen just before). A revisit candidate drives to a mapped camera along one
// of its known edges. A route's legs become a forecast (camnet/explore/plan_prediction.h): every
// mapped camera on the way updates the belief; the unexplored edge ends at a new camera when
// the network has cameras left to find.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camnet/explore/adaptive_strategy.h"
#include "camnet/explore/belief_snapshot.h"
#include "camnet/explore/plan_prediction.h"
#include "camnet/explore/strategy.h"

namespace camnet {

struct CandidatePlan {
  Route route;
  std::string reason;
  int stops = 0;          // mapped cameras chosen as goals before the frontier
  bool explores = false;  // ends with an unexplored edge
};

class CandidatePlanner {
 public:
  CandidatePlanner(std::shared_ptr<const TargetModel> target, const AdaptiveOptions& options);

  std::vector<CandidatePlan> ExplorationCandidates(const ExplorationState& state,
                                                   const BeliefSnapshot& now) const;
  std::vector<CandidatePlan> RevisitCandidates(const ExplorationState& state,
                                               const BeliefSnapshot& now) const;
  bool HasDetours() const { return options_.horizon > 1; }

  // The legs of a candidate's route and the belief after them.
  std::vector<PlanLeg> Legs(const ExplorationState& state, const BeliefSnapshot& now,
                            const CandidatePlan& plan) const;
  // With `irreducible`, each camera's shared image error is held out of the updates
  // (PredictionOptions::shared_error_irreducible); else as the options say.
  BeliefSnapshot Forecast(const ExplorationState& state, const BeliefSnapshot& now,
                          const CandidatePlan& plan, bool irreducible = false) const;

  // Each snapshot camera's irreducible frame error (CameraBiasCovariance of the shared part of
  // its images' noise at its place), in the order of now.cams; zero for a camera whose place
  // or noise is not known.
  std::vector<Mat6> CameraBiases(const ExplorationState& state, const BeliefSnapshot& now) const;

  // Where a visited place is in `now` (by its camera's estimate when it has one); nullopt for
  // a place never visited.
  std::optional<Pose2> PlacePose(const ExplorationState& state, const BeliefSnapshot& now,
                                 int node) const;

  // Routes from `from` that end arriving at camera node v along each of v's explored edges,
  // the shortest options.arrivals of them, shortest first.
  std::vector<Route> Arrivals(const ExplorationState& state, int from, int v) const;

 private:
  // The noise of camera cam's images of the robot at its place (cached: fixed once mapped).
  const VisitNoise* Noise(const ExplorationState& state, int cam) const;
  std::optional<NewCameraModel> NewCamera(const ExplorationState& state,
                                          const BeliefSnapshot& now) const;

  std::shared_ptr<const TargetModel> target_;
  AdaptiveOptions options_;
  mutable std::map<int, std::optional<VisitNoise>> noise_;
};

}  // namespace camnet
