// Fuzz target: the event lines `camnet online` reads from stdin (odometry, image, detection, map,
// solve). Seeds: tests/fuzz/corpus/event_lines/. The rule for what counts as a finding:
// fuzz/fuzz_support.h.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "camnet/io/event_stream.h"
#include "fuzz/fuzz_support.h"

using namespace camnet;
using namespace camnet::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Line by line as `camnet online` feeds stdin: a bad line is an error the parser survives.
  EventStreamParser parser("stdin");
  std::vector<StreamEvent> events;
  const std::string_view text = AsText(data, size);
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    ExpectCleanResult([&] { parser.Line(text.substr(begin, end - begin), &events); });
    begin = end + 1;
  }
  ExpectCleanResult([&] { parser.Finish(&events); });
  return 0;
}
