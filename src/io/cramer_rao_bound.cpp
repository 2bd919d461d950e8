// crlb.yaml and crlb.json (camnet/io/cramer_rao_bound.h).

#include "camnet/io/cramer_rao_bound.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "camnet/io/atomic_file.h"
#include "camnet/io/csv_format.h"
#include "camnet/io/results.h"

namespace camnet {
namespace {

constexpr const char* kIntrinsicsNames[kNumIntrinsics] = {"fx", "fy", "cx", "cy", "k1",
                                                          "k2", "p1", "p2", "k3"};

template <typename Matrix>
std::string YamlRows(const Matrix& m, const std::string& indent) {
  std::string s;
  for (int r = 0; r < m.rows(); ++r) {
    s += indent + "- [";
    for (int c = 0; c < m.cols(); ++c) s += (c ? ", " : "") + FormatDouble(m(r, c));
    s += "]\n";
  }
  return s;
}

template <typename Matrix>
nlohmann::ordered_json JsonRows(const Matrix& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int r = 0; r < m.rows(); ++r) {
    std::vector<double> row;
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

// sqrt of the diagonal of a block, as a row.
template <typename Matrix>
std::vector<double> StdDevs(const Matrix& m) {
  std::vector<double> s;
  for (int i = 0; i < m.rows(); ++i) s.push_back(std::sqrt(std::max(0.0, m(i, i))));
  return s;
}

std::string YamlList(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + FormatDouble(v[i]);
  return s + "]";
}

std::string Yaml(const CramerRaoBound& b) {
  std::string y =
      "# camnet Cramer-Rao bound: the inverse of the Fisher information of the whole smoother\n"
      "# problem (every corner, every odometry step, the intrinsics; the first pose fixes the\n"
      "# world frame) at the ground truth. No unbiased estimator of these data does better.\n"
      "# Camera pose bounds are 6x6 in the box-plus tangent (dt, dphi), order x y z rx ry rz\n"
      "# (m, rad), and in the floor chart at the true pose; intrinsics 9x9 in fx fy cx cy k1 k2\n"
      "# p1 p2 k3 order (zero rows for entries held fixed). docs/accuracy.md.\n";
  y += "format: camnet-crlb\nversion: 1\n";
  y += "dataset: \"" + b.dataset_name + "\"\n";
  y += std::string("covariance_convention: \"") + kCovarianceConvention + "\"\n";
  y += "pixel_sigma_px: " + FormatDouble(b.pixel_sigma_px) + "\n";
  y += "corner_residual_rms_at_truth_px: " + FormatDouble(b.corner_residual_rms_px) + "\n";
  y += "num_corner_residuals: " + FormatInt(b.num_corner_residuals) + "\n";
  y += "num_odometry_residuals: " + FormatInt(b.num_odometry_residuals) + "\n";
  y += "num_pose_residuals: " + FormatInt(b.num_pose_residuals) + "\n";
  y += "num_variables: " + FormatInt(b.num_variables) + "\n";
  y += "cameras:\n";
  for (const CameraBound& c : b.cameras) {
    y += "  - cam: " + FormatInt(c.cam) + "\n";
    y += "    position_std_m: " + YamlList(StdDevs(c.pose.topLeftCorner<3, 3>())) + "\n";
    y += "    orientation_std_rad: " + YamlList(StdDevs(c.pose.bottomRightCorner<3, 3>())) + "\n";
    y += "    pose_covariance:\n" + YamlRows(c.pose, "      ");
    y += "    pose_covariance_floor_chart:\n" + YamlRows(c.pose_floor, "      ");
    if (c.has_position_aligned) {
      y += "    position_aligned_std_m: " + YamlList(StdDevs(c.position_aligned)) + "\n";
      y += "    position_aligned_covariance:\n" + YamlRows(c.position_aligned, "      ");
    }
    std::string names = "[";
    for (int k = 0; k < kNumIntrinsics; ++k) {
      if (c.intrinsics_estimated[k])
        names += std::string(names.size() > 1 ? ", " : "") + kIntrinsicsNames[k];
    }
    y += "    intrinsics_estimated: " + names + "]\n";
    y += "    intrinsics_std: " + YamlList(StdDevs(c.intrinsics)) + "\n";
    y += "    intrinsics_covariance:\n" + YamlRows(c.intrinsics, "      ");
  }
  return y;
}

nlohmann::ordered_json Json(const CramerRaoBound& b) {
  nlohmann::ordered_json j;
  j["format"] = "camnet-crlb";
  j["version"] = 1;
  j["dataset"] = b.dataset_name;
  j["covariance_convention"] = kCovarianceConvention;
  j["pixel_sigma_px"] = b.pixel_sigma_px;
  j["corner_residual_rms_at_truth_px"] = b.corner_residual_rms_px;
  j["num_corner_residuals"] = b.num_corner_residuals;
  j["num_odometry_residuals"] = b.num_odometry_residuals;
  j["num_pose_residuals"] = b.num_pose_residuals;
  j["num_variables"] = b.num_variables;
  j["seconds"] = b.seconds;
  nlohmann::ordered_json cameras = nlohmann::ordered_json::array();
  for (const CameraBound& c : b.cameras) {
    nlohmann::ordered_json cj;
    cj["cam"] = c.cam;
    cj["position_std_m"] = StdDevs(c.pose.topLeftCorner<3, 3>());
    cj["orientation_std_rad"] = StdDevs(c.pose.bottomRightCorner<3, 3>());
    cj["pose_covariance"] = JsonRows(c.pose);
    cj["pose_covariance_floor_chart"] = JsonRows(c.pose_floor);
    if (c.has_position_aligned) {
      cj["position_aligned_std_m"] = StdDevs(c.position_aligned);
      cj["position_aligned_covariance"] = JsonRows(c.position_aligned);
    }
    std::vector<std::string> names;
    for (int k = 0; k < kNumIntrinsics; ++k) {
      if (c.intrinsics_estimated[k]) names.push_back(kIntrinsicsNames[k]);
    }
    cj["intrinsics_estimated"] = names;
    cj["intrinsics_std"] = StdDevs(c.intrinsics);
    cj["intrinsics_covariance"] = JsonRows(c.intrinsics);
    cameras.push_back(cj);
  }
  j["cameras"] = cameras;
  nlohmann::ordered_json trajectory = nlohmann::ordered_json::array();
  for (const RobotPoseBound& r : b.trajectory) {
    trajectory.push_back({{"t_ns", r.t_ns},
                          {"pose", {r.pose.x, r.pose.y, r.pose.theta}},
                          {"std", StdDevs(r.covariance)},
                          {"covariance", JsonRows(r.covariance)}});
  }
  j["trajectory"] = trajectory;
  return j;
}

}  // namespace

const CameraBound* CramerRaoBound::FindCamera(int cam) const {
  for (const CameraBound& c : cameras) {
    if (c.cam == cam) return &c;
  }
  return nullptr;
}

void WriteCramerRaoBound(const std::filesystem::path& dir, const CramerRaoBound& bound) {
  std::filesystem::create_directories(dir);
  WriteFileAtomically(dir / "crlb.yaml", Yaml(bound));
  WriteFileAtomically(dir / "crlb.json", Json(bound).dump(1) + "\n");
}

}  // namespace camnet
