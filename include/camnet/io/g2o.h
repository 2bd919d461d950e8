#pragma once
// Pose graphs in g2o's text format, the lingua franca of the pose-graph SLAM benchmarks
// (SE-Sync's data/, Ceres' pose_graph examples). Supported lines (ids are integers >= 0):
//
//   VERTEX_SE2      id x y theta
//   EDGE_SE2        i j dx dy dtheta  I11 I12 I13 I22 I23 I33
//   VERTEX_SE3:QUAT id x y z qx qy qz qw
//   EDGE_SE3:QUAT   i j x y z qx qy qz qw  + the 21 upper-triangular entries of the 6x6 information
//   FIX             id [id ...]            (vertices held constant; optional)
//
// Blank lines and lines starting with '#' are skipped. An edge's measurement is T_i_j (the
// pose of j in i's frame); its information is stored exactly as the file gives it, i.e. on
// g2o's own error (EDGE_SE2: (R(θ̃)ᵀ(t_ij − t̃), Δθ); EDGE_SE3:QUAT: (t, vec(q)) of
// T̃_ij⁻¹ T_i⁻¹ T_j). The pose-graph optimizer converts it to its factors' errors.
//
// Files without any VERTEX line (SE-Sync's manhattan, CSAIL) are valid: every id used by an
// edge becomes a vertex with an identity placeholder and has_vertex_estimates = false.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "camnet/core/pose_graph.h"

namespace camnet {

// Repairing information matrices that are not positive definite (some public files carry
// them). Off by default: such a matrix is then an error.
struct G2oReadOptions {
  bool repair_information = false;
  // The repaired matrix's eigenvalues are at least this times its largest one (the nearest
  // matrix with that floor, camnet/io/nearest_positive_definite.h; docs/reliability.md).
  double repair_relative_floor = 1e-6;
};

// One repaired information matrix.
struct G2oInformationRepair {
  int line = 0;
  double min_eigenvalue = 0.0;    // of the matrix as the file gives it
  double frobenius_change = 0.0;  // |I_repaired - I_file|_F
  double relative_change = 0.0;   // the same over |I_file|_F
};

// Reads a g2o file. Throws camnet::ConfigError "file:line:col: what is wrong" for an unknown
// element, a wrong number of values, a malformed or non-finite number, a bad id, a duplicate
// vertex, an edge from a vertex to itself, an edge or FIX naming a vertex that has no VERTEX
// line (when the file has VERTEX lines), a quaternion whose norm is not ~1, an information
// matrix that is not positive definite, SE(2) and SE(3) elements in one file, or a file with
// no element at all. With options.repair_information an information matrix that is not
// positive definite is replaced by its nearest positive-definite one and listed in `repairs`
// (may be null); a matrix with no positive eigenvalue is still an error.
PoseGraph ReadG2o(const std::filesystem::path& path, const G2oReadOptions& options = {},
                  std::vector<G2oInformationRepair>* repairs = nullptr);
// The same from a stream; `source_name` stands in for the file name in messages.
PoseGraph ParseG2o(std::istream& in, const std::string& source_name,
                   const G2oReadOptions& options = {},
                   std::vector<G2oInformationRepair>* repairs = nullptr);

// Writes VERTEX lines for every pose (ascending id), the edges in order and a FIX line when
// vertices are fixed, with 17 significant digits so that reading the file back gives the same
// doubles. Throws std::runtime_error if the file cannot be written.
void WriteG2o(const PoseGraph2d& graph, const std::filesystem::path& path);
void WriteG2o(const PoseGraph3d& graph, const std::filesystem::path& path);
void WriteG2o(const PoseGraph& graph, const std::filesystem::path& path);
void WriteG2o(const PoseGraph2d& graph, std::ostream& out);
void WriteG2o(const PoseGraph3d& graph, std::ostream& out);

}  // namespace camnet
