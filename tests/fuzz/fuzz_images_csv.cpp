// Fuzz target: a camera's image list cam0/data.csv (EuRoC layout), read by ReadDataset.
// Seeds: tests/fuzz/corpus/images_csv/. The rule for what counts as a finding: fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include "camnet/io/dataset.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ReplaceTemplateFile("dataset_template", "cam0/data.csv", AsText(data, size));
  ExpectCleanResult([] { ReadDataset(TemplateFolder("dataset_template")); });
  return 0;
}
