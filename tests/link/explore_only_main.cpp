// A program that plans with the explorer (camnet_explore): tests/link/check_no_simulator.sh
// checks that none of the simulator came with it, so a strategy has no way to the simulator's
// truth. The run itself asks the paper's strategies for a plan on a tiny known graph.

#include <cstdio>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/explore/strategy.h"

int main() {
  using namespace camnet;
  ExplorationState state;
  state.graph.Visit(0, {{0, 1.0}, {1, 2.0}});
  const Ekf belief(Pose2{}, Mat3::Zero(), 0);
  int ok = 0;
  for (const std::string& name : HeuristicStrategyNames()) {
    const auto plan = MakeHeuristicStrategy(name)->Next(state, belief);
    ok += plan && plan->route.edges == std::vector<int>{0};
  }
  std::printf("%d of 3 strategies explore the shortest edge first\n", ok);
  return ok == 3 ? 0 : 1;
}
