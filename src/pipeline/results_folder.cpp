#include "camnet/pipeline/results_folder.h"

#include <fcntl.h>
#include <linux/fs.h>  // RENAME_EXCHANGE
#include <stdio.h>     // renameat2
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

#include "camnet/io/results.h"
#include "camnet/pipeline/network_graph.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

fs::path WithSuffix(const fs::path& out, const char* suffix) {
  fs::path p = out;
  if (p.filename().empty()) p = p.parent_path();  // "results/" names the folder "results"
  p += suffix;
  return p;
}

void SyncFolder(const fs::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void CheckResultsFolderPath(const fs::path& out, const std::vector<InputPath>& inputs) {
  CheckOutputPath(out, "--out", inputs);
  CheckOutputPath(WithSuffix(out, ".partial"), "--out's staging folder", inputs);
}

fs::path PrepareStagingFolder(const fs::path& out) {
  const fs::path staging = WithSuffix(out, ".partial");
  std::error_code ec;
  fs::remove_all(staging, ec);  // a run that died before its commit
  if (ec) throw std::runtime_error("cannot remove '" + staging.string() + "': " + ec.message());
  fs::create_directories(staging, ec);
  if (ec) throw std::runtime_error("cannot create '" + staging.string() + "': " + ec.message());
  return staging;
}

void RemoveStagingFolder(const fs::path& staging) noexcept {
  std::error_code ignored;
  fs::remove_all(staging, ignored);
}

void CommitStagingFolder(const fs::path& staging, const fs::path& out_in) {
  const fs::path out = WithSuffix(out_in, "");
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec)) {
      throw std::runtime_error("cannot write results to '" + out.string() +
                               "': it exists and is not a folder");
    }
    // Swap the new folder in with one system call, then drop the old one.
    if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, out.c_str(), RENAME_EXCHANGE) != 0) {
      throw std::runtime_error("cannot replace '" + out.string() + "' with '" + staging.string() +
                               "': " + std::strerror(errno));
    }
    SyncFolder(out.parent_path());
    fs::remove_all(staging, ec);  // now the old results
    return;
  }
  if (::rename(staging.c_str(), out.c_str()) != 0) {
    throw std::runtime_error("cannot rename '" + staging.string() + "' to '" + out.string() +
                             "': " + std::strerror(errno));
  }
  SyncFolder(out.parent_path());
}

namespace {

// The measurements as the EKF used them: a moved camera's, from the time it was found moved,
// belong to its new identity (the smoother's input already left them out).
std::vector<RelativePoseMeasurement> AsSplit(std::vector<RelativePoseMeasurement> measurements,
                                             const std::vector<CameraMoveReport>& moves) {
  for (RelativePoseMeasurement& z : measurements) {
    for (const CameraMoveReport& m : moves) {
      if (z.cam == m.cam && z.t_ns >= m.t_detected_ns) z.cam = m.new_cam;
    }
  }
  return measurements;
}

}  // namespace

void WriteResultsFolder(const fs::path& out, const std::vector<Backend>& backends,
                        const SessionResults& results) {
  ReplaceFolder(out, [&](const fs::path& staging) { WriteResults(staging, backends, results); });
}

void WriteResults(const fs::path& out, const std::vector<Backend>& backends,
                  const SessionResults& results) {
  for (Backend backend : backends) {
    const fs::path dir = backends.size() == 1 ? out : out / BackendName(backend);
    if (backend == Backend::kSmoother) {
      if (!results.smoother) {
        throw std::invalid_argument("WriteResults: the run was mapped without the smoother");
      }
      WriteMappingResults(dir, results.smoother->run.results);
      WriteNetworkGraph(dir / "graph.g2o", results.smoother->run.results.estimate, results.run,
                        results.smoother->measurements);
    } else {
      WriteMappingResults(dir, results.ekf.results);
      WriteNetworkGraph(dir / "graph.g2o", results.ekf.results.estimate, results.run,
                        AsSplit(results.prepared.measurements, results.ekf.results.camera_moves));
    }
  }
}

}  // namespace camnet
