// groundtruth/: the robot's true trajectory (exact CSV plus a TUM copy for
// evo) and every camera's true pose and intrinsics (Kalibr-like YAML).

#include <cmath>
#include <string>

#include "camnet/config/config_node.h"
#include "camnet/io/csv_format.h"
#include "camnet/io/csv_reader.h"
#include "io/dataset_files.h"
#include "io/dataset_parts.h"

namespace camnet::dataset_parts {
namespace {

constexpr double kRotationTolerance = 1e-9;

void CheckTimeOrder(const CsvReader& csv, const std::vector<StampedPose2>& poses,
                    std::int64_t t_ns) {
  if (!poses.empty() && t_ns <= poses.back().t_ns) {
    csv.Fail("t_ns " + std::to_string(t_ns) + " is not after the previous row's " +
             std::to_string(poses.back().t_ns));
  }
}

}  // namespace

std::string RobotCsvText(const std::vector<StampedPose2>& poses) {
  std::string text = std::string(dataset_files::kRobotCsvHeader) + "\n";
  for (const StampedPose2& p : poses) {
    text += FormatInt(p.t_ns) + "," + FormatDouble(p.pose.x) + "," + FormatDouble(p.pose.y) + "," +
            FormatDouble(p.pose.theta) + "\n";
  }
  return text;
}

std::string RobotTumText(const std::vector<StampedPose2>& poses) {
  std::string text = std::string(dataset_files::kRobotTumHeader) + "\n";
  for (const StampedPose2& p : poses) {
    const double qz = std::sin(p.pose.theta / 2);
    const double qw = std::cos(p.pose.theta / 2);
    text += FormatSecondsFromNs(p.t_ns) + " " + FormatDouble(p.pose.x) + " " +
            FormatDouble(p.pose.y) + " 0 0 0 " + FormatDouble(qz) + " " + FormatDouble(qw) + "\n";
  }
  return text;
}

std::vector<StampedPose2> ReadRobotCsv(const std::filesystem::path& file) {
  CsvReader csv(file, dataset_files::kRobotCsvHeader);
  std::vector<StampedPose2> poses;
  while (csv.Next()) {
    csv.ExpectFields(4);
    StampedPose2 p;
    p.t_ns = csv.Int64(0, "t_ns");
    p.pose = Pose2{csv.Double(1, "x"), csv.Double(2, "y"), csv.Double(3, "theta")};
    if (p.pose.theta != WrapAngle(p.pose.theta)) csv.Fail("theta must lie in (-pi, pi]");
    CheckTimeOrder(csv, poses, p.t_ns);
    poses.push_back(p);
  }
  return poses;
}

std::vector<StampedPose2> ReadRobotTum(const std::filesystem::path& file) {
  CsvReader csv(file, dataset_files::kRobotTumHeader, ' ');
  std::vector<StampedPose2> poses;
  while (csv.Next()) {
    csv.ExpectFields(8);
    StampedPose2 p;
    std::int64_t t_ns = 0;
    if (!ParseSecondsToNs(csv.String(0, "t"), &t_ns)) {
      csv.Fail("field 1 (t): expected seconds with at most 9 decimals, got '" + csv.String(0, "t") +
               "'");
    }
    p.t_ns = t_ns;
    const double z = csv.Double(3, "z");
    const double qx = csv.Double(4, "qx");
    const double qy = csv.Double(5, "qy");
    const double qz = csv.Double(6, "qz");
    const double qw = csv.Double(7, "qw");
    const double norm = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
    if (std::abs(norm - 1.0) > 1e-6) csv.Fail("quaternion is not unit length");
    if (std::abs(z) > 1e-9 || std::abs(qx) > 1e-9 || std::abs(qy) > 1e-9) {
      csv.Fail("not a planar pose (z, qx, qy must be 0)");
    }
    p.pose = Pose2{csv.Double(1, "x"), csv.Double(2, "y"), WrapAngle(2.0 * std::atan2(qz, qw))};
    CheckTimeOrder(csv, poses, p.t_ns);
    poses.push_back(p);
  }
  return poses;
}

std::string CamerasYamlText(const std::vector<CameraTruth>& cameras) {
  std::string y =
      "# Ground truth of every camera (camnet dataset v1). T_world_cam maps camera\n"
      "# coordinates (OpenCV: x right, y down, z forward) to world coordinates, 4x4 row-major.\n"
      "# intrinsics: [fx, fy, cx, cy] px; distortion_coeffs: [k1, k2, p1, p2, k3] (OpenCV).\n"
      "cameras:\n";
  for (const CameraTruth& c : cameras) {
    y += "  - cam: " + FormatInt(c.cam) + "\n";
    y += "    T_world_cam:\n";
    const Eigen::Matrix4d T = c.T_world_cam.matrix();
    for (int r = 0; r < 4; ++r) {
      y += "      - " + YamlNumbers({T(r, 0), T(r, 1), T(r, 2), T(r, 3)}) + "\n";
    }
    y +=
        "    resolution: [" + FormatInt(c.camera.width) + ", " + FormatInt(c.camera.height) + "]\n";
    y += "    camera_model: pinhole\n";
    y += "    intrinsics: " +
         YamlNumbers({c.camera.fx(), c.camera.fy(), c.camera.cx(), c.camera.cy()}) + "\n";
    y += "    distortion_model: radtan\n";
    const DistortionVector d = c.camera.Distortion();
    y += "    distortion_coeffs: " + YamlNumbers({d[0], d[1], d[2], d[3], d[4]}) + "\n";
  }
  return y;
}

std::vector<CameraTruth> ReadCamerasYaml(const std::filesystem::path& file) {
  const ConfigNode root = ConfigNode::LoadFile(file);
  root.ExpectMap();
  root.ExpectKeys({"cameras"});
  const ConfigNode list = root["cameras"];
  list.Check(list.IsSequence(), "expected a sequence of cameras");
  std::vector<CameraTruth> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode node = list.at(i);
    node.ExpectMap();
    node.ExpectKeys({"cam", "T_world_cam", "resolution", "camera_model", "intrinsics",
                     "distortion_model", "distortion_coeffs"});
    CameraTruth c;
    c.cam = node.Get<int>("cam");
    node["cam"].Check(out.empty() || c.cam > out.back().cam, "cam ids must be ascending");
    const ConfigNode rows = node["T_world_cam"];
    rows.Check(rows.IsSequence() && rows.size() == 4, "expected 4 rows of 4 numbers");
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r) {
      const ConfigNode row = rows.at(r);
      row.Check(row.IsSequence() && row.size() == 4, "expected 4 numbers");
      for (int k = 0; k < 4; ++k) T(r, k) = row.at(k).As<double>();
    }
    rows.Check(T(3, 0) == 0 && T(3, 1) == 0 && T(3, 2) == 0 && T(3, 3) == 1,
               "last row must be [0, 0, 0, 1]");
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    rows.Check((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < kRotationTolerance &&
                   R.determinant() > 0,
               "the rotation block is not a rotation");
    c.T_world_cam.matrix() = T;
    node["camera_model"].Check(node.Get<std::string>("camera_model") == "pinhole",
                               "only camera_model 'pinhole' is supported");
    node["distortion_model"].Check(node.Get<std::string>("distortion_model") == "radtan",
                                   "only distortion_model 'radtan' is supported");
    const ConfigNode res = node["resolution"];
    const auto wh = res.As<std::vector<int>>();
    res.Check(wh.size() == 2, "expected [width, height]");
    const auto k = node.GetNumbers("intrinsics", 4);
    const auto dist = node.GetNumbers("distortion_coeffs", 5);
    c.camera.width = wh[0];
    c.camera.height = wh[1];
    c.camera.params << k[0], k[1], k[2], k[3], dist[0], dist[1], dist[2], dist[3], dist[4];
    try {
      c.camera.Validate();
    } catch (const std::invalid_argument& e) {
      node.Fail(e.what());
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace camnet::dataset_parts

namespace camnet {

const CameraTruth* GroundTruth::FindCamera(int cam) const {
  for (const CameraTruth& c : cameras) {
    if (c.cam == cam) return &c;
  }
  return nullptr;
}

}  // namespace camnet
