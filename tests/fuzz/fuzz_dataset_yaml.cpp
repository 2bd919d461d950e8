// Fuzz target: dataset.yaml (version, counts, noise, calibration segments), read by ReadDataset.
// Seeds: tests/fuzz/corpus/dataset_yaml/. The rule for what counts as a finding:
// fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include "camnet/io/dataset.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ReplaceTemplateFile("dataset_template", "dataset.yaml", AsText(data, size));
  ExpectCleanResult([] { ReadDataset(TemplateFolder("dataset_template")); });
  return 0;
}
