// `camnet detect`: run the AprilTag detector over every image of a dataset and
// write its detections.csv (keeping dataset.yaml's contents in step).

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "camnet/commands.h"
#include "camnet/config/config_node.h"
#include "camnet/core/limits.h"
#include "camnet/detection/batch_detection.h"
#include "camnet/detection/detector_config.h"
#include "camnet/io/dataset.h"
#include "camnet/io/dataset_layout.h"
#include "camnet/io/output_guard.h"
#include "camnet/target/target_config.h"

namespace camnet::cli {
namespace {

struct DetectOptions {
  std::string dataset;
  std::string config;
  int threads = 2;
};

// Progress on stderr: a bar redrawn in place on a terminal; one line per 10 %
// otherwise, so logs stay readable.
class ProgressBar {
 public:
  explicit ProgressBar(bool terminal) : terminal_(terminal) {}
  void Update(std::size_t done, std::size_t total) {
    if (total == 0) return;
    const int percent = static_cast<int>(100 * done / total);
    const int step = terminal_ ? percent : percent / 10 * 10;
    if (step == last_step_) return;
    last_step_ = step;
    if (!terminal_) {
      std::cerr << "detecting " << std::setw(3) << step << "%  " << done << "/" << total
                << " images\n";
      return;
    }
    constexpr int kWidth = 40;
    const int filled = kWidth * percent / 100;
    std::cerr << "\rdetecting [" << std::string(filled, '#') << std::string(kWidth - filled, ' ')
              << "] " << std::setw(3) << percent << "%  " << done << "/" << total << " images"
              << std::flush;
    if (done == total) std::cerr << "\n";
  }

 private:
  bool terminal_;
  int last_step_ = -1;
};

std::string Describe(const DetectorOptions& o) {
  std::ostringstream out;
  out << o.family << ", quad_decimate " << o.quad_decimate << ", quad_sigma " << o.quad_sigma
      << ", refine_edges " << (o.refine_edges ? "on" : "off") << ", decode_sharpening "
      << o.decode_sharpening << ", max_hamming " << o.max_hamming << ", min_decision_margin "
      << o.min_decision_margin << ", nthreads " << o.nthreads;
  return out.str();
}

void PrintDuplicates(const std::vector<DetectionResult>& results) {
  constexpr std::size_t kMaxListed = 10;
  std::size_t listed = 0, images = 0;
  for (const DetectionResult& r : results) {
    if (r.duplicate_ids.empty()) continue;
    ++images;
    if (listed++ >= kMaxListed) continue;
    std::cerr << "warning: cam" << r.observation.cam << " t_ns " << r.observation.t_ns
              << ": tag id";
    for (int id : r.duplicate_ids) std::cerr << " " << id;
    std::cerr << " seen more than once; all copies dropped\n";
  }
  if (images > kMaxListed) {
    std::cerr << "warning: ... and " << images - kMaxListed << " more images with duplicated ids\n";
  }
}

int Run(const DetectOptions& options) {
  const std::filesystem::path dir = options.dataset;
  // detect updates the dataset in place (detections.csv, dataset.yaml): its one other input,
  // the detector config, must not be one of those files.
  for (const char* file : {"detections.csv", "dataset.yaml"}) {
    CheckOutputPath(dir / file, file, {{options.config, "--config"}});
  }
  Dataset dataset = ReadDataset(dir);
  const TargetModel target = LoadTarget(dataset.target_config);
  const DetectorOptions detector =
      options.config.empty() ? DetectorOptions() : LoadDetectorOptions(options.config);
  if (detector.family != target.family()) {
    std::cerr << "error: the detector decodes " << detector.family << " but the target's tags are "
              << target.family() << "\n";
    return 1;
  }

  std::vector<ImageJob> jobs;
  for (const auto& [cam, records] : dataset.images) {
    const std::filesystem::path data_dir = CameraImageFolder(dir, cam);
    for (const ImageRecord& record : records) {
      jobs.push_back(ImageJob{cam, record.t_ns, data_dir / record.file});
    }
  }
  if (jobs.empty()) {
    std::cerr << "error: " << dir.string()
              << " has no images (cam<i>/data.csv lists none); nothing to detect\n";
    return 1;
  }

  std::cout << "dataset   " << dir.string() << " (" << dataset.images.size() << " cameras, "
            << jobs.size() << " images)\n"
            << "detector  " << Describe(detector) << "\n"
            << "workers   " << options.threads << "\n";
  ProgressBar bar(isatty(STDERR_FILENO) != 0);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<DetectionResult> results =
      DetectImageFiles(jobs, detector, &target, options.threads,
                       [&bar](std::size_t done, std::size_t total) { bar.Update(done, total); });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  PrintDuplicates(results);

  std::vector<ImageObservation> observations;
  for (ImageObservation& o : TimeOrderedObservations(results)) {
    if (!o.tags.empty()) observations.push_back(std::move(o));
  }
  dataset.detections = std::move(observations);
  WriteDataset(dir, dataset);

  const DetectionTotals totals = Summarize(results);
  std::map<int, std::pair<std::size_t, std::size_t>> per_camera;  // images, tags
  for (const DetectionResult& r : results) {
    auto& [images, tags] = per_camera[r.observation.cam];
    ++images;
    tags += r.observation.tags.size();
  }
  std::cout << std::fixed << std::setprecision(1) << "detected  " << totals.num_images
            << " images in " << seconds << " s ("
            << (seconds > 0 ? static_cast<double>(totals.num_images) / seconds : 0.0)
            << " images/s)\n";
  for (const auto& [cam, counts] : per_camera) {
    std::cout << "  cam" << cam << "  " << counts.first << " images, " << counts.second
              << " target tags\n";
  }
  std::cout << "images with target tags  " << totals.num_images_with_tags << "\n"
            << "target tags kept         " << totals.num_tags << " (" << 4 * totals.num_tags
            << " corners)\n"
            << "dropped, not on target   " << totals.num_not_on_target << "\n"
            << "dropped, low margin      " << totals.num_low_margin << "\n"
            << "duplicated ids           " << totals.num_duplicate_ids << " ("
            << totals.num_duplicates_dropped << " detections dropped)\n"
            << "wrote " << (dir / "detections.csv").string() << "\n";
  return 0;
}

}  // namespace

void AddDetectCommand(CLI::App& app) {
  auto options = std::make_shared<DetectOptions>();
  auto* cmd = app.add_subcommand(
      "detect",
      "Detect the target's AprilTags in every image of a dataset and write its detections.csv");
  cmd->add_option("-d,--dataset", options->dataset, "Dataset folder (with cam<i>/data.csv)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("-c,--config", options->config,
                  "YAML with a `detector:` mapping (default: libapriltag's defaults; "
                  "quad_decimate: 1 finds tags under ~20 px)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-j,--threads", options->threads,
                  "Worker threads, one detector each (images are spread over them)")
      ->capture_default_str()
      ->check(CLI::Range(1, limits::kMaxThreads));
  cmd->callback([options] {
    try {
      SetExitCode(Run(*options));
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      SetExitCode(1);
    }
  });
}

}  // namespace camnet::cli
