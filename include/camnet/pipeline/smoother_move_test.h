#pragma once
// The smoother's moved-camera test (docs/reliability.md, "A moved camera"): every pass of a
// camera (a contiguous run of its detections) gets its own pose in one smoother solve, all
// passes of a camera sharing its intrinsics; then, per camera, a change-point test on the
// per-pass poses with their joint marginal covariance. A camera whose largest statistic passes
// the threshold is split at that pass boundary: the passes before keep its id, the passes
// after become id + kMovedCameraIdStride (same lens), and the run is solved again with that
// split and no other, so both poses are mapped.
//
// The statistic of a split of camera g before its pass k, from the per-pass estimates x of
// every camera (x_p = BoxMinus(T_p, T_first), joint covariance S): the generalized likelihood
// ratio of "g's passes before k at one pose a, the rest at another b, every other camera at one
// pose" against "every camera at one pose", T_k = d^T C^-1 d with d = b - a and C = Cov(d),
// both from the weighted least-squares fit with weight S^-1; chi-square with 6 degrees of
// freedom when no camera moved (linearized: S is the marginal of the camera poses with the
// robot trajectory eliminated, so constraints on the camera poses alone are tested exactly on
// it). Cameras found moved are split in the later tests (forward selection, largest first).
// The threshold is the chi-square(6) quantile at 1 - alpha / M, M the candidate splits of the
// run (sum over cameras of passes - 1), alpha the false-alarm rate per run (Bonferroni).
// C is the detectability bound: a move m (in the same tangent) gives T_k a non-central
// chi-square with non-centrality m^T C^-1 m.

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "camnet/core/relative_pose_measurement.h"
#include "camnet/geometry/types.h"
#include "camnet/io/results.h"

namespace camnet {

struct SmootherMoveTestOptions {
  bool enabled = false;  // off by default (docs/reliability.md says why)
  // Two measurements of one camera further apart than this are in different passes, s (> 0).
  double pass_gap_s = 30.0;
  // The probability of a false alarm anywhere in a run of an unmoved network, in (0, 1).
  double false_alarm_rate = 1e-3;
  // Passes with fewer measurements than this are merged into the pass before them (their pose
  // would rest on one or two images), >= 1.
  int min_pass_measurements = 3;
  // Diagnostic: solve the likelihood ratio of every split of the first round, not only of the
  // ones the statistic puts over the threshold (for the false-alarm law of clean runs; one
  // nonlinear solve per split, slow).
  bool all_likelihood_ratios = false;
  // Throws std::invalid_argument naming the value that is out of range.
  void Validate() const;
};

// One pass of one camera.
struct CameraPass {
  int cam = 0;    // the camera's id
  int index = 0;  // 0, 1, ... in time order
  int id = 0;     // its identity in the per-pass solve: cam + index * kMovedCameraIdStride
  std::int64_t t_begin_ns = 0;  // first and last measurement
  std::int64_t t_end_ns = 0;
  int num_measurements = 0;
};

// The passes of every camera of `measurements` (time-ordered), ordered by camera then time.
// Throws std::invalid_argument for a camera id at or above kMovedCameraIdStride (the pass
// identities would collide with it).
std::vector<CameraPass> FindCameraPasses(const std::vector<RelativePoseMeasurement>& measurements,
                                         const SmootherMoveTestOptions& options);

// The identity of a measurement of camera `cam` at t_ns among `passes`: its pass's id (the
// camera's id when it has no pass there).
int PassIdentity(const std::vector<CameraPass>& passes, int cam, std::int64_t t_ns);

// One candidate split of a camera: before pass `first_after` against from it on.
struct ChangePointSplit {
  int first_after = 0;     // index of the first pass of the later group (1 .. P-1)
  Vec6 difference;         // d = b - a, in BoxMinus' tangent (dt world, dphi world)
  Mat6 covariance;         // C = Cov(d)
  double statistic = 0.0;  // d^T C^-1 d
  // The likelihood ratio of the same split from two nonlinear solves, 2 (F0 - F1), F the final
  // cost (1/2 sum of squared whitened residuals) without and with the split; NaN when not solved.
  double likelihood_ratio = std::numeric_limits<double>::quiet_NaN();
};

// The per-pass poses of one solve (every pass of every camera its own pose) with their joint
// covariance, for the change-point tests. Under "no camera moved" the poses of a camera's
// passes are one pose: the test of camera g at a split fits every other camera as one pose
// (or two, for a camera already found moved) and g as two, by weighted least squares with the
// inverse joint covariance, so the other cameras' passes anchor the robot between g's passes.
class PassPoseModel {
 public:
  // poses[i]: pass i's estimate; camera[i]: its camera (0 .. G-1); pass[i]: its index among its
  // camera's passes (0, 1, ... in the order given); covariance: 6n x 6n, in BoxMinus' tangent
  // (dt world, dphi world). Throws std::invalid_argument for mismatched sizes or a covariance
  // that is not positive definite.
  PassPoseModel(std::vector<Pose3> poses, std::vector<int> camera, std::vector<int> pass,
                const Eigen::MatrixXd& covariance);
  int NumCameras() const { return num_cameras_; }
  int NumPasses(int g) const;
  // Every split of camera g (empty with one pass), with the cameras in `moved` (camera -> the
  // first pass after its move) split there and every other camera at one pose.
  std::vector<ChangePointSplit> Splits(int g, const std::map<int, int>& moved) const;

 private:
  int num_cameras_ = 0;
  std::vector<int> camera_, pass_;
  Eigen::VectorXd x_;  // BoxMinus(pass pose, its camera's first pass pose), stacked
  Eigen::MatrixXd W_;  // the inverse joint covariance
};

// The chi-square(6) quantile at 1 - false_alarm_rate / num_tests (num_tests >= 1).
double ChangePointThreshold(double false_alarm_rate, int num_tests);

// A split as the solves see it: camera `cam`'s measurements from t_onset_ns on are a new
// identity (cam + kMovedCameraIdStride).
struct CameraSplit {
  int cam = 0;
  std::int64_t t_onset_ns = 0;
};

// The likelihood ratio of adding `candidate` to the splits `found`, 2 (F0 - F1): F0 the final
// cost (1/2 sum of squared whitened residuals) of the nonlinear solve with the splits `found`,
// F1 with `found` and `candidate`. Chi-square(6) when only the cameras of `found` moved, like
// the statistic, but from the nonlinear problem rather than its linearization at the per-pass
// solve.
using SplitLikelihoodRatio =
    std::function<double(const std::vector<CameraSplit>& found, const CameraSplit& candidate)>;

// What the test computed on one run.
struct PassMoveTest {
  struct Camera {
    int cam = 0;
    std::vector<CameraPass> passes;
    std::vector<ChangePointSplit> splits;  // empty with one pass
    int split = -1;  // index into splits of the one found, -1 when none passed the threshold
  };
  std::vector<Camera> cameras;
  int num_tests = 0;                    // candidate splits of the run
  double threshold = 0.0;               // ChangePointThreshold
  std::vector<CameraMoveReport> moves;  // the splits found, as the report writes them
};

// Decides from the per-pass solve's poses and joint covariance (in the order of `ids`) which
// cameras moved. Forward selection: in each round the splits whose statistic passes the
// threshold are the candidates, largest first; with `likelihood_ratio` given, a candidate is
// a move only when its likelihood ratio passes the threshold too (the statistic, linearized,
// screens; the nonlinear solves confirm), and the next candidate is tried when it does not.
// Each found split becomes a CameraMoveReport: t_onset_ns = t_detected_ns = the first
// measurement of the later pass, window = the camera's passes, gated = the index of the later
// pass, median_chi2 = its likelihood ratio (its statistic without `likelihood_ratio`). Throws
// std::invalid_argument for a pass whose identity is not in `ids`.
PassMoveTest DecideMoves(const std::vector<CameraPass>& passes, const std::vector<int>& ids,
                         const std::vector<Pose3>& poses, const Eigen::MatrixXd& covariance,
                         const SmootherMoveTestOptions& options,
                         const SplitLikelihoodRatio& likelihood_ratio = {});

}  // namespace camnet
