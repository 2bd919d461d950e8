// Scenario inputs the fuzz target found (tests/fuzz/corpus/scenario_yaml/regression-*), fed as
// their exact bytes to the scenario parser in the normal build: a clear error, never a crash.
// Under the asan build's UBSan the same test catches the undefined behaviour itself.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "camnet/config/config_error.h"
#include "camnet/sim/scenario.h"
#include "test_support.h"

namespace camnet {
namespace {

std::string Bytes(const std::string& name) {
  std::ifstream in(testing::SourceDir() / "tests/fuzz/corpus/scenario_yaml" / name,
                   std::ios::binary);
  EXPECT_TRUE(in) << name;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A floor plan's origin of 6.7e65 m put every node ~1e67 cells away: converting that to an int
// cell index was undefined behaviour (UBSan: "outside the range of representable values of type
// 'int'"). A point that far is outside the plan, so the nodes are refused.
TEST(ScenarioFuzzRegression, AFloorPlanOriginFarAwayLeavesTheNodesOutsideThePlan) {
  try {
    LoadScenarioFromString(Bytes("regression-huge-origin"), "scenario.yaml",
                           testing::SourceDir() / "tests/fuzz/data/scenario_base");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("scenario.yaml:"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("node is not in free space"));
  }
}

}  // namespace
}  // namespace camnet
