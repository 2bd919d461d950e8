// cameras.yaml / dead_reckoning_cameras.yaml of a results folder (camnet/io/results.h).

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

#include "camnet/config/config_node.h"
#include "camnet/io/atomic_file.h"
#include "camnet/io/contained_path.h"
#include "camnet/io/csv_format.h"
#include "camnet/io/dataset_layout.h"
#include "camnet/io/results.h"
#include "io/dataset_files.h"
#include "io/results_checks.h"

namespace camnet {
namespace {

constexpr const char* kMapFormat = "camnet-map";
constexpr double kMapRotationTolerance = 1e-9;

std::string Row(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + FormatDouble(v[i]);
  return s + "]";
}

template <int N>
std::string MatrixRows(const Eigen::Matrix<double, N, N>& m, const std::string& indent) {
  std::string s;
  for (int r = 0; r < N; ++r) {
    double row[N];
    for (int c = 0; c < N; ++c) row[c] = m(r, c);
    s += indent + "- " + Row(row, N) + "\n";
  }
  return s;
}

template <int N>
Eigen::Matrix<double, N, N> ReadSquareMatrix(const ConfigNode& node) {
  node.Check(node.IsSequence() && node.size() == N,
             "expected " + std::to_string(N) + " rows of " + std::to_string(N) + " numbers");
  Eigen::Matrix<double, N, N> m;
  for (int r = 0; r < N; ++r) {
    const ConfigNode row = node.at(r);
    row.Check(row.IsSequence() && row.size() == N,
              "expected a row of " + std::to_string(N) + " numbers");
    for (int c = 0; c < N; ++c) m(r, c) = row.at(c).As<double>();
  }
  node.Check(m.allFinite(), "matrix has a non-finite entry");
  return m;
}

template <int N>
Eigen::Matrix<double, N, N> ReadCovariance(const ConfigNode& node) {
  const Eigen::Matrix<double, N, N> C = ReadSquareMatrix<N>(node);
  const std::string problem = results_checks::CovarianceProblem(C);
  if (!problem.empty()) node.Fail(problem);
  return C;
}

}  // namespace

void WriteMapYaml(const std::filesystem::path& path, const MapEstimate& map,
                  const std::string& dataset_name, const std::string& intrinsics_dir,
                  const std::string& dataset_id) {
  results_checks::CheckMapEstimate(map, path.string());
  std::string y =
      "# camnet mapping results: the final robot pose and every mapped camera.\n"
      "# T_world_cam maps camera coordinates (OpenCV: x right, y down, z forward) to world\n"
      "# coordinates, 4x4 row-major. Camera covariances are 6x6 in camnet's box-plus tangent\n"
      "# (dt, dphi): T [+] xi = (t + dt, Exp(dphi) R), ordered x y z rx ry rz, dphi a\n"
      "# world-frame rotation vector (rad). The robot covariance is 3x3 in (x, y, theta).\n"
      "# Units: metres, radians, nanoseconds.\n";
  y += std::string("format: ") + kMapFormat + "\n";
  y += "version: " + FormatInt(kResultsFormatVersion) + "\n";
  y += "source: \"" + map.source + "\"\n";
  y += "dataset: \"" + dataset_name + "\"\n";
  if (!dataset_id.empty()) y += "dataset_id: \"" + dataset_id + "\"\n";
  y += std::string("covariance_convention: \"") + kCovarianceConvention + "\"\n";
  const RobotPoseEstimate& r = map.final_robot;
  y += "robot:\n";
  y += "  t_ns: " + FormatInt(r.t_ns) + "\n";
  const double pose[3] = {r.pose.x, r.pose.y, r.pose.theta};
  y += "  pose: " + Row(pose, 3) + "   # x, y, theta\n";
  y += "  covariance:\n" + MatrixRows<3>(r.covariance, "    ");
  y += map.cameras.empty() ? "cameras: []\n" : "cameras:\n";
  for (const CameraPoseEstimate& c : map.cameras) {
    y += "  - cam: " + FormatInt(c.cam) + "\n";
    y += "    t_added_ns: " + FormatInt(c.t_added_ns) + "\n";
    y += "    T_world_cam:\n" + MatrixRows<4>(c.T_world_cam.matrix(), "      ");
    y += "    covariance:\n" + MatrixRows<6>(c.covariance, "      ");
    y += "    num_accepted: " + FormatInt(c.num_accepted) + "\n";
    y += "    num_rejected: " + FormatInt(c.num_rejected) + "\n";
    if (c.intrinsics) {
      const std::filesystem::path file =
          std::filesystem::path(intrinsics_dir) / (CameraFolderName(c.cam) + ".yaml");
      y += "    intrinsics: \"" + file.generic_string() + "\"\n";
    }
  }
  std::filesystem::create_directories(path.parent_path().empty() ? "." : path.parent_path());
  for (const CameraPoseEstimate& c : map.cameras) {
    if (!c.intrinsics) continue;
    const std::filesystem::path dir = path.parent_path() / intrinsics_dir;
    std::filesystem::create_directories(dir);
    WriteCameraYaml(dir / (CameraFolderName(c.cam) + ".yaml"), *c.intrinsics);
  }
  WriteFileAtomically(path, y);
}

MapEstimate ReadMapYaml(const std::filesystem::path& path, std::string* dataset_name,
                        std::string* dataset_id) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  root.ExpectMap();
  root.ExpectKeys({"format", "version", "source", "dataset", "dataset_id", "covariance_convention",
                   "robot", "cameras"});
  root["format"].Check(root.Get<std::string>("format") == kMapFormat,
                       std::string("expected format '") + kMapFormat + "'");
  const int version = root.Get<int>("version");
  root["version"].Check(version == kResultsFormatVersion,
                        "unsupported version " + std::to_string(version) + " (this camnet reads " +
                            std::to_string(kResultsFormatVersion) + ")");
  root["covariance_convention"].Check(
      root.Get<std::string>("covariance_convention") == kCovarianceConvention,
      std::string("covariances must be in the convention '") + kCovarianceConvention + "'");
  MapEstimate map;
  map.source = root.Get<std::string>("source");
  if (dataset_name != nullptr) *dataset_name = root.Get<std::string>("dataset");
  if (dataset_id != nullptr) *dataset_id = root.Get<std::string>("dataset_id", "");

  const ConfigNode robot = root["robot"];
  robot.ExpectMap();
  robot.ExpectKeys({"t_ns", "pose", "covariance"});
  map.final_robot.t_ns = robot.Get<std::int64_t>("t_ns");
  const std::vector<double> pose = robot.GetNumbers("pose", 3);
  robot["pose"].Check(std::isfinite(pose[0]) && std::isfinite(pose[1]) && std::isfinite(pose[2]),
                      "pose must be finite");
  robot["pose"].Check(pose[2] == WrapAngle(pose[2]), "theta must lie in (-pi, pi]");
  map.final_robot.pose = Pose2{pose[0], pose[1], pose[2]};
  map.final_robot.covariance = ReadCovariance<3>(robot["covariance"]);

  const ConfigNode cameras = root["cameras"];
  cameras.Check(cameras.IsSequence(), "expected a sequence of cameras");
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const ConfigNode node = cameras.at(i);
    node.ExpectMap();
    node.ExpectKeys({"cam", "t_added_ns", "T_world_cam", "covariance", "num_accepted",
                     "num_rejected", "intrinsics"});
    CameraPoseEstimate c;
    c.cam = node.Get<int>("cam");
    node["cam"].Check(map.cameras.empty() || c.cam > map.cameras.back().cam,
                      "cam ids must be ascending and unique");
    c.t_added_ns = node.Get<std::int64_t>("t_added_ns");
    const ConfigNode T_node = node["T_world_cam"];
    const Eigen::Matrix4d T = ReadSquareMatrix<4>(T_node);
    T_node.Check(T(3, 0) == 0 && T(3, 1) == 0 && T(3, 2) == 0 && T(3, 3) == 1,
                 "last row must be [0, 0, 0, 1]");
    const Mat3 R = T.topLeftCorner<3, 3>();
    T_node.Check((R.transpose() * R - Mat3::Identity()).norm() < kMapRotationTolerance &&
                     R.determinant() > 0,
                 "the rotation block is not a rotation");
    c.T_world_cam.matrix() = T;
    c.covariance = ReadCovariance<6>(node["covariance"]);
    c.num_accepted = node.Get<int>("num_accepted");
    c.num_rejected = node.Get<int>("num_rejected");
    node["num_accepted"].Check(c.num_accepted >= 0, "must be >= 0");
    node["num_rejected"].Check(c.num_rejected >= 0, "must be >= 0");
    if (const auto file = node.Optional("intrinsics")) {
      const std::filesystem::path rel = file->As<std::string>();
      const std::string problem = ContainedPathProblem(rel);
      file->Check(problem.empty(), "intrinsics: " + problem);
      c.intrinsics = ReadCameraYaml(path.parent_path() / rel);
    }
    map.cameras.push_back(c);
  }
  return map;
}

}  // namespace camnet
