// dataset.yaml: what the folder holds, written by hand (not an emitter) so
// the bytes are fixed by the data alone and the file carries comments.

#include <set>
#include <string>

#include "camnet/config/config_node.h"
#include "camnet/io/csv_format.h"
#include "io/dataset_files.h"
#include "io/dataset_parts.h"

namespace camnet::dataset_parts {

std::string YamlNumbers(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ", ";
    out += FormatDouble(values[i]);
  }
  return out + "]";
}

namespace {

// A YAML double-quoted scalar (names may hold ':' or '#').
std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
}

std::size_t Count(const ConfigNode& node, const std::string& key) {
  const auto value = node[key].As<std::int64_t>();
  node[key].Check(value >= 0, "must be >= 0");
  return static_cast<std::size_t>(value);
}

}  // namespace

std::string DatasetYamlText(const Dataset& d, const Counts& counts) {
  std::string y;
  y += "# camnet dataset, format version " + FormatInt(d.version) +
       " (see include/camnet/io/dataset.h).\n";
  y += "version: " + FormatInt(d.version) + "\n";
  y += "name: " + Quoted(d.name) + "\n";
  y += std::string("target: ") + dataset_files::kTargetYaml + "\n";
  y += "# Robot pose (x m, y m, theta rad) at the first odometry time; fixes the world frame.\n";
  y += "initial_pose: " + YamlNumbers({d.initial_pose.x, d.initial_pose.y, d.initial_pose.theta}) +
       "\n";
  y += "# Odometry noise the data was made with: variances per metre / per radian.\n";
  y += "odometry_noise: {k_d: " + FormatDouble(d.odometry_noise.k_d) +
       ", k_r: " + FormatDouble(d.odometry_noise.k_r) +
       ", k_drift: " + FormatDouble(d.odometry_noise.k_drift) + "}\n";
  y += "pixel_sigma: " + FormatDouble(d.pixel_sigma) + "  # corner noise of the detections, px\n";
  y += "# Row counts of every file, so a truncated file is an error.\n";
  y += "contents:\n";
  y +=
      "  odometry_records: " + FormatInt(static_cast<std::int64_t>(counts.odometry_records)) + "\n";
  y += "  cameras:\n";
  for (int cam : d.cameras) {
    const auto it = counts.images.find(cam);
    const std::size_t n = it == counts.images.end() ? 0 : it->second;
    y += "    - {id: " + FormatInt(cam) + ", images: " + FormatInt(static_cast<std::int64_t>(n)) +
         "}\n";
  }
  if (counts.detection_rows) {
    y += "  detection_rows: " + FormatInt(static_cast<std::int64_t>(*counts.detection_rows)) + "\n";
  }
  if (counts.groundtruth_poses) {
    y += "  groundtruth: {robot_poses: " +
         FormatInt(static_cast<std::int64_t>(*counts.groundtruth_poses)) + ", cameras: " +
         FormatInt(static_cast<std::int64_t>(counts.groundtruth_cameras.value_or(0))) + "}\n";
  }
  y += "# Local calibration manoeuvres: each camera's images inside its segment are its\n";
  y += "# calibration set.\n";
  if (d.calibration.empty()) {
    y += "calibration: []\n";
  } else {
    y += "calibration:\n";
    for (const CalibrationSegment& c : d.calibration) {
      y += "  - {cam: " + FormatInt(c.cam) + ", manoeuvre: " + Quoted(c.manoeuvre) +
           ", t_begin_ns: " + FormatInt(c.t_begin_ns) + ", t_end_ns: " + FormatInt(c.t_end_ns) +
           "}\n";
    }
  }
  return y;
}

void ReadDatasetYaml(const std::filesystem::path& file, Dataset* d, Counts* counts) {
  const ConfigNode root = ConfigNode::LoadFile(file);
  root.ExpectMap();
  // The version decides how the rest reads, so check it before anything else.
  const ConfigNode version = root["version"];
  d->version = version.As<int>();
  version.Check(d->version == kDatasetFormatVersion,
                "unsupported dataset format version " + std::to_string(d->version) +
                    " (this camnet reads version " + std::to_string(kDatasetFormatVersion) + ")");
  root.ExpectKeys({"version", "name", "target", "initial_pose", "odometry_noise", "pixel_sigma",
                   "contents", "calibration"});
  d->name = root.Get<std::string>("name");
  const ConfigNode target = root["target"];
  target.Check(target.As<std::string>() == dataset_files::kTargetYaml,
               std::string("target must be '") + dataset_files::kTargetYaml + "'");
  const auto pose = root.GetNumbers("initial_pose", 3);
  d->initial_pose = Pose2{pose[0], pose[1], pose[2]};
  root["initial_pose"].Check(d->initial_pose.theta == WrapAngle(d->initial_pose.theta),
                             "theta must lie in (-pi, pi]");

  const ConfigNode noise = root["odometry_noise"];
  noise.ExpectMap();
  noise.ExpectKeys({"k_d", "k_r", "k_drift"});
  d->odometry_noise = OdometryNoise{noise.Get<double>("k_d"), noise.Get<double>("k_r"),
                                    noise.Get<double>("k_drift")};
  try {
    d->odometry_noise.Validate();
  } catch (const std::invalid_argument& e) {
    noise.Fail(e.what());
  }
  const ConfigNode sigma = root["pixel_sigma"];
  d->pixel_sigma = sigma.As<double>();
  sigma.Check(d->pixel_sigma >= 0.0, "must be >= 0");

  const ConfigNode contents = root["contents"];
  contents.ExpectMap();
  contents.ExpectKeys({"odometry_records", "cameras", "detection_rows", "groundtruth"});
  counts->odometry_records = Count(contents, "odometry_records");
  const ConfigNode cameras = contents["cameras"];
  cameras.Check(cameras.IsSequence(), "expected a sequence of {id, images}");
  d->cameras.clear();
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const ConfigNode cam = cameras.at(i);
    cam.ExpectMap();
    cam.ExpectKeys({"id", "images"});
    const int id = cam.Get<int>("id");
    cam["id"].Check(id >= 0, "camera id must be >= 0");
    cam["id"].Check(d->cameras.empty() || id > d->cameras.back(),
                    "camera ids must be unique and ascending");
    d->cameras.push_back(id);
    counts->images[id] = Count(cam, "images");
  }
  counts->detection_rows.reset();
  if (contents.Has("detection_rows")) counts->detection_rows = Count(contents, "detection_rows");
  counts->groundtruth_poses.reset();
  counts->groundtruth_cameras.reset();
  if (const auto gt = contents.Optional("groundtruth")) {
    gt->ExpectMap();
    gt->ExpectKeys({"robot_poses", "cameras"});
    counts->groundtruth_poses = Count(*gt, "robot_poses");
    counts->groundtruth_cameras = Count(*gt, "cameras");
  }

  d->calibration.clear();
  const ConfigNode calibration = root["calibration"];
  calibration.Check(calibration.IsSequence(), "expected a sequence of segments");
  const std::set<int> known(d->cameras.begin(), d->cameras.end());
  for (std::size_t i = 0; i < calibration.size(); ++i) {
    const ConfigNode seg = calibration.at(i);
    seg.ExpectMap();
    seg.ExpectKeys({"cam", "manoeuvre", "t_begin_ns", "t_end_ns"});
    CalibrationSegment c;
    c.cam = seg.Get<int>("cam");
    seg["cam"].Check(known.count(c.cam) != 0,
                     "camera " + std::to_string(c.cam) + " is not listed in contents.cameras");
    c.manoeuvre = seg.Get<std::string>("manoeuvre");
    c.t_begin_ns = seg.Get<std::int64_t>("t_begin_ns");
    c.t_end_ns = seg.Get<std::int64_t>("t_end_ns");
    seg.Check(c.t_end_ns >= c.t_begin_ns, "t_end_ns is before t_begin_ns");
    seg.Check(d->calibration.empty() || c.t_begin_ns >= d->calibration.back().t_begin_ns,
              "segments must be time-ordered");
    d->calibration.push_back(c);
  }
}

}  // namespace camnet::dataset_parts
