// g2o pose-graph writer. 17 significant digits (max_digits10) make write -> read exact, so a
// graph exported after optimization is the optimizer's result, not a rounded copy.

#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <variant>

#include "camnet/io/g2o.h"

#include "camnet/io/atomic_file.h"

namespace camnet {
namespace {

template <int N>
void WriteUpperTriangle(const Eigen::Matrix<double, N, N>& m, std::ostream& out) {
  for (int r = 0; r < N; ++r)
    for (int c = r; c < N; ++c) out << ' ' << m(r, c);
}

void WriteQuaternion(const Mat3& R, std::ostream& out) {
  const Eigen::Quaterniond q(R);
  out << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w();
}

void WriteFixed(const std::set<int>& fixed, std::ostream& out) {
  if (fixed.empty()) return;
  out << "FIX";
  for (int id : fixed) out << ' ' << id;
  out << '\n';
}

template <typename Graph>
void WriteFile(const Graph& graph, const std::filesystem::path& path) {
  std::ostringstream out;
  WriteG2o(graph, out);
  WriteFileAtomically(path, out.str());
}

}  // namespace

void WriteG2o(const PoseGraph2d& graph, std::ostream& out) {
  out.precision(std::numeric_limits<double>::max_digits10);
  for (const auto& [id, p] : graph.poses) {
    out << "VERTEX_SE2 " << id << ' ' << p.x << ' ' << p.y << ' ' << p.theta << '\n';
  }
  WriteFixed(graph.fixed, out);
  for (const PoseGraph2dEdge& e : graph.edges) {
    out << "EDGE_SE2 " << e.from << ' ' << e.to << ' ' << e.T_from_to.x << ' ' << e.T_from_to.y
        << ' ' << e.T_from_to.theta;
    WriteUpperTriangle<3>(e.information, out);
    out << '\n';
  }
}

void WriteG2o(const PoseGraph3d& graph, std::ostream& out) {
  out.precision(std::numeric_limits<double>::max_digits10);
  for (const auto& [id, T] : graph.poses) {
    const Vec3& t = T.translation();
    out << "VERTEX_SE3:QUAT " << id << ' ' << t.x() << ' ' << t.y() << ' ' << t.z();
    WriteQuaternion(T.linear(), out);
    out << '\n';
  }
  WriteFixed(graph.fixed, out);
  for (const PoseGraph3dEdge& e : graph.edges) {
    const Vec3& t = e.T_from_to.translation();
    out << "EDGE_SE3:QUAT " << e.from << ' ' << e.to << ' ' << t.x() << ' ' << t.y() << ' '
        << t.z();
    WriteQuaternion(e.T_from_to.linear(), out);
    WriteUpperTriangle<6>(e.information, out);
    out << '\n';
  }
}

void WriteG2o(const PoseGraph2d& graph, const std::filesystem::path& path) {
  WriteFile(graph, path);
}

void WriteG2o(const PoseGraph3d& graph, const std::filesystem::path& path) {
  WriteFile(graph, path);
}

void WriteG2o(const PoseGraph& graph, const std::filesystem::path& path) {
  std::visit([&path](const auto& g) { WriteG2o(g, path); }, graph);
}

}  // namespace camnet
