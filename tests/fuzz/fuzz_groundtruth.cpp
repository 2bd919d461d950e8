// Fuzz target: a dataset's ground truth, robot.csv ('r' first byte), robot.tum ('t') or
// cameras.yaml (else), read by ReadDataset. Seeds: tests/fuzz/corpus/groundtruth/. The rule for
// what counts as a finding: fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include "camnet/io/dataset.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The first byte picks the ground-truth file the rest replaces.
  if (size == 0) return 0;
  static const char* const kFiles[] = {"groundtruth/robot.csv", "groundtruth/robot.tum",
                                       "groundtruth/cameras.yaml"};
  const char* file = data[0] == 'r' ? kFiles[0] : data[0] == 't' ? kFiles[1] : kFiles[2];
  ReplaceTemplateFile("dataset_template", file, AsText(data + 1, size - 1));
  ExpectCleanResult([] { ReadDataset(TemplateFolder("dataset_template")); });
  return 0;
}
