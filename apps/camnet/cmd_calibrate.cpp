// `camnet calibrate`: intrinsics for every camera of a dataset from its detections of the
// robot's target, or for one camera from chessboard photos. Writes OpenCV FileStorage YAML with
// per-parameter standard deviations and the RMS reprojection error, and prints a summary.
//
// Exit code (dataset mode): 0 when at least one camera was calibrated — a camera the robot
// never showed the target well is reported with the reason, and the others are still usable —
// unless --strict, which makes any refused camera exit 2; 1 when no camera was calibrated or on
// any error. Chessboard mode: 0 when calibrated, 1 otherwise.

#include <glob.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "camnet/calib/calibration_config.h"
#include "camnet/calib/calibration_data.h"
#include "camnet/calib/camera_calibrator.h"
#include "camnet/calib/chessboard.h"
#include "camnet/commands.h"
#include "camnet/core/limits.h"
#include "camnet/detection/gray_image_view.h"
#include "camnet/io/camera_yaml.h"
#include "camnet/io/dataset.h"
#include "camnet/io/dataset_layout.h"
#include "camnet/io/output_guard.h"
#include "camnet/pipeline/results_folder.h"
#include "camnet/target/target_config.h"

namespace camnet::cli {
namespace {

struct CalibrateOptions {
  // Dataset mode.
  std::string dataset;
  int max_images = 30;
  bool strict = false;
  std::string image_size;  // "WxH", overrides what the dataset says
  // Chessboard mode.
  std::string chessboard;  // "COLSxROWS" inner corners
  double square = 1.0;
  std::string images;  // glob
  // Both.
  std::string out;
  std::string config;
  std::string distortion;  // comma-separated subset of k1,k2,p1,p2,k3
};

// "AxB" -> (A, B); throws std::invalid_argument naming the option.
std::pair<int, int> ParseSize(const std::string& text, const char* what) {
  int a = 0, b = 0;
  char x = 0, extra = 0;
  std::istringstream in(text);
  if (!(in >> a >> x >> b) || (x != 'x' && x != 'X') || (in >> extra) || a <= 0 || b <= 0) {
    throw std::invalid_argument(std::string(what) + " must look like 9x6, got '" + text + "'");
  }
  return {a, b};
}

std::array<bool, 5> ParseDistortion(const std::string& text) {
  static const std::array<const char*, 5> kNames = {"k1", "k2", "p1", "p2", "k3"};
  std::array<bool, 5> free = {false, false, false, false, false};
  if (text == "none") return free;
  std::istringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto it = std::find(kNames.begin(), kNames.end(), name);
    if (it == kNames.end()) {
      throw std::invalid_argument("--distortion: unknown coefficient '" + name +
                                  "' (expected a comma-separated subset of k1,k2,p1,p2,k3, or "
                                  "none)");
    }
    free[it - kNames.begin()] = true;
  }
  return free;
}

std::string FreeDistortionText(const std::array<bool, 5>& free) {
  static const std::array<const char*, 5> kNames = {"k1", "k2", "p1", "p2", "k3"};
  std::string text;
  for (int i = 0; i < 5; ++i) {
    if (free[i]) text += (text.empty() ? "" : ",") + std::string(kNames[i]);
  }
  return text.empty() ? "none" : text;
}

CalibrationOptions LoadOptions(const CalibrateOptions& cli) {
  CalibrationOptions options =
      cli.config.empty() ? CalibrationOptions() : LoadCalibrationConfig(cli.config).calibration;
  if (!cli.distortion.empty()) options.free_distortion = ParseDistortion(cli.distortion);
  options.Validate();
  return options;
}

std::string PlusMinus(double value, double std, int precision) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f ± %.*f", precision, value, precision, std);
  return buffer;
}

void PrintIntrinsics(const CalibrationResult& r) {
  static const std::array<const char*, kNumIntrinsics> kNames = {"fx", "fy", "cx", "cy", "k1",
                                                                 "k2", "p1", "p2", "k3"};
  for (int i = 0; i < kNumIntrinsics; ++i) {
    const int precision = i < kIndexK1 ? 2 : 5;
    std::printf("  %-3s %s%s\n", kNames[i],
                PlusMinus(r.camera.params[i], r.param_std[i], precision).c_str(),
                i >= kIndexK1 && r.param_std[i] == 0.0 ? "  (fixed)" : "");
  }
  std::printf("  RMS %.3f px over %d points in %zu images (covariance scaled by sigma %.3f px)\n",
              r.rms_px, r.num_points, r.images.size(), r.sigma_px);
  std::printf(
      "  conditioning: Zhang sigma4/sigma1 %.3g, plane orientations span %.1f deg, focal std "
      "%.2f %%, principal point std %.2f %% of f, image-corner std %.1f px\n",
      r.conditioning.zhang_relative_sigma4, r.conditioning.plane_orientation_spread_deg,
      100.0 * r.conditioning.relative_focal_std, 100.0 * r.conditioning.principal_point_std,
      r.conditioning.corner_std_px);
}

void WriteResult(const std::filesystem::path& path, const CalibrationResult& r,
                 const std::string& name) {
  CameraCalibrationFile file;
  file.camera = r.camera;
  file.param_std = r.param_std;
  file.rms_px = r.rms_px;
  file.num_images = static_cast<int>(r.images.size());
  file.camera_name = name;
  WriteCameraYaml(path, file);
}

// The image size of every camera: --image-size, else what the dataset tells (its first image's
// PNG header, else the ground truth: KnownImageSizes), else its first image decoded (an image
// format other than PNG). A camera missing from the map has no known size. The detections are
// checked against these sizes (a corner outside its image is an error naming the line).
std::map<int, KnownImageSize> ImageSizes(const CalibrateOptions& cli, const Dataset& dataset,
                                         const std::filesystem::path& dir) {
  std::map<int, KnownImageSize> sizes;
  if (!cli.image_size.empty()) {
    const auto [width, height] = ParseSize(cli.image_size, "--image-size");
    for (const int cam : dataset.cameras) {
      sizes[cam] = KnownImageSize{{width, height}, "--image-size " + cli.image_size};
    }
  } else {
    sizes = KnownImageSizes(dataset, dir);
    for (const int cam : dataset.cameras) {
      const auto it = dataset.images.find(cam);
      if (sizes.count(cam) != 0 || it == dataset.images.end() || it->second.empty()) continue;
      const std::filesystem::path first = ImagePath(dir, cam, it->second.front());
      const GrayImage image = LoadGrayImage(first);
      sizes[cam] = KnownImageSize{{image.width, image.height}, first.string()};
    }
  }
  CheckDetectionsInsideImages(dir, sizes);
  return sizes;
}

// The output folder of dataset mode is replaced as a whole, so it may only hold what an earlier
// run wrote (cam<i>.yaml files): anything else in it is refused before the run, never removed.
void CheckCalibrationFolder(const std::filesystem::path& out) {
  std::error_code ec;
  if (!std::filesystem::exists(out, ec)) return;
  if (!std::filesystem::is_directory(out, ec)) {
    throw std::invalid_argument("--out '" + out.string() + "' exists and is not a folder");
  }
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    const bool camera_file = entry.is_regular_file() && name.size() > 8 &&
                             name.rfind("cam", 0) == 0 &&
                             name.compare(name.size() - 5, 5, ".yaml") == 0;
    if (!camera_file) {
      throw std::invalid_argument("--out '" + out.string() + "' holds '" + name +
                                  "', which is not a cam<i>.yaml file: the folder is replaced "
                                  "as a whole, so give a new or a calibration output folder");
    }
  }
}

int RunDataset(const CalibrateOptions& cli) {
  const std::filesystem::path dir = cli.dataset;
  CheckResultsFolderPath(cli.out, {{cli.dataset, "--dataset"}, {cli.config, "--config"}});
  CheckCalibrationFolder(cli.out);
  const Dataset dataset = ReadDataset(dir);
  if (!dataset.detections) {
    std::cerr << "error: " << dir.string()
              << " has no detections.csv (run `camnet detect --dataset " << dir.string()
              << "` first)\n";
    return 1;
  }
  // Before anything is printed: a corner outside its image is an input error.
  const std::map<int, KnownImageSize> sizes = ImageSizes(cli, dataset, dir);
  const TargetModel target = LoadTarget(dataset.target_config);
  const CalibrationOptions options = LoadOptions(cli);
  // The output folder is written after every camera is calibrated, staged in "<out>.partial"
  // and swapped in with one rename (pipeline/results_folder.h): a run killed at any moment leaves
  // the previous folder or the new one, and a run that calibrates nothing leaves nothing behind.
  const std::filesystem::path out = cli.out;
  std::printf("dataset     %s (%zu cameras, %zu images with detections)\n", dir.string().c_str(),
              dataset.cameras.size(), dataset.detections->size());
  std::printf(
      "calibrating from the first %d images of each camera's calibration segment; "
      "free distortion: %s\n\n",
      cli.max_images, FreeDistortionText(options.free_distortion).c_str());

  struct Row {
    int cam = 0;
    std::optional<CalibrationResult> result;
    std::string reason;
  };
  std::vector<Row> rows;
  for (int cam : dataset.cameras) {
    Row row;
    row.cam = cam;
    const auto size = sizes.find(cam);
    if (size == sizes.end()) {
      row.reason = "image size unknown (no images, no ground truth): pass --image-size WxH";
      rows.push_back(row);
      continue;
    }
    const CalibrationData data = MakeTagCalibrationData(
        target, CalibrationObservations(dataset, cam), cam, size->second.size.width,
        size->second.size.height, cli.max_images, options.min_points_per_view);
    row.result = CalibrateCamera(data, options);
    if (!row.result->ok()) row.reason = row.result->message;
    rows.push_back(std::move(row));
  }
  const bool any_calibrated = std::any_of(
      rows.begin(), rows.end(), [](const Row& row) { return row.result && row.result->ok(); });
  if (any_calibrated) {
    ReplaceFolder(out, [&](const std::filesystem::path& staging) {
      for (const Row& row : rows) {
        if (!row.result || !row.result->ok()) continue;
        const std::string name = CameraFolderName(row.cam);
        WriteResult(staging / (name + ".yaml"), *row.result, name);
      }
    });
  }

  std::printf("%-5s %6s %7s %8s  %-16s %-16s %-16s %-16s %-18s\n", "cam", "images", "points",
              "RMS px", "fx", "fy", "cx", "cy", "k1");
  int calibrated = 0;
  for (const Row& row : rows) {
    if (!row.result || !row.result->ok()) {
      std::printf("cam%-2d REFUSED: %s\n", row.cam, row.reason.c_str());
      continue;
    }
    ++calibrated;
    const CalibrationResult& r = *row.result;
    std::printf("cam%-2d %6zu %7d %8.3f  %-16s %-16s %-16s %-16s %-18s\n", row.cam, r.images.size(),
                r.num_points, r.rms_px, PlusMinus(r.camera.fx(), r.param_std[kIndexFx], 1).c_str(),
                PlusMinus(r.camera.fy(), r.param_std[kIndexFy], 1).c_str(),
                PlusMinus(r.camera.cx(), r.param_std[kIndexCx], 1).c_str(),
                PlusMinus(r.camera.cy(), r.param_std[kIndexCy], 1).c_str(),
                PlusMinus(r.camera.params[kIndexK1], r.param_std[kIndexK1], 4).c_str());
  }
  if (dataset.groundtruth && calibrated > 0) {
    std::printf("\nagainst the dataset's ground truth (estimate - truth):\n");
    std::printf("%-5s %9s %9s %9s %9s %9s\n", "cam", "fx", "fy", "cx", "cy", "k1");
    for (const Row& row : rows) {
      if (!row.result || !row.result->ok()) continue;
      for (const CameraTruth& truth : dataset.groundtruth->cameras) {
        if (truth.cam != row.cam) continue;
        const IntrinsicsVector d = row.result->camera.params - truth.camera.params;
        std::printf("cam%-2d %9.2f %9.2f %9.2f %9.2f %9.4f\n", row.cam, d[kIndexFx], d[kIndexFy],
                    d[kIndexCx], d[kIndexCy], d[kIndexK1]);
      }
    }
  }
  if (calibrated > 0) {
    std::printf("\n%d of %zu cameras calibrated; intrinsics written to %s/cam<i>.yaml\n",
                calibrated, rows.size(), out.string().c_str());
  } else {
    std::printf("\n0 of %zu cameras calibrated; nothing written\n", rows.size());
  }
  if (calibrated == 0) return 1;
  if (cli.strict && calibrated < static_cast<int>(rows.size())) return 2;
  return 0;
}

std::vector<std::string> Glob(const std::string& pattern) {
  glob_t matches{};
  const int status = glob(pattern.c_str(), 0, nullptr, &matches);
  std::vector<std::string> files;
  if (status == 0) {
    for (std::size_t i = 0; i < matches.gl_pathc; ++i) files.emplace_back(matches.gl_pathv[i]);
  }
  globfree(&matches);
  std::sort(files.begin(), files.end());
  return files;
}

int RunChessboard(const CalibrateOptions& cli) {
  const auto [cols, rows] = ParseSize(cli.chessboard, "--chessboard");
  if (!(cli.square > 0.0)) throw std::invalid_argument("--square must be positive");
  if (cli.images.empty()) throw std::invalid_argument("--chessboard needs --images 'GLOB'");
  if (cli.out.empty()) throw std::invalid_argument("--chessboard needs --out FILE.yml");
  const std::vector<std::string> files = Glob(cli.images);
  if (files.empty()) {
    std::cerr << "error: no file matches '" << cli.images << "'\n";
    return 1;
  }
  std::vector<InputPath> inputs = {{cli.config, "--config"}};
  for (const std::string& file : files) inputs.push_back({file, "--images"});
  CheckOutputPath(cli.out, "--out", inputs);
  CheckOutputFolderExists(cli.out, "--out");
  // OpenCV's calibration default: all five coefficients, unless a config or --distortion says.
  CalibrateOptions defaults = cli;
  if (cli.config.empty() && cli.distortion.empty()) defaults.distortion = "k1,k2,p1,p2,k3";
  const CalibrationOptions options = LoadOptions(defaults);

  CalibrationData data;
  std::vector<std::string> used;
  for (const std::string& file : files) {
    const ChessboardDetection board = DetectChessboard(file, cols, rows);
    if (!board.found) {
      std::printf("  %-40s board not found, skipped\n", file.c_str());
      continue;
    }
    if (data.width != 0 && (board.width != data.width || board.height != data.height)) {
      std::cerr << "error: " << file << " is " << board.width << "x" << board.height
                << " but earlier images are " << data.width << "x" << data.height << "\n";
      return 1;
    }
    data.width = board.width;
    data.height = board.height;
    data.images.push_back(MakeChessboardCalibrationImage(board.corners, cols, rows, cli.square,
                                                         static_cast<std::int64_t>(used.size())));
    used.push_back(file);
  }
  if (data.images.empty()) {
    std::cerr << "error: no " << cli.chessboard << " board found in any of " << files.size()
              << " images\n";
    return 1;
  }
  std::printf(
      "chessboard  %dx%d inner corners, square %g; %zu of %zu images with a board; "
      "free distortion: %s\n",
      cols, rows, cli.square, used.size(), files.size(),
      FreeDistortionText(options.free_distortion).c_str());
  const CalibrationResult result = CalibrateCamera(data, options);
  if (!result.ok()) {
    std::printf("REFUSED: %s\n", result.message.c_str());
    return 1;
  }
  for (const CalibratedImage& image : result.images) {
    std::printf("  %-40s RMS %.3f px\n", used[image.index].c_str(), image.rms_px);
  }
  std::printf("%s\n", result.message.c_str());
  PrintIntrinsics(result);
  WriteResult(cli.out, result, "");
  std::printf("written to %s\n", cli.out.c_str());
  return 0;
}

int Run(const CalibrateOptions& cli) {
  if (!cli.chessboard.empty()) {
    if (!cli.dataset.empty())
      throw std::invalid_argument("give --dataset or --chessboard, not both");
    return RunChessboard(cli);
  }
  if (cli.dataset.empty()) throw std::invalid_argument("give --dataset DIR or --chessboard CxR");
  if (cli.out.empty()) throw std::invalid_argument("--dataset needs --out DIR");
  limits::CheckRange("--max-images", cli.max_images, 1, limits::kMaxCalibrationImages);
  return RunDataset(cli);
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  auto options = std::make_shared<CalibrateOptions>();
  auto* cmd = app.add_subcommand(
      "calibrate",
      "Calibrate cameras: every camera of a dataset from its detections of the robot's target "
      "(--dataset), or one camera from chessboard photos (--chessboard)");
  cmd->add_option("-d,--dataset", options->dataset, "Dataset folder with detections.csv")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("-o,--out", options->out,
                  "Output: a folder for cam<i>.yaml (--dataset), or the .yml file (--chessboard)");
  cmd->add_option("-n,--max-images", options->max_images,
                  "Images per camera: the first N of its calibration segment (or of all its "
                  "images when the dataset records no segment) with enough target corners")
      ->capture_default_str();
  cmd->add_flag("--strict", options->strict,
                "Exit with code 2 if any camera is refused (default: 0 if at least one is "
                "calibrated)");
  cmd->add_option("--image-size", options->image_size,
                  "Image size WxH (default: read from the first image, else the ground truth)");
  cmd->add_option("--chessboard", options->chessboard,
                  "Chessboard inner corners COLSxROWS, e.g. 9x6 (OpenCV's patternSize)");
  cmd->add_option("--square", options->square, "Chessboard square side (sets the pose units)")
      ->capture_default_str();
  cmd->add_option("--images", options->images, "Chessboard photos, a quoted glob: 'dir/left*.jpg'");
  cmd->add_option("-c,--config", options->config,
                  "YAML with a `calibration:` mapping (camnet/calib/calibration_config.h)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--distortion", options->distortion,
                  "Free distortion coefficients, e.g. k1,k2,p1,p2 or none (default: k1 for "
                  "--dataset, all five for --chessboard)");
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
