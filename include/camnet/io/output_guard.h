#pragma once
// Refusing an output that would destroy an input. A command that writes checks its output path
// against every path it reads before it writes anything: the output must not be an input, lie
// inside an input folder (`map --dataset D --out D/groundtruth`) or contain an input (`--out .`
// replaces the folder the dataset is in). Paths are compared after resolving symlinks and
// `..`, so a link or a relative spelling cannot slip past.

#include <filesystem>
#include <string>
#include <vector>

namespace camnet {

// One path a command reads, with the option that named it (for the message).
struct InputPath {
  std::filesystem::path path;
  std::string option;  // e.g. "--dataset"
};

// Throws std::invalid_argument "<out_option> 'OUT' <is | lies inside | contains> the input
// <option> 'IN': ..." naming both paths as given and as resolved, when `out` clashes with an
// input. Inputs with an empty path are skipped. Nothing is created or changed.
void CheckOutputPath(const std::filesystem::path& out, const std::string& out_option,
                     const std::vector<InputPath>& inputs);

// Throws std::invalid_argument "<out_option> 'OUT': the folder 'F' does not exist" (or "is not a
// folder") unless the folder a file output goes into is there: checked before a long run, so
// the run does not end in a write that cannot succeed.
void CheckOutputFolderExists(const std::filesystem::path& out, const std::string& out_option);

// `path` with symlinks resolved and `.`/`..` removed, also when it (or its tail) does not exist
// yet; relative paths are taken from the current folder.
std::filesystem::path ResolvedPath(const std::filesystem::path& path);

}  // namespace camnet
