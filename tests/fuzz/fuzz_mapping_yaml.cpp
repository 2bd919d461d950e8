// Fuzz target: a mapping config (pipeline, detector, calibration, pose_estimate, ekf, smoother
// sections), or with a first byte 'c' a calibration config. Seeds: tests/fuzz/corpus/mapping_yaml/.
// The rule for what counts as a finding: fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include <string>

#include "camnet/calib/calibration_config.h"
#include "camnet/pipeline/pipeline_config.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A first byte 'c' makes the rest a `camnet calibrate --config` file; else a mapping config.
  if (size > 0 && data[0] == 'c') {
    const auto file = ScratchDir() / "calibration.yaml";
    WriteBytes(file, AsText(data + 1, size - 1));
    ExpectCleanResult([&] { LoadCalibrationConfig(file); });
    return 0;
  }
  const std::string text(AsText(data, size));
  ExpectCleanResult([&] { LoadMappingConfigFromString(text, "mapping.yaml"); });
  return 0;
}
