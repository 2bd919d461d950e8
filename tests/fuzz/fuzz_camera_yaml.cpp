// Fuzz target: a camera intrinsics file (OpenCV FileStorage YAML or ROS camera_info style).
// Seeds: tests/fuzz/corpus/camera_yaml/. The rule for what counts as a finding:
// fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include "camnet/io/camera_yaml.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = ScratchDir() / "cam0.yaml";
  WriteBytes(file, AsText(data, size));
  ExpectCleanResult([&] { ReadCameraYaml(file); });
  return 0;
}
