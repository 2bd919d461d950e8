// Fuzz target: a scenario YAML (world, cameras, route, motion, render, calibration; the explore
// worlds are scenarios too), its target and floor plan from tests/fuzz/data/scenario_base. Seeds:
// tests/fuzz/corpus/scenario_yaml/. The rule for what counts as a finding: fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include <string>

#include "camnet/sim/scenario.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(AsText(data, size));
  ExpectCleanResult(
      [&] { LoadScenarioFromString(text, "scenario.yaml", TemplateFolder("scenario_base")); });
  return 0;
}
