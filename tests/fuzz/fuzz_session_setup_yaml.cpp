// Fuzz target: the session setup of `camnet online --setup` (target, initial pose, noise, image
// sizes). Seeds: tests/fuzz/corpus/session_setup_yaml/. The rule for what counts as a finding:
// fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include <string>

#include "camnet/pipeline/session_setup_config.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(AsText(data, size));
  ExpectCleanResult(
      [&] { LoadSessionSetupFromString(text, "setup.yaml", TemplateFolder("scenario_base")); });
  return 0;
}
