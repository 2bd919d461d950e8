// Fuzz target: a target config (panels, tag family, tag grid).
// Seeds: tests/fuzz/corpus/target_yaml/. The rule for what counts as a finding:
// fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include <string>

#include "camnet/target/target_config.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(AsText(data, size));
  ExpectCleanResult([&] { LoadTargetFromString(text, "target.yaml"); });
  return 0;
}
