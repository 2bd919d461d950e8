// camnet: one executable, one subcommand per job (see `camnet --help`).

#include <glog/logging.h>
#include <spdlog/spdlog.h>

#include <exception>
#include <iostream>

#include "camnet/commands.h"
#include "camnet/config/config_error.h"

namespace camnet::cli {
namespace {
int g_exit_code = 0;
}
void SetExitCode(int code) { g_exit_code = code; }
int ExitCode() { return g_exit_code; }
}  // namespace camnet::cli

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = 2;  // Ceres' glog chatter stays quiet; camnet logs through spdlog.

  CLI::App app{
      "camnet: map a network of fixed, uncalibrated cameras with a robot carrying a rigid "
      "AprilTag target, and localize the robot in the same frame."};
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Log debug messages");
  app.set_version_flag("--version", "camnet " CAMNET_VERSION_STRING);

  app.parse_complete_callback([&verbose] {
    if (verbose) spdlog::set_level(spdlog::level::debug);
  });

  camnet::cli::AddVersionCommand(app);
  camnet::cli::AddTargetCommand(app);
  camnet::cli::AddSimulateCommand(app);
  camnet::cli::AddDetectCommand(app);
  camnet::cli::AddCalibrateCommand(app);
  camnet::cli::AddMapCommand(app);
  camnet::cli::AddEvalCommand(app);
  camnet::cli::AddCompareCommand(app);
  camnet::cli::AddCrlbCommand(app);
  camnet::cli::AddOnlineCommand(app);
  camnet::cli::AddEventsCommand(app);
  camnet::cli::AddExploreCommand(app);
  camnet::cli::AddPosegraphCommand(app);
  camnet::cli::AddExperimentCommand(app);
  camnet::cli::AddExperimentCompareCommand(*app.get_subcommand("experiment"));
  camnet::cli::AddExperimentExploreCommand(*app.get_subcommand("experiment"));
  camnet::cli::AddExperimentFaultsCommand(*app.get_subcommand("experiment"));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const camnet::ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return camnet::cli::ExitCode();
}
