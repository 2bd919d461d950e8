// `camnet events --dataset D [--images]`: a dataset's events in the line format `camnet online`
// reads (camnet/io/event_stream.h), on standard output: to replay a recorded run through the
// live session (`camnet events --dataset D | camnet online --dataset D --out R`), or to see the
// format.

#include <iostream>
#include <memory>
#include <string>

#include "camnet/commands.h"
#include "camnet/io/dataset.h"
#include "camnet/io/event_stream.h"

namespace camnet::cli {

void AddEventsCommand(CLI::App& app) {
  struct Args {
    std::string dataset;
    bool images = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd =
      app.add_subcommand("events",
                         "Print a dataset's odometry and detections (or images) as the event lines "
                         "camnet online reads");
  cmd->add_option("--dataset", args->dataset, "Dataset folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--images", args->images,
                "Image events (the detector runs online) instead of the detections.csv rows");
  cmd->callback([args] {
    const Dataset dataset = ReadDataset(args->dataset);
    WriteDatasetEvents(dataset, args->dataset, args->images, std::cout);
    std::cout.flush();
    SetExitCode(std::cout ? 0 : 1);
  });
}

}  // namespace camnet::cli
