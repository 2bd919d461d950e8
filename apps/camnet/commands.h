#pragma once
// Each camnet subcommand registers itself on the root CLI11 app. A subcommand
// parses and validates its options, calls the library, prints, and sets its
// exit code through SetExitCode; it holds no algorithm.

#include <CLI/CLI.hpp>

#include <string>

namespace camnet {
struct AdaptiveOptions;
}

namespace camnet::cli {

// The process exit code chosen by the subcommand that ran (0 when none set one).
void SetExitCode(int code);
int ExitCode();

void AddVersionCommand(CLI::App& app);
void AddTargetCommand(CLI::App& app);
void AddSimulateCommand(CLI::App& app);
void AddDetectCommand(CLI::App& app);
void AddPosegraphCommand(CLI::App& app);
void AddCalibrateCommand(CLI::App& app);
void AddMapCommand(CLI::App& app);
void AddEvalCommand(CLI::App& app);
void AddCompareCommand(CLI::App& app);
void AddCrlbCommand(CLI::App& app);
void AddOnlineCommand(CLI::App& app);
void AddEventsCommand(CLI::App& app);
void AddExploreCommand(CLI::App& app);
// `--knowledge edges|map` (docs/exploration.md), shared by explore and experiment explore.
void AddKnowledgeOption(CLI::App& cmd, std::string* knowledge);
// --sightings all|stops|ends (ExplorationOptions::sightings).
void AddSightingsOption(CLI::App& cmd, std::string* sightings);
// The adaptive strategy's settings (docs/exploration.md), shared the same way.
struct AdaptiveArgs {
  std::string criterion = "d";
  double lambda = -1.0;      // < 0: the default
  double lambda_end = -1.0;  // < 0: as lambda
  std::string lambda_units = "absolute";
  int horizon = 2;
  double robot_sigma_cap_m = 1.0e9;
  double bound_m = 0.10;
  int images_per_visit = -1;  // < 0: the default
  std::string forecast_bias = "reducible";
};
void AddAdaptiveOptions(CLI::App& cmd, AdaptiveArgs* args);
// Throws std::invalid_argument for settings out of range.
camnet::AdaptiveOptions ToAdaptiveOptions(const AdaptiveArgs& args);
void AddExperimentCommand(CLI::App& app);
// `camnet experiment compare`, added to the `experiment` subcommand.
void AddExperimentCompareCommand(CLI::App& experiment);
// `camnet experiment faults` (docs/reliability.md).
void AddExperimentFaultsCommand(CLI::App& experiment);
// `camnet experiment explore` and `explore-merge`.
void AddExperimentExploreCommand(CLI::App& experiment);

}  // namespace camnet::cli
