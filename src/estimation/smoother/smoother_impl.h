#pragma once
// NetworkSmoother's private state, shared by its three translation units:
// network_smoother.cpp (recording the run), network_smoother_solve.cpp (solve + covariances)
// and network_smoother_readout.cpp (the estimate as the Estimator seam reports it).

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "camnet/estimation/ekf/ekf.h"
#include "camnet/estimation/smoother/network_smoother.h"
#include "estimation/smoother/block_marginals.h"
#include "estimation/smoother/smoother_graph.h"
#include "estimation/smoother/smoother_problem.h"

namespace camnet {

struct NetworkSmoother::Impl {
  SmootherOptions options;
  std::optional<TargetModel> target;
  smoother_internal::SmootherGraph graph;
  std::int64_t t_ns = 0;
  SmootherSummary summary;

  // The covariances the seam reports: exact after a solve, then carried forward by odometry
  // (and by camera placement) until the next one. Indexed like graph.cameras.
  Mat3 robot_covariance = Mat3::Zero();
  std::vector<Mat6> camera_covariance;
  std::vector<Eigen::Matrix<double, 3, 6>> robot_camera_covariance;
  std::vector<IntrinsicsCovariance> intrinsics_covariance;

  // The corner (or pose) problem, kept between solves and extended by what is recorded since
  // (SmootherProblem::Extend), so a re-solve adds only the new residual blocks. Dropped
  // (rebuilt at the next use) when something already in it changes: an intrinsics prior.
  std::unique_ptr<smoother_internal::SmootherProblem> problem;
  // The problem, extended to everything recorded so far. Solve places every node where its
  // corners can be evaluated first (smoother_start.h).
  smoother_internal::SmootherProblem& Problem();

  // Bumped by every change of the graph (a node, an observation, a camera, new start values
  // or priors): a factorization is the current estimate's only while it has not moved.
  std::uint64_t generation = 0;
  // SetInitialEstimate was called: the first solve starts where it was told.
  bool initial_estimate_given = false;
  // The latest solve's factorization (kSparseCholesky): the joint covariance of every camera
  // pose and intrinsics and the latest node at that solve, valid for the graph of
  // `factored_generation`.
  smoother_internal::BlockMarginals factored;
  std::uint64_t factored_generation = 0;
  int factored_node = -1;
  bool FactoredIsCurrent() const { return !factored.Empty() && factored_generation == generation; }

  // kFilter: the paper's EKF on the same inputs, for initial values. Dropped (nullptr) if it
  // ever refuses an input, after which new variables start from odometry; why is kept in
  // filter_dropped (reported by every later Solve's summary).
  std::unique_ptr<Ekf> filter;
  std::string filter_dropped;

  // The robot pose now: the latest node with the pending odometry composed on.
  Pose2 CurrentPose() const;
  // The index of a node at the current time, creating one from the pending odometry if the
  // robot moved since the latest node.
  int NodeAtCurrentTime();
  void CreateNode();
  // Throws std::invalid_argument unless the detection is usable (camera id, time, finite pose,
  // positive definite covariance); returns U of its covariance.
  Mat6 CheckObservation(const Observation& observation, const char* where) const;
  // The target corners of the image (unknown tags and tags seen twice are skipped).
  std::vector<smoother_internal::CornerMeasurement> Corners(const Observation& observation,
                                                            const char* where) const;
  void RecordObservation(int camera, int node, const Observation& observation,
                         const Mat6& sqrt_information, const char* where);
  // Runs f on the filter, dropping the filter (and saying why in filter_dropped) if it throws.
  template <typename F>
  void WithFilter(F&& f) {
    if (!filter) return;
    try {
      f(*filter);
    } catch (const std::exception& e) {
      filter_dropped = std::string(
                           "the EKF that initializes new variables (init: ekf) refused an "
                           "input and was dropped; later variables start from "
                           "odometry: ") +
                       e.what();
      filter.reset();
    }
  }
  int CameraIndex(int cam, const char* where) const;
  // Graph indices of mapped cameras that have been through a solve, each once
  // (std::invalid_argument otherwise).
  std::vector<int> SolvedCameraIndices(const std::vector<int>& cams, const char* where) const;
  // The joint covariance of these nodes and cameras (graph indices) at the current estimate:
  // read from the latest solve's factorization while it is current, factored anew otherwise
  // (std::runtime_error when the Jacobian is rank deficient).
  Eigen::MatrixXd JointCovariance(const std::vector<int>& nodes, const std::vector<int>& cameras,
                                  const char* where);
};

}  // namespace camnet
