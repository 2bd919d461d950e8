#pragma once
// Writing a mapped run's results folder (camnet/io/results.h, plus graph.g2o: the camera
// network as a pose graph) for one or several back-ends, as `camnet map`, `compare` and `online`
// write it. The folder is complete or absent, never a mix of two runs: everything is written
// into "<out>.partial" first, then swapped in with one rename (the old folder, if any, is
// removed after).

#include <filesystem>
#include <vector>

#include "camnet/io/output_guard.h"
#include "camnet/pipeline/backend.h"
#include "camnet/pipeline/mapping_session.h"

namespace camnet {

// One back-end: `out` itself; several: out/<backend name> for each. kSmoother needs
// results.smoother. Throws std::runtime_error naming the file or folder when a write fails
// (the previous folder at `out`, if any, is then left as it was).
void WriteResultsFolder(const std::filesystem::path& out, const std::vector<Backend>& backends,
                        const SessionResults& results);
// The same files written straight into `dir` (no staging), for a caller that stages a larger
// folder itself.
void WriteResults(const std::filesystem::path& dir, const std::vector<Backend>& backends,
                  const SessionResults& results);

// The same for any content: `write(staging)` fills a fresh "<out>.partial" folder, which then
// replaces `out` in one rename.
template <typename Write>
void ReplaceFolder(const std::filesystem::path& out, Write&& write);

// CheckOutputPath (camnet/io/output_guard.h) for a results folder: neither `out` nor its staging
// folder "<out>.partial" (removed when a run starts) may be, lie inside or contain an input.
void CheckResultsFolderPath(const std::filesystem::path& out, const std::vector<InputPath>& inputs);

// ReplaceFolder's two steps, for callers that stage by hand.
std::filesystem::path PrepareStagingFolder(const std::filesystem::path& out);
void CommitStagingFolder(const std::filesystem::path& staging, const std::filesystem::path& out);
// Removes a staging folder after a failure (errors ignored: the first error is the one to report).
void RemoveStagingFolder(const std::filesystem::path& staging) noexcept;

template <typename Write>
void ReplaceFolder(const std::filesystem::path& out, Write&& write) {
  const std::filesystem::path staging = PrepareStagingFolder(out);
  try {
    write(staging);
    CommitStagingFolder(staging, out);
  } catch (...) {
    RemoveStagingFolder(staging);  // a failed write leaves no half folder behind
    throw;
  }
}

}  // namespace camnet
