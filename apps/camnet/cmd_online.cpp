// `camnet online --dataset D | --setup FILE --out DIR`: live mapping on the robot. Reads events
// from standard input as they arrive (camnet/io/event_stream.h), feeds a MappingSession, and
// after each event writes the robot's estimate to standard output (flushed):
//
//   robot <t s> <x> <y> <z> <qx> <qy> <qz> <qw> <9 entries of the 3x3 covariance, row-major>
//
// (the first 8 fields after "robot" are a TUM line), the map on a `map` line and at the end:
//
//   map <t s> <number of cameras>
//   camera <cam> <state> <x> <y> <z> <qx> <qy> <qz> <qw> <36 entries of the 6x6 covariance>
//   camera <cam> <state> "<what it waits for, or why it was refused>"   (cameras not mapped)
//
// At the end of input, or on SIGINT / SIGTERM, it writes the results folder `camnet map` writes
// (--backend ekf, smoother or both), complete or not at all, and exits. A bad line is an error
// naming its line (exit 1, after writing the results of everything before it); with
// --skip-bad-lines it is logged on stderr and skipped.

#include <signal.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "camnet/commands.h"
#include "camnet/detection/gray_image_view.h"
#include "camnet/io/csv_format.h"
#include "camnet/io/dataset.h"
#include "camnet/io/event_stream.h"
#include "camnet/io/output_guard.h"
#include "camnet/pipeline/backend.h"
#include "camnet/pipeline/mapping_session.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/pipeline/results_folder.h"
#include "camnet/pipeline/session_setup_config.h"

namespace camnet::cli {
namespace {

namespace fs = std::filesystem;

volatile sig_atomic_t g_stop = 0;

void OnSignal(int) { g_stop = 1; }

struct OnlineArgs {
  std::string dataset;
  std::string setup;
  std::string config;
  std::string out;
  std::string backend = "ekf";
  std::string images;
  double resolve_every_s = 0.0;
  bool skip_bad_lines = false;
  bool quiet = false;
};

// Lines from a file descriptor with read(2), so a signal interrupts a blocking read (the
// handler is installed without SA_RESTART) and the loop can stop.
class LineReader {
 public:
  explicit LineReader(int fd) : fd_(fd) {}
  // false at the end of input or when a stop was asked for.
  bool Next(std::string* line) {
    while (true) {
      const std::size_t newline = buffer_.find('\n', start_);
      if (newline != std::string::npos) {
        *line = buffer_.substr(start_, newline - start_);
        start_ = newline + 1;
        return true;
      }
      if (eof_) {
        if (start_ >= buffer_.size()) return false;
        *line = buffer_.substr(start_);  // a last line without its newline
        start_ = buffer_.size();
        return true;
      }
      if (g_stop) return false;
      buffer_.erase(0, start_);
      start_ = 0;
      char chunk[65536];
      const ssize_t n = ::read(fd_, chunk, sizeof(chunk));
      if (n < 0) {
        if (errno == EINTR) continue;  // g_stop is checked above
        throw std::runtime_error(std::string("reading standard input: ") + std::strerror(errno));
      }
      if (n == 0) eof_ = true;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

 private:
  int fd_;
  std::string buffer_;
  std::size_t start_ = 0;
  bool eof_ = false;
};

void PrintRobot(const MappingSession& session) {
  if (!session.Started()) return;
  const Estimator& e = session.Filter();
  const Pose2 p = e.RobotPose();
  const Mat3 P = e.RobotCovariance();
  std::string line = "robot " + FormatSecondsFromNs(e.TimeNs()) + " " + FormatDouble(p.x) + " " +
                     FormatDouble(p.y) + " 0 0 0 " + FormatDouble(std::sin(0.5 * p.theta)) + " " +
                     FormatDouble(std::cos(0.5 * p.theta));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) line += " " + FormatDouble(P(r, c));
  }
  std::cout << line << "\n" << std::flush;
}

void PrintMap(const MappingSession& session) {
  const std::vector<CameraStatus> cameras = session.Cameras();
  std::cout << "map " << FormatSecondsFromNs(session.TimeNs()) << " " << cameras.size() << "\n";
  for (const CameraStatus& c : cameras) {
    std::cout << "camera " << c.cam << " " << CameraStateName(c.state);
    if (c.state == CameraState::kMapped) {
      const Estimator& e = session.Filter();
      const Pose3 T = e.CameraPose(c.cam);
      const Eigen::Quaterniond q(T.linear());
      for (double v : {T.translation().x(), T.translation().y(), T.translation().z(), q.x(), q.y(),
                       q.z(), q.w()}) {
        std::cout << " " << FormatDouble(v);
      }
      const Mat6 P = e.CameraCovariance(c.cam);
      for (int r = 0; r < 6; ++r) {
        for (int k = 0; k < 6; ++k) std::cout << " " << FormatDouble(P(r, k));
      }
    } else {
      std::cout << " \"" << c.message << "\"";
    }
    std::cout << "\n";
  }
  std::cout << std::flush;
}

int RunOnline(const OnlineArgs& args) {
  const std::vector<Backend> backends = ParseBackendList(args.backend);
  CheckResultsFolderPath(args.out, {{args.dataset, "--dataset"},
                                    {args.setup, "--setup"},
                                    {args.config, "--config"},
                                    {args.images, "--images"}});
  const bool smooth =
      std::find(backends.begin(), backends.end(), Backend::kSmoother) != backends.end();
  SessionSetup setup = args.dataset.empty()
                           ? LoadSessionSetup(args.setup)
                           : SessionSetupOf(ReadDataset(args.dataset), args.dataset);
  SessionOptions options;
  if (!args.config.empty()) options.config = LoadMappingConfig(args.config);
  options.live_smoother = smooth && args.resolve_every_s > 0.0;
  options.resolve_every_s = args.resolve_every_s;
  MappingSession session(std::move(setup), options);

  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a signal ends a blocking read
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  EventStreamParser parser("stdin");
  LineReader reader(STDIN_FILENO);
  int exit_code = 0;
  std::vector<StreamEvent> events;
  auto handle = [&](const StreamEvent& event) {
    switch (event.kind) {
      case StreamEvent::Kind::kOdometry:
        session.AddOdometry(event.odometry);
        break;
      case StreamEvent::Kind::kImage: {
        const fs::path file = fs::path(event.file).is_absolute() || args.images.empty()
                                  ? fs::path(event.file)
                                  : fs::path(args.images) / event.file;
        session.AddImage(event.cam, event.t_ns, LoadGrayImage(file));
        break;
      }
      case StreamEvent::Kind::kDetections:
        session.AddDetections(event.detections);
        break;
      case StreamEvent::Kind::kMapRequest:
        PrintMap(session);
        return;
      case StreamEvent::Kind::kSolveRequest:
        session.RequestSolve();
        return;
    }
    PrintRobot(session);
  };
  // Runs the parsed events, then reports the line's error (if any): throws unless
  // --skip-bad-lines, which logs and goes on.
  auto drain = [&](const std::string& error) {
    for (const StreamEvent& event : events) {
      try {
        handle(event);
      } catch (const std::exception& e) {
        const std::string message = "stdin:" + std::to_string(event.line) + ": " + e.what();
        if (!args.skip_bad_lines) throw std::runtime_error(message);
        spdlog::warn("skipped: {}", message);
      }
    }
    events.clear();
    if (error.empty()) return;
    if (!args.skip_bad_lines) throw std::runtime_error(error);
    spdlog::warn("skipped: {}", error);
  };
  try {
    std::string line;
    while (reader.Next(&line)) {
      std::string error;
      try {
        parser.Line(line, &events);
      } catch (const ConfigError& e) {
        error = e.what();
      }
      drain(error);
      if (g_stop) break;
    }
    std::string error;
    try {
      parser.Finish(&events);
    } catch (const ConfigError& e) {
      error = e.what();
    }
    drain(error);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    exit_code = 1;
  }
  if (g_stop) spdlog::info("stopped by a signal after {} line(s)", parser.line());
  if (!session.Started()) {
    std::cerr << "error: no odometry came: nothing to write to " << args.out << "\n";
    return 1;
  }
  PrintMap(session);
  const SessionResults results = session.Finish(smooth);
  WriteResultsFolder(args.out, backends, results);
  if (!args.quiet) std::cerr << "results in " << args.out << "\n";
  return exit_code;
}

}  // namespace

void AddOnlineCommand(CLI::App& app) {
  auto args = std::make_shared<OnlineArgs>();
  auto* cmd = app.add_subcommand(
      "online",
      "Map live: events on standard input (docs/online.md), the robot's estimate after each on "
      "standard output, the results folder at the end of input or on SIGINT/SIGTERM");
  auto* dataset = cmd->add_option("--dataset", args->dataset,
                                  "Take the run's setup (target, initial pose, noise, image "
                                  "sizes) from this dataset folder")
                      ->check(CLI::ExistingDirectory);
  auto* setup = cmd->add_option("--setup", args->setup,
                                "Session setup YAML (docs/online.md): target, initial pose, "
                                "odometry noise, image sizes")
                    ->check(CLI::ExistingFile);
  dataset->excludes(setup);
  cmd->add_option("--config", args->config, "Mapping config YAML (as camnet map --config)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Results folder to write at the end")->required();
  cmd->add_option("--backend", args->backend,
                  "Results to write: ekf, smoother (the offline refinement at the end) or both")
      ->capture_default_str();
  cmd->add_option("--images", args->images, "Folder that relative image paths are under");
  cmd->add_option("--resolve-every", args->resolve_every_s,
                  "With the smoother: also keep a live smoother, re-solved on every new camera "
                  "and every this many seconds of run time (0: only the final refinement)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--skip-bad-lines", args->skip_bad_lines,
                "Log a malformed or out-of-order line on stderr and go on (default: stop)");
  cmd->add_flag("-q,--quiet", args->quiet, "No messages on stderr but errors");
  cmd->callback([args, dataset, setup] {
    if (dataset->count() == 0 && setup->count() == 0) {
      throw CLI::ValidationError("--dataset or --setup", "one of them is required");
    }
    SetExitCode(RunOnline(*args));
  });
}

}  // namespace camnet::cli
