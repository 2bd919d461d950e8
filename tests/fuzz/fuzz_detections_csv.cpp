// Fuzz target: detections.csv alone (ReadDetectionsCsv: rows grouped into images and tags).
// Seeds: tests/fuzz/corpus/detections_csv/. The rule for what counts as a finding:
// fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include "camnet/io/dataset.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = ScratchDir() / "detections.csv";
  WriteBytes(file, AsText(data, size));
  ExpectCleanResult([&] { ReadDetectionsCsv(file); });
  return 0;
}
