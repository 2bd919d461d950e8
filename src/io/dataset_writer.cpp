#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>

#include "camnet/io/atomic_file.h"
#include "camnet/io/csv_format.h"
#include "camnet/io/dataset.h"
#include "camnet/io/dataset_layout.h"
#include "io/dataset_files.h"
#include "io/dataset_parts.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Invalid(const std::string& what) {
  throw std::invalid_argument("WriteDataset: " + what);
}

void CheckFinite(double v, const std::string& what) {
  if (!std::isfinite(v)) Invalid(what + " is not finite");
}

// Everything the reader would refuse is refused here first, so a written
// dataset always reads back.
void ValidateForWrite(const Dataset& d) {
  if (d.version != kDatasetFormatVersion) {
    Invalid("version " + std::to_string(d.version) + " cannot be written (only " +
            std::to_string(kDatasetFormatVersion) + ")");
  }
  if (d.target_config.empty() || !fs::is_regular_file(d.target_config)) {
    Invalid("target_config '" + d.target_config.string() + "' is not a file");
  }
  try {
    d.odometry_noise.Validate();
  } catch (const std::invalid_argument& e) {
    Invalid(e.what());
  }
  if (!(d.pixel_sigma >= 0.0) || !std::isfinite(d.pixel_sigma)) Invalid("pixel_sigma must be >= 0");
  CheckFinite(d.initial_pose.x + d.initial_pose.y + d.initial_pose.theta, "initial_pose");
  std::set<int> cams;
  for (std::size_t i = 0; i < d.cameras.size(); ++i) {
    if (d.cameras[i] < 0) Invalid("camera ids must be >= 0");
    if (i > 0 && d.cameras[i] <= d.cameras[i - 1]) Invalid("cameras must be unique and ascending");
    cams.insert(d.cameras[i]);
  }
  for (std::size_t i = 0; i < d.odometry.size(); ++i) {
    const OdometryRecord& r = d.odometry[i];
    if (i > 0 && r.t_ns <= d.odometry[i - 1].t_ns) {
      Invalid("odometry record " + std::to_string(i) + " is not after the previous one");
    }
    CheckFinite(r.increment.x + r.increment.y + r.increment.theta,
                "odometry record " + std::to_string(i));
  }
  for (const auto& [cam, records] : d.images) {
    if (cams.count(cam) == 0)
      Invalid("images of camera " + std::to_string(cam) + " not in cameras");
    for (std::size_t i = 0; i < records.size(); ++i) {
      if (i > 0 && records[i].t_ns <= records[i - 1].t_ns) {
        Invalid("images of camera " + std::to_string(cam) + " are not time-ordered");
      }
      const std::string& f = records[i].file;
      if (f.empty() || f.find_first_of(",\n\r") != std::string::npos) {
        Invalid("image file name '" + f + "' is empty or holds ',' or a line break");
      }
    }
  }
  if (d.detections) {
    for (std::size_t i = 0; i < d.detections->size(); ++i) {
      const ImageObservation& o = (*d.detections)[i];
      if (cams.count(o.cam) == 0) {
        Invalid("detection of camera " + std::to_string(o.cam) + " not in cameras");
      }
      if (i > 0 && o.t_ns < (*d.detections)[i - 1].t_ns) Invalid("detections are not time-ordered");
    }
  }
  if (d.groundtruth) {
    const auto& robot = d.groundtruth->robot;
    for (std::size_t i = 1; i < robot.size(); ++i) {
      if (robot[i].t_ns <= robot[i - 1].t_ns) Invalid("ground-truth poses are not time-ordered");
    }
    for (std::size_t i = 0; i < d.groundtruth->cameras.size(); ++i) {
      const CameraTruth& c = d.groundtruth->cameras[i];
      if (cams.count(c.cam) == 0) {
        Invalid("ground truth of camera " + std::to_string(c.cam) + " not in cameras");
      }
      if (i > 0 && c.cam <= d.groundtruth->cameras[i - 1].cam) {
        Invalid("ground-truth cameras must be ascending");
      }
      c.camera.Validate();
    }
  }
  for (std::size_t i = 0; i < d.calibration.size(); ++i) {
    const CalibrationSegment& c = d.calibration[i];
    if (cams.count(c.cam) == 0) Invalid("calibration of unknown camera " + std::to_string(c.cam));
    if (c.t_end_ns < c.t_begin_ns) Invalid("calibration segment ends before it begins");
    if (i > 0 && c.t_begin_ns < d.calibration[i - 1].t_begin_ns) {
      Invalid("calibration segments are not time-ordered");
    }
  }
}

void CreateDirectories(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create '" + dir.string() + "': " + ec.message());
}

}  // namespace

void WriteDataset(const fs::path& dir, const Dataset& d) {
  ValidateForWrite(d);
  CreateDirectories(dir);
  dataset_parts::Counts counts;

  const fs::path target = dir / dataset_files::kTargetYaml;
  std::error_code ec;
  if (!fs::exists(target) || !fs::equivalent(d.target_config, target, ec)) {
    WriteFileAtomically(target, dataset_files::ReadFileBytes(d.target_config));
  }

  std::string odometry = std::string(dataset_files::kOdometryHeader) + "\n";
  for (const OdometryRecord& r : d.odometry) {
    odometry += FormatInt(r.t_ns) + "," + FormatDouble(r.increment.x) + "," +
                FormatDouble(r.increment.y) + "," + FormatDouble(r.increment.theta) + "\n";
  }
  WriteFileAtomically(dir / dataset_files::kOdometryCsv, odometry);
  counts.odometry_records = d.odometry.size();

  for (int cam : d.cameras) {
    const fs::path cam_dir = dir / CameraFolderName(cam);
    CreateDirectories(cam_dir / "data");
    std::string text = std::string(dataset_files::kImagesHeader) + "\n";
    const auto it = d.images.find(cam);
    if (it != d.images.end()) {
      for (const ImageRecord& r : it->second) text += FormatInt(r.t_ns) + "," + r.file + "\n";
      counts.images[cam] = it->second.size();
    }
    WriteFileAtomically(cam_dir / "data.csv", text);
  }

  const fs::path detections = dir / dataset_files::kDetectionsCsv;
  if (d.detections) {
    WriteDetectionsCsv(detections, *d.detections);
    std::size_t rows = 0;
    for (const ImageObservation& o : *d.detections) rows += 4 * o.tags.size();
    counts.detection_rows = rows;
  } else {
    fs::remove(detections, ec);
  }

  if (d.groundtruth) {
    const fs::path gt = dir / dataset_files::kGroundTruthDir;
    CreateDirectories(gt);
    WriteFileAtomically(gt / dataset_files::kRobotCsv,
                        dataset_parts::RobotCsvText(d.groundtruth->robot));
    WriteFileAtomically(gt / dataset_files::kRobotTum,
                        dataset_parts::RobotTumText(d.groundtruth->robot));
    WriteFileAtomically(gt / dataset_files::kCamerasYaml,
                        dataset_parts::CamerasYamlText(d.groundtruth->cameras));
    counts.groundtruth_poses = d.groundtruth->robot.size();
    counts.groundtruth_cameras = d.groundtruth->cameras.size();
  }

  // Last: a dataset.yaml only ever describes files that are already complete.
  WriteFileAtomically(dir / dataset_files::kDatasetYaml, dataset_parts::DatasetYamlText(d, counts));
}

}  // namespace camnet
