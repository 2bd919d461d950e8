// TUM trajectory files (camnet/io/tum.h).

#include "camnet/io/tum.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "camnet/io/atomic_file.h"
#include "camnet/io/csv_format.h"
#include "camnet/io/csv_reader.h"
#include "io/dataset_files.h"

namespace camnet {
namespace {

constexpr const char* kTumHeader = "# t x y z qx qy qz qw";
constexpr double kUnitTolerance = 1e-6;
constexpr double kPlanarTolerance = 1e-9;

std::vector<std::string> SplitWhitespace(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  std::string field;
  while (in >> field) fields.push_back(field);
  return fields;
}

struct TumRow {
  StampedPose3 pose;
  Eigen::Quaterniond q;
  std::size_t line = 0;
};

std::vector<TumRow> ReadTumRows(const std::filesystem::path& path) {
  const std::string bytes = dataset_files::ReadFileBytes(path);
  if (!bytes.empty() && bytes.back() != '\n') {
    std::size_t lines = 1;
    for (char c : bytes) lines += c == '\n' ? 1 : 0;
    ThrowFileError(path, lines, "missing newline at the end of the file (truncated?)");
  }
  std::vector<TumRow> rows;
  std::istringstream in(bytes);
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line.front() == '#') continue;
    const std::vector<std::string> fields = SplitWhitespace(line);
    if (fields.empty()) ThrowFileError(path, line_no, "empty line");
    if (fields.size() != 8) {
      ThrowFileError(
          path, line_no,
          "expected 8 fields 't x y z qx qy qz qw', got " + std::to_string(fields.size()));
    }
    StampedPose3 p;
    if (!ParseSecondsToNs(fields[0], &p.t_ns)) {
      ThrowFileError(
          path, line_no,
          "field 1 (t): expected seconds with at most 9 decimals, got '" + fields[0] + "'");
    }
    double v[7];
    static const char* kNames[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
    for (int i = 0; i < 7; ++i) {
      if (!ParseDouble(fields[i + 1], &v[i])) {
        ThrowFileError(path, line_no,
                       "field " + std::to_string(i + 2) + " (" + kNames[i] +
                           "): expected a finite number, got '" + fields[i + 1] + "'");
      }
    }
    Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (std::abs(q.norm() - 1.0) > kUnitTolerance) {
      ThrowFileError(path, line_no,
                     "quaternion is not unit length (norm " + std::to_string(q.norm()) + ")");
    }
    q.normalize();
    if (!rows.empty() && p.t_ns <= rows.back().pose.t_ns) {
      ThrowFileError(path, line_no, "time " + fields[0] + " is not after the previous pose's");
    }
    p.T_world_body.linear() = q.toRotationMatrix();
    p.T_world_body.translation() = Vec3(v[0], v[1], v[2]);
    rows.push_back({p, q, line_no});
  }
  return rows;
}

}  // namespace

std::vector<StampedPose3> LiftTrajectory(const std::vector<StampedPose2>& poses) {
  std::vector<StampedPose3> out;
  out.reserve(poses.size());
  for (const StampedPose2& p : poses) out.push_back({p.t_ns, Lift(p.pose)});
  return out;
}

std::string TumText(const std::vector<StampedPose3>& poses) {
  std::string text = std::string(kTumHeader) + "\n";
  for (const StampedPose3& p : poses) {
    if (!p.T_world_body.matrix().allFinite()) {
      throw std::invalid_argument("TumText: pose at t_ns " + std::to_string(p.t_ns) +
                                  " is not finite");
    }
    const Eigen::Quaterniond q(p.T_world_body.linear());
    const Vec3 t = p.T_world_body.translation();
    // Written with qw >= 0 so the same rotation always gives the same bytes.
    const double s = q.w() < 0.0 ? -1.0 : 1.0;
    text += FormatSecondsFromNs(p.t_ns) + " " + FormatDouble(t.x()) + " " + FormatDouble(t.y()) +
            " " + FormatDouble(t.z()) + " " + FormatDouble(s * q.x()) + " " +
            FormatDouble(s * q.y()) + " " + FormatDouble(s * q.z()) + " " +
            FormatDouble(s * q.w()) + "\n";
  }
  return text;
}

void WriteTumTrajectory(const std::filesystem::path& path, const std::vector<StampedPose3>& poses) {
  for (std::size_t i = 1; i < poses.size(); ++i) {
    if (poses[i].t_ns <= poses[i - 1].t_ns) {
      throw std::invalid_argument("WriteTumTrajectory(" + path.string() + "): t_ns " +
                                  std::to_string(poses[i].t_ns) + " does not follow " +
                                  std::to_string(poses[i - 1].t_ns));
    }
  }
  WriteFileAtomically(path, TumText(poses));
}

void WriteTumTrajectory(const std::filesystem::path& path, const std::vector<StampedPose2>& poses) {
  WriteTumTrajectory(path, LiftTrajectory(poses));
}

std::vector<StampedPose3> ReadTumTrajectory(const std::filesystem::path& path) {
  std::vector<StampedPose3> poses;
  for (const TumRow& row : ReadTumRows(path)) poses.push_back(row.pose);
  return poses;
}

std::vector<StampedPose2> ReadTumTrajectory2D(const std::filesystem::path& path) {
  std::vector<StampedPose2> out;
  for (const TumRow& row : ReadTumRows(path)) {
    const bool planar = std::abs(row.pose.T_world_body.translation().z()) <= kPlanarTolerance &&
                        std::abs(row.q.x()) <= kPlanarTolerance &&
                        std::abs(row.q.y()) <= kPlanarTolerance;
    if (!planar) {
      ThrowFileError(path, row.line,
                     "not a planar pose (z, qx, qy must be 0 for a robot trajectory)");
    }
    out.push_back({row.pose.t_ns, ProjectToPose2(row.pose.T_world_body)});
  }
  return out;
}

}  // namespace camnet
