// Pose-graph initializers: chordal relaxation (linear in rotation matrices, then translations)
// and dead reckoning along a spanning tree. One implementation for SE(2) and SE(3), templated
// on the dimension d.

#include "camnet/estimation/smoother/pose_graph_initialization.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "camnet/estimation/smoother/pose_graph_objective.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"
#include "estimation/smoother/pose_graph_indexing.h"

namespace camnet {

void CheckConnected(const IndexedGraph& graph) {
  const int n = static_cast<int>(graph.ids.size());
  std::vector<std::vector<int>> neighbours(n);
  for (const auto& [a, b] : graph.edges) {
    neighbours[a].push_back(b);
    neighbours[b].push_back(a);
  }
  std::vector<bool> seen(n, false);
  std::vector<int> stack = {graph.anchor};
  seen[graph.anchor] = true;
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (int w : neighbours[v]) {
      if (!seen[w]) {
        seen[w] = true;
        stack.push_back(w);
      }
    }
  }
  for (int k = 0; k < n; ++k) {
    if (!seen[k]) {
      throw std::invalid_argument(
          "pose graph is not connected: vertex " + std::to_string(graph.ids[k]) +
          " cannot be reached from anchor vertex " + std::to_string(graph.ids[graph.anchor]));
    }
  }
}

namespace {

template <int D>
using MatD = Eigen::Matrix<double, D, D>;
template <int D>
using VecD = Eigen::Matrix<double, D, 1>;

template <int D>
struct ChordalEdge {
  int i = 0;
  int j = 0;
  MatD<D> R;                // measured rotation of j in i
  VecD<D> t;                // measured translation of j in i
  double rotation_weight;   // information on the rotation angle (per axis)
  MatD<D> t_information_i;  // information of the translation error, in frame i
};

// Nearest rotation in the Frobenius norm.
template <int D>
MatD<D> ProjectToRotation(const MatD<D>& M) {
  const Eigen::JacobiSVD<MatD<D>> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  VecD<D> s = VecD<D>::Ones();
  s[D - 1] = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
}

// Adds the D×D block m at block (r, c) of a (n-1)D system that skips the anchor.
template <int D>
void AddBlock(std::vector<Eigen::Triplet<double>>* triplets, int r, int c, const MatD<D>& m) {
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) triplets->emplace_back(r * D + a, c * D + b, m(a, b));
}

template <int D>
Eigen::MatrixXd SolveSparse(int size, const std::vector<Eigen::Triplet<double>>& triplets,
                            const Eigen::MatrixXd& rhs, const char* what) {
  Eigen::SparseMatrix<double> H(size, size);
  H.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(H);
  if (ldlt.info() != Eigen::Success) {
    throw std::runtime_error(std::string("chordal initialization: the ") + what +
                             " system is singular");
  }
  return ldlt.solve(rhs);
}

// Solves for every pose but the anchor's, which R[anchor], t[anchor] hold on input.
template <int D>
void SolveChordal(const std::vector<ChordalEdge<D>>& edges, int n, int anchor,
                  std::vector<MatD<D>>* R, std::vector<VecD<D>>* t) {
  if (n == 1) return;
  const auto var = [anchor](int k) { return k < anchor ? k : k - 1; };
  const int size = (n - 1) * D;

  // Rotations. Row r of every R_k, as a column u_k, obeys u_j = R̃ᵀ u_i: residual R̃ᵀu_i − u_j.
  // All D row problems share the normal matrix; the anchor's rows (columns of R_aᵀ) go to the
  // right-hand side, one column per row problem.
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(size, D);
  const MatD<D> Ra_T = (*R)[anchor].transpose();
  for (const ChordalEdge<D>& e : edges) {
    const double w = e.rotation_weight;
    const MatD<D> I = MatD<D>::Identity();
    if (e.i != anchor) AddBlock<D>(&triplets, var(e.i), var(e.i), w * I);
    if (e.j != anchor) AddBlock<D>(&triplets, var(e.j), var(e.j), w * I);
    if (e.i != anchor && e.j != anchor) {
      AddBlock<D>(&triplets, var(e.i), var(e.j), -w * e.R);
      AddBlock<D>(&triplets, var(e.j), var(e.i), -w * e.R.transpose());
    } else if (e.i == anchor) {
      B.middleRows<D>(var(e.j) * D) += w * e.R.transpose() * Ra_T;
    } else {
      B.middleRows<D>(var(e.i) * D) += w * e.R * Ra_T;
    }
  }
  const Eigen::MatrixXd X = SolveSparse<D>(size, triplets, B, "rotation");
  for (int k = 0; k < n; ++k) {
    if (k == anchor) continue;
    (*R)[k] = ProjectToRotation<D>(X.middleRows<D>(var(k) * D).transpose());
  }

  // Translations given the rotations: residual t_j − t_i − R_i t̃ with world-frame weight
  // W = R_i Λ_t Rᵢᵀ.
  triplets.clear();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(size);
  const VecD<D> ta = (*t)[anchor];
  for (const ChordalEdge<D>& e : edges) {
    const MatD<D>& Ri = (*R)[e.i];
    const MatD<D> W = Ri * e.t_information_i * Ri.transpose();
    const VecD<D> c = Ri * e.t;
    if (e.i != anchor) {
      AddBlock<D>(&triplets, var(e.i), var(e.i), W);
      b.segment<D>(var(e.i) * D) -= W * c;
    }
    if (e.j != anchor) {
      AddBlock<D>(&triplets, var(e.j), var(e.j), W);
      b.segment<D>(var(e.j) * D) += W * c;
    }
    if (e.i != anchor && e.j != anchor) {
      AddBlock<D>(&triplets, var(e.i), var(e.j), -W);
      AddBlock<D>(&triplets, var(e.j), var(e.i), -W);
    } else if (e.i == anchor) {
      b.segment<D>(var(e.j) * D) += W * ta;
    } else {
      b.segment<D>(var(e.i) * D) += W * ta;
    }
  }
  const Eigen::VectorXd x = SolveSparse<D>(size, triplets, b, "translation");
  for (int k = 0; k < n; ++k) {
    if (k != anchor) (*t)[k] = x.segment<D>(var(k) * D);
  }
}

// The spanning tree of the 0-1 breadth-first search: parent edge of every vertex (-1 for the
// anchor), edges between consecutive ids costing 0 and all others 1.
template <typename Graph>
std::vector<int> OdometryTree(const Graph& graph, const IndexedGraph& g) {
  const int n = static_cast<int>(g.ids.size());
  std::vector<std::vector<int>> incident(n);
  for (int e = 0; e < static_cast<int>(g.edges.size()); ++e) {
    incident[g.edges[e].first].push_back(e);
    incident[g.edges[e].second].push_back(e);
  }
  constexpr int kUnreached = std::numeric_limits<int>::max();
  std::vector<int> cost(n, kUnreached), parent(n, -1);
  std::deque<int> queue = {g.anchor};
  cost[g.anchor] = 0;
  while (!queue.empty()) {
    const int u = queue.front();
    queue.pop_front();
    for (int e : incident[u]) {
      const int v = g.edges[e].first == u ? g.edges[e].second : g.edges[e].first;
      const int step = std::abs(graph.edges[e].to - graph.edges[e].from) == 1 ? 0 : 1;
      if (cost[u] + step < cost[v]) {
        cost[v] = cost[u] + step;
        parent[v] = e;
        if (step == 0) {
          queue.push_front(v);
        } else {
          queue.push_back(v);
        }
      }
    }
  }
  return parent;
}

// Composes poses down the tree from the anchor: T_child = T_parent · z (or · z⁻¹ when the edge
// points from the child to the parent).
template <typename Graph, typename Compose, typename Invert>
void ComposeAlongTree(const IndexedGraph& g, const std::vector<int>& parent, Compose compose,
                      Invert invert, Graph* graph) {
  const int n = static_cast<int>(g.ids.size());
  std::vector<std::vector<int>> children(n);
  for (int v = 0; v < n; ++v) {
    if (v == g.anchor) continue;
    const auto [a, b] = g.edges[parent[v]];
    children[a == v ? b : a].push_back(v);
  }
  std::vector<int> stack = {g.anchor};
  while (!stack.empty()) {
    const int u = stack.back();
    stack.pop_back();
    for (int v : children[u]) {
      const auto& edge = graph->edges[parent[v]];
      const auto& T_u = graph->poses.at(g.ids[u]);
      graph->poses[g.ids[v]] = g.edges[parent[v]].first == u ? compose(T_u, edge.T_from_to)
                                                             : compose(T_u, invert(edge.T_from_to));
      stack.push_back(v);
    }
  }
}

template <typename Graph, typename Compose, typename Invert>
void InitializeOdometryImpl(Graph* graph, Compose compose, Invert invert) {
  const IndexedGraph g = IndexGraph(*graph);
  CheckConnected(g);
  ComposeAlongTree(g, OdometryTree(*graph, g), compose, invert, graph);
}

}  // namespace

int PoseGraphAnchor(const PoseGraph2d& graph) {
  const IndexedGraph g = IndexGraph(graph);
  return g.ids[g.anchor];
}

int PoseGraphAnchor(const PoseGraph3d& graph) {
  const IndexedGraph g = IndexGraph(graph);
  return g.ids[g.anchor];
}

void InitializeChordal(PoseGraph2d* graph, G2oInformationConvention convention) {
  const IndexedGraph g = IndexGraph(*graph);
  CheckConnected(g);
  const int n = static_cast<int>(g.ids.size());
  std::vector<ChordalEdge<2>> edges;
  for (std::size_t k = 0; k < graph->edges.size(); ++k) {
    const PoseGraph2dEdge& edge = graph->edges[k];
    const Mat3 information = FactorInformation(edge, convention);
    ChordalEdge<2> e;
    e.i = g.edges[k].first;
    e.j = g.edges[k].second;
    e.R = Eigen::Rotation2Dd(edge.T_from_to.theta).toRotationMatrix();
    e.t = Vec2(edge.T_from_to.x, edge.T_from_to.y);
    e.rotation_weight = information(2, 2);
    // The factor's translation error R_iᵀ(t_j − t_i) − t̃ is in frame i.
    e.t_information_i = information.topLeftCorner<2, 2>();
    edges.push_back(e);
  }
  std::vector<Mat2> R(n);
  std::vector<Vec2> t(n);
  const Pose2& anchor = graph->poses.at(g.ids[g.anchor]);
  R[g.anchor] = Eigen::Rotation2Dd(anchor.theta).toRotationMatrix();
  t[g.anchor] = Vec2(anchor.x, anchor.y);
  SolveChordal<2>(edges, n, g.anchor, &R, &t);
  for (int k = 0; k < n; ++k) {
    graph->poses[g.ids[k]] =
        Pose2{t[k].x(), t[k].y(), WrapAngle(std::atan2(R[k](1, 0), R[k](0, 0)))};
  }
}

void InitializeChordal(PoseGraph3d* graph, G2oInformationConvention convention) {
  const IndexedGraph g = IndexGraph(*graph);
  CheckConnected(g);
  const int n = static_cast<int>(g.ids.size());
  std::vector<ChordalEdge<3>> edges;
  for (std::size_t k = 0; k < graph->edges.size(); ++k) {
    const PoseGraph3dEdge& edge = graph->edges[k];
    const Mat6 information = FactorInformation(edge, convention);
    ChordalEdge<3> e;
    e.i = g.edges[k].first;
    e.j = g.edges[k].second;
    e.R = edge.T_from_to.linear();
    e.t = edge.T_from_to.translation();
    // Isotropic equivalent of the rotation information: 3 / tr(Σ_rr).
    e.rotation_weight = 3.0 / information.bottomRightCorner<3, 3>().inverse().trace();
    // The factor's translation error is R̃ᵀ(R_iᵀ(t_j − t_i) − t̃): in frame i its information
    // is R̃ Λ_t R̃ᵀ.
    e.t_information_i = e.R * information.topLeftCorner<3, 3>() * e.R.transpose();
    edges.push_back(e);
  }
  std::vector<Mat3> R(n);
  std::vector<Vec3> t(n);
  const Pose3& anchor = graph->poses.at(g.ids[g.anchor]);
  R[g.anchor] = anchor.linear();
  t[g.anchor] = anchor.translation();
  SolveChordal<3>(edges, n, g.anchor, &R, &t);
  for (int k = 0; k < n; ++k) {
    Pose3 T = Pose3::Identity();
    T.linear() = R[k];
    T.translation() = t[k];
    graph->poses[g.ids[k]] = T;
  }
}

void InitializeOdometry(PoseGraph2d* graph) {
  InitializeOdometryImpl(
      graph, [](const Pose2& a, const Pose2& b) { return Compose(a, b); },
      [](const Pose2& a) { return Inverse(a); });
}

void InitializeOdometry(PoseGraph3d* graph) {
  InitializeOdometryImpl(
      graph, [](const Pose3& a, const Pose3& b) { return Compose(a, b); },
      [](const Pose3& a) { return Inverse(a); });
}

}  // namespace camnet
