// Fuzz target: a detector config (the `detector:` mapping).
// Seeds: tests/fuzz/corpus/detector_yaml/. The rule for what counts as a finding:
// fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include <string>

#include "camnet/detection/detector_config.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(AsText(data, size));
  ExpectCleanResult([&] { LoadDetectorOptionsFromString(text, "detector.yaml"); });
  return 0;
}
