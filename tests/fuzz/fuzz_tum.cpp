// Fuzz target: a TUM trajectory, read as 3-D and as planar poses.
// Seeds: tests/fuzz/corpus/tum/. The rule for what counts as a finding: fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include "camnet/io/tum.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = ScratchDir() / "trajectory.tum";
  WriteBytes(file, AsText(data, size));
  ExpectCleanResult([&] { ReadTumTrajectory(file); });
  ExpectCleanResult([&] { ReadTumTrajectory2D(file); });
  return 0;
}
