// Fuzz target: the files of a results folder that `camnet eval` reads back: cameras.yaml with its
// intrinsics, innovations.csv. Seeds: tests/fuzz/corpus/results/. The rule for what counts as a
// finding: fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include "camnet/io/results.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The first byte picks the file of a results folder: 'i' innovations.csv, else cameras.yaml
  // (its intrinsics/ from the seed folder). trajectory.tum is the tum target's.
  if (size == 0) return 0;
  if (data[0] == 'i') {
    const auto file =
        ReplaceTemplateFile("results_template", "innovations.csv", AsText(data + 1, size - 1));
    ExpectCleanResult([&] { ReadInnovationsCsv(file); });
    return 0;
  }
  const auto file =
      ReplaceTemplateFile("results_template", "cameras.yaml", AsText(data + 1, size - 1));
  ExpectCleanResult([&] { ReadMapYaml(file); });
  return 0;
}
