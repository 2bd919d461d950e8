// Fuzz target: a g2o pose graph (SE2 or SE3 vertices and edges, FIX), as `camnet posegraph` reads
// it. Seeds: tests/fuzz/corpus/g2o/. The rule for what counts as a finding: fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "camnet/io/g2o.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in{std::string(AsText(data, size))};
  ExpectCleanResult([&] { ParseG2o(in, "graph.g2o"); });
  return 0;
}
