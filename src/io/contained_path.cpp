#include "camnet/io/contained_path.h"

namespace camnet {

std::string ContainedPathProblem(const std::filesystem::path& relative) {
  if (relative.empty()) return "the path is empty";
  if (relative.has_root_path()) {
    return "absolute path '" + relative.string() +
           "': paths in data files are relative to their folder and stay inside it";
  }
  for (const std::filesystem::path& part : relative) {
    if (part == "..") {
      return "the path '" + relative.string() +
             "' leaves its folder with '..': paths in data files stay inside their folder";
    }
  }
  return "";
}

}  // namespace camnet
