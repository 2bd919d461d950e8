#pragma once
// The simulated runs the pipeline tests share: tests/pipeline/small_loop.yaml through the fast
// simulator, once per seed.

#include <filesystem>
#include <map>

#include "camnet/sim/scenario.h"
#include "camnet/sim/scenario_runner.h"
#include "test_support.h"

namespace camnet::testing {

inline const Scenario& SmallLoop() {
  static const Scenario scenario =
      LoadScenario(SourceDir() / "tests" / "pipeline" / "small_loop.yaml");
  return scenario;
}

inline const Dataset& SmallLoopDataset(std::uint64_t seed) {
  static std::map<std::uint64_t, Dataset> cache;
  auto it = cache.find(seed);
  if (it == cache.end()) it = cache.emplace(seed, RunScenario(SmallLoop(), seed).dataset).first;
  return it->second;
}

}  // namespace camnet::testing
