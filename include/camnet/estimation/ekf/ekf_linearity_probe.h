#pragma once
// Diagnosis in simulation only (docs/accuracy.md, "The EKF's inconsistency"): how far the EKF's
// errors are from the linear system the filter's covariance describes. With the truth at hand
// (EkfTruth) it keeps, beside the filter,
//
// - a linear shadow of the estimation error: e_s, driven by the run's actual noises (the
//   odometry's measured minus true increment, each measurement's z [-] h(truth)) through the
//   Jacobians at the truth and the filter's own gains and gate decisions:
//     propagate  e_s,r <- F e_s,r + G w              (F, G at the true poses)
//     augment    e_s,c  = G_r e_s,r + G_z nu         (G_r, G_z at the true robot and z)
//     update     e_s   <- e_s + K (nu - H e_s)        (H at the truth; only accepted updates)
//   With truth Jacobians (the ideal EKF) P is exactly e_s's covariance when the noise models
//   are right and the gains do not depend on the noise; e - e_s is then what the linearization
//   leaves out, accumulated over the run;
// - per update, the part of the innovation the linear model at the truth does not explain,
//   d = r - (nu - H e) with e the filter's actual prior error, whitened by the filter's S, and
//   what it does to the posterior, K d, whitened by the robot and camera blocks of P+;
// - e - e_s split by where the linearization left something out: it obeys the filter's linear
//   recursion (delta <- F delta, delta_c = G_r delta_r, delta <- (I - K H) delta) plus, at each
//   step, what that step's exact map adds beyond its linear model: n_p in a propagation
//   (robot o u minus truth o u_true, less F e + G w), n_a in a placement (g(r, z) - g(r_t, z_t)
//   less G_r e_r + G_z nu) and K d in an update. Three recursions, one per source, sum to
//   e - e_s exactly.
//
// The Ekf calls the hooks below (Ekf::EnableLinearityProbe); nothing here changes the filter.

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "camnet/estimation/ekf/ekf_state.h"
#include "camnet/estimation/ekf/ekf_truth.h"
#include "camnet/geometry/pose2.h"
#include "camnet/geometry/types.h"

namespace camnet {

// One Update of a mapped camera (accepted or gated out).
struct EkfUpdateLinearity {
  int cam = -1;
  std::int64_t t_ns = 0;
  bool accepted = false;
  // The first update of this camera after an update of another camera or a placement: where
  // the robot comes back to the camera and the correction is large.
  bool first_of_pass = false;
  int pass = 0;                   // 0: the placement's pass, 1: the first revisit, ...
  double innovation_chi2 = 0.0;   // r^T S^-1 r, what the gate sees
  double linear_chi2 = 0.0;       // r_lin^T S^-1 r_lin, r_lin = nu - H e (same prior error)
  double nonlinear_chi2 = 0.0;    // d^T S^-1 d, d = r - r_lin
  double measurement_chi2 = 0.0;  // nu^T C^-1 nu with the C the update uses
  double nonlinear_measurement_chi2 = 0.0;  // d^T C^-1 d: d against the detection's own noise
  double shadow_chi2 = 0.0;          // (nu - H e_s)^T S^-1 (nu - H e_s): the shadow's innovation
  double posterior_nonlinear = 0.0;  // (K d)^T P+^-1 (K d) on the robot + camera (9 dof)
  double heading_error_rad = 0.0;    // the robot's heading error before the update
  double distance_m = 0.0;           // true horizontal robot-camera distance
};

// A mapped camera (or the robot) at the end of the run: NEES of the actual error e, of the
// shadow e_s and of their difference, all with the filter's covariance in the state's own
// coordinates (xyz-rpy plus the camera's bias covariance; (x, y, theta) for the robot).
struct EkfNeesSplit {
  int cam = -1;  // -1: the robot
  double nees = 0.0;
  double shadow_nees = 0.0;
  double nonlinear_nees = 0.0;  // of e - e_s
  // Of the parts of e - e_s that propagations, placements and updates put in (they sum to it).
  double propagation_nees = 0.0;
  double placement_nees = 0.0;
  double update_nees = 0.0;
  double placement_and_update_nees = 0.0;  // of the sum of those two parts
};

struct EkfLinearityReport {
  std::vector<EkfUpdateLinearity> updates;
  std::vector<EkfNeesSplit> cameras;  // in the order they were mapped
  EkfNeesSplit robot;
};

class EkfLinearityProbe {
 public:
  // Throws std::invalid_argument without a truth.
  explicit EkfLinearityProbe(std::shared_ptr<const EkfTruth> truth);

  // Before the filter moves the robot (estimate `robot`) from t_before to t_after by the
  // measured increment.
  void Propagate(std::int64_t t_before, std::int64_t t_after, const Pose2& robot,
                 const Pose2& increment);
  void Hold(int cam, std::int64_t t_ns);  // a clone of the robot is taken for cam
  void Release(int cam);                  // that clone is marginalized
  // Camera cam placed at xyz_rpy from the robot pose estimate `robot` of t_ns (the robot's or,
  // with from_clone, its clone's) and the measurement T_cam_robot.
  void Augment(int cam, std::int64_t t_ns, const Pose2& robot, const Pose3& T_cam_robot,
               const Vec6& xyz_rpy, bool from_clone);
  // An Update before the filter changes anything: the filter's state, innovation r, its S's
  // lower Cholesky factor L, the measurement covariance C, the gain K (empty when gated out).
  void Update(const EkfState& state, int cam, std::int64_t t_ns, const Pose3& T_cam_robot,
              const Vec6& r, const Mat6& L, const Mat6& C, const Eigen::MatrixXd& K, bool accepted);
  // After an accepted update's covariance step, before its correction: records K d's size.
  void AfterUpdate(const EkfState& state);
  // The filter switched camera cam's angles to the other roll-pitch-yaw chart.
  void FlipPitch(int cam);

  // The per-update records and the NEES split at the state's time. `bias_covariance_xyz_rpy`
  // gives a camera's bias covariance in its xyz-rpy coordinates (zero without a bias model).
  EkfLinearityReport Report(const EkfState& state,
                            const std::map<int, Mat6>& bias_covariance_xyz_rpy) const;

  // The actual error of the state (estimate minus truth, angles wrapped), in P's layout.
  Eigen::VectorXd ActualError(const EkfState& state) const;
  // The shadow e_s in P's layout.
  Eigen::VectorXd ShadowError(const EkfState& state) const;
  // What propagations, placements and updates put into e - e_s, in P's layout (they sum to it).
  enum class Source { kPropagation = 0, kPlacement = 1, kUpdate = 2 };
  Eigen::VectorXd NonlinearPart(const EkfState& state, Source source) const;

 private:
  // One error vector held by variable, so the state's growth and clone removal need no
  // bookkeeping of offsets.
  struct ErrorSet {
    Vec3 robot = Vec3::Zero();
    std::map<int, Vec6> cameras;
    std::map<int, Vec3> clones;
    Eigen::VectorXd Gather(const EkfState& state) const;
    void Scatter(const EkfState& state, const Eigen::VectorXd& e);
  };
  // The shadow, then the three nonlinear parts (index 1 + Source).
  static constexpr int kSets = 4;

  std::shared_ptr<const EkfTruth> truth_;
  ErrorSet sets_[kSets];
  std::vector<EkfUpdateLinearity> updates_;
  std::map<int, int> passes_;  // camera -> passes seen
  int last_cam_ = -1;
  Eigen::Matrix<double, 9, 1> pending_Kd_ = Eigen::Matrix<double, 9, 1>::Zero();
  int pending_cam_ = -1;
};

}  // namespace camnet
