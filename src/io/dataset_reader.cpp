#include <algorithm>
#include <set>
#include <string>

#include "camnet/config/config_node.h"
#include "camnet/io/contained_path.h"
#include "camnet/io/csv_reader.h"
#include "camnet/io/dataset.h"
#include "camnet/io/dataset_identity.h"
#include "camnet/io/dataset_layout.h"
#include "camnet/target/target_config.h"
#include "io/dataset_files.h"
#include "io/dataset_parts.h"

namespace camnet {
namespace {

namespace fs = std::filesystem;

void CheckRowCount(const CsvReader& csv, std::size_t expected) {
  if (csv.rows() != expected) {
    ThrowFileError(csv.file(), csv.line(),
                   (csv.rows() < expected ? "truncated: " : "too many rows: ") +
                       std::string("dataset.yaml lists ") + std::to_string(expected) +
                       " rows, the file has " + std::to_string(csv.rows()));
  }
}

std::vector<OdometryRecord> ReadOdometry(const fs::path& file, std::size_t expected_rows) {
  CsvReader csv(file, dataset_files::kOdometryHeader);
  std::vector<OdometryRecord> out;
  // The count comes from dataset.yaml: reserve no more than a file could plausibly hold, so a
  // wrong count is the row-count error below, not a huge allocation.
  out.reserve(std::min<std::size_t>(expected_rows, std::size_t{1} << 20));
  while (csv.Next()) {
    csv.ExpectFields(4);
    OdometryRecord r;
    r.t_ns = csv.Int64(0, "t_ns");
    r.increment = Pose2{csv.Double(1, "dx"), csv.Double(2, "dy"), csv.Double(3, "dtheta")};
    if (r.increment.theta != WrapAngle(r.increment.theta)) {
      csv.Fail("dtheta must lie in (-pi, pi]");
    }
    if (!out.empty() && r.t_ns <= out.back().t_ns) {
      csv.Fail("t_ns " + std::to_string(r.t_ns) + " is not after the previous row's " +
               std::to_string(out.back().t_ns));
    }
    out.push_back(r);
  }
  CheckRowCount(csv, expected_rows);
  return out;
}

std::vector<ImageRecord> ReadImages(const fs::path& cam_dir, std::size_t expected_rows) {
  CsvReader csv(cam_dir / "data.csv", dataset_files::kImagesHeader);
  std::vector<ImageRecord> out;
  while (csv.Next()) {
    csv.ExpectFields(2);
    ImageRecord r;
    r.t_ns = csv.Int64(0, "timestamp");
    r.file = csv.String(1, "filename");
    if (const std::string problem = ContainedPathProblem(r.file); !problem.empty()) {
      csv.Fail("filename '" + r.file + "': " + problem);
    }
    if (!out.empty() && r.t_ns <= out.back().t_ns) {
      csv.Fail("timestamp " + std::to_string(r.t_ns) + " is not after the previous row's");
    }
    if (!fs::is_regular_file(cam_dir / "data" / r.file)) {
      csv.Fail("image '" + (cam_dir / "data" / r.file).string() + "' does not exist");
    }
    out.push_back(r);
  }
  CheckRowCount(csv, expected_rows);
  return out;
}

// Checks the detections against the rest of the dataset; rows are contiguous
// per image and tag, so the line of an observation follows from the counts.
void CheckDetections(const fs::path& file, const std::vector<ImageObservation>& detections,
                     std::size_t expected_rows, const std::set<int>& cams,
                     const TargetModel& target) {
  std::size_t line = 2;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const ImageObservation& o = detections[i];
    if (cams.count(o.cam) == 0) {
      ThrowFileError(file, line, "camera " + std::to_string(o.cam) + " is not in dataset.yaml");
    }
    if (i > 0 && o.t_ns < detections[i - 1].t_ns) {
      ThrowFileError(file, line, "t_ns goes backwards");
    }
    for (const TagObservation& tag : o.tags) {
      if (target.FindTag(tag.tag_id) == nullptr) {
        ThrowFileError(file, line, "tag " + std::to_string(tag.tag_id) + " is not on the target");
      }
      line += 4;
    }
  }
  const std::size_t rows = line - 2;
  if (rows != expected_rows) {
    ThrowFileError(file, line - 1,
                   (rows < expected_rows ? "truncated: " : "too many rows: ") +
                       std::string("dataset.yaml lists ") + std::to_string(expected_rows) +
                       " rows, the file has " + std::to_string(rows));
  }
}

void CheckCount(const fs::path& file, std::size_t actual, std::size_t expected,
                const std::string& what) {
  if (actual != expected) {
    ThrowFileError(file, 0,
                   (actual < expected ? "truncated: " : "too many entries: ") +
                       std::string("dataset.yaml lists ") + std::to_string(expected) + " " + what +
                       ", the file has " + std::to_string(actual));
  }
}

}  // namespace

Dataset ReadDataset(const fs::path& dir) {
  if (!fs::is_directory(dir)) ThrowFileError(dir, 0, "not a dataset folder");
  Dataset d;
  dataset_parts::Counts counts;
  dataset_parts::ReadDatasetYaml(dir / dataset_files::kDatasetYaml, &d, &counts);

  d.target_config = dir / dataset_files::kTargetYaml;
  const TargetModel target = LoadTarget(d.target_config);
  const std::set<int> cams(d.cameras.begin(), d.cameras.end());

  d.odometry = ReadOdometry(dir / dataset_files::kOdometryCsv, counts.odometry_records);

  for (int cam : d.cameras) {
    std::vector<ImageRecord> records = ReadImages(dir / CameraFolderName(cam), counts.images[cam]);
    if (!records.empty()) d.images[cam] = std::move(records);
  }

  if (counts.groundtruth_poses) {
    const fs::path gt = dir / dataset_files::kGroundTruthDir;
    GroundTruth truth;
    // The CSV is exact; TUM alone (a dataset from elsewhere) loses at most an ulp of theta.
    const fs::path robot_csv = gt / dataset_files::kRobotCsv;
    const fs::path robot_file = fs::exists(robot_csv) ? robot_csv : gt / dataset_files::kRobotTum;
    truth.robot = robot_file == robot_csv ? dataset_parts::ReadRobotCsv(robot_file)
                                          : dataset_parts::ReadRobotTum(robot_file);
    CheckCount(robot_file, truth.robot.size(), *counts.groundtruth_poses, "robot poses");
    const fs::path cameras_yaml = gt / dataset_files::kCamerasYaml;
    truth.cameras = dataset_parts::ReadCamerasYaml(cameras_yaml);
    CheckCount(cameras_yaml, truth.cameras.size(), counts.groundtruth_cameras.value_or(0),
               "cameras");
    for (const CameraTruth& c : truth.cameras) {
      if (cams.count(c.cam) == 0) {
        ThrowFileError(cameras_yaml, 0,
                       "camera " + std::to_string(c.cam) + " is not in dataset.yaml");
      }
    }
    d.groundtruth = std::move(truth);
  }
  // After the ground truth: a detected corner must lie inside its camera's image, whose size
  // the images or the ground truth tell.
  const fs::path detections = dir / dataset_files::kDetectionsCsv;
  if (counts.detection_rows) {
    d.detections = ReadDetectionsCsv(detections, KnownImageSizes(d, dir));
    CheckDetections(detections, *d.detections, *counts.detection_rows, cams, target);
  } else if (fs::exists(detections)) {
    ThrowFileError(detections, 0, "present, but dataset.yaml's contents has no detection_rows");
  }
  d.id = DatasetIdentity(dir, d.cameras);
  return d;
}

}  // namespace camnet
