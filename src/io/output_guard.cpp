#include "camnet/io/output_guard.h"

#include <stdexcept>
#include <system_error>

namespace camnet {
namespace {

namespace fs = std::filesystem;

// True when `inner` is `outer` or lies below it (both resolved: component-wise prefix).
bool IsWithin(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

std::string QuotedPaths(const fs::path& given, const fs::path& resolved) {
  std::string text = "'" + given.string() + "'";
  if (resolved != given) text += " (" + resolved.string() + ")";
  return text;
}

}  // namespace

fs::path ResolvedPath(const fs::path& path) {
  std::error_code error;
  fs::path absolute = fs::absolute(path, error);
  if (error) absolute = path;
  // weakly_canonical resolves the longest existing prefix (symlinks included) and normalizes
  // the rest lexically.
  fs::path resolved = fs::weakly_canonical(absolute, error);
  if (error) resolved = absolute.lexically_normal();
  // "a/b/" and "a/b" name the same folder.
  if (!resolved.has_filename() && resolved.has_parent_path() && resolved != resolved.root_path()) {
    resolved = resolved.parent_path();
  }
  return resolved;
}

void CheckOutputFolderExists(const fs::path& out, const std::string& out_option) {
  if (out.empty()) return;
  const fs::path folder = fs::absolute(out).parent_path();
  std::error_code error;
  if (!fs::exists(folder, error)) {
    throw std::invalid_argument(out_option + " '" + out.string() + "': the folder '" +
                                folder.string() + "' does not exist");
  }
  if (!fs::is_directory(folder, error)) {
    throw std::invalid_argument(out_option + " '" + out.string() + "': '" + folder.string() +
                                "' is not a folder");
  }
}

void CheckOutputPath(const fs::path& out, const std::string& out_option,
                     const std::vector<InputPath>& inputs) {
  if (out.empty()) return;
  const fs::path resolved_out = ResolvedPath(out);
  for (const InputPath& input : inputs) {
    if (input.path.empty()) continue;
    const fs::path resolved_in = ResolvedPath(input.path);
    const bool inside = IsWithin(resolved_out, resolved_in);
    const bool contains = IsWithin(resolved_in, resolved_out);
    if (!inside && !contains) continue;
    const char* relation = inside && contains ? "is" : inside ? "lies inside" : "contains";
    throw std::invalid_argument(out_option + " " + QuotedPaths(out, resolved_out) + " " + relation +
                                " the input " + input.option + " " +
                                QuotedPaths(input.path, resolved_in) +
                                ": writing there would overwrite what the command reads; choose "
                                "an output outside its inputs");
  }
}

}  // namespace camnet
