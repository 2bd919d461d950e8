// Fuzz target: image bytes decoded by LoadGrayImage and run through the detector wrapper
// (TagDetector). Seeds: tests/fuzz/corpus/image_detect/. The rule for what counts as a finding:
// fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "camnet/detection/gray_image_view.h"
#include "camnet/detection/tag_detector.h"
#include "camnet/target/target_config.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Any bytes as an image file (PNG, PGM, ... whatever OpenCV decodes), then the detector.
  static const TargetModel target =
      LoadTarget(std::filesystem::path(CAMNET_SOURCE_DIR) / "config/target_paper.yaml");
  static TagDetector detector = [] {
    DetectorOptions options;
    options.nthreads = 1;
    return TagDetector(options);
  }();
  const auto file = ScratchDir() / "image";
  WriteBytes(file, AsText(data, size));
  ExpectCleanResult([&] {
    const GrayImage image = LoadGrayImage(file);
    detector.Detect(ViewOf(image), 0, 0, &target);
  });
  return 0;
}
