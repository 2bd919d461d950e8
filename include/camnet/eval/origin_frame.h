#pragma once
// The camera map seen from its first camera (docs/exploration.md, "The map in its own frame").
// A run's world frame is the robot's start pose; the first camera is placed from a robot that
// has already turned (its calibration manoeuvre), so its yaw is uncertain by a few degrees and
// that one angle turns every later camera with it: in the world frame the far cameras'
// ellipses are long arcs that no later visit can shrink. Relative to the first camera they
// are what the exploration itself left:
//   w_k = R0^T (p_k - p_0), written in world axes at the estimated R0,
// whose covariance, to first order in the box-plus tangents (dt, dphi) of cameras 0 and k, is
//   J Sigma J^T,  J = [-I, Hat(p_k - p_0), I, 0]  (12 columns: dt0, dphi0, dtk, dphik),
// Sigma the joint covariance of the two cameras. The error is
// |R0_est^T (p_k,est - p_0,est) - R0^T (p_k - p_0)|, unchanged by any rigid motion of the
// estimated map.

#include <Eigen/Core>
#include <vector>

#include "camnet/io/dataset.h"
#include "camnet/io/results.h"

namespace camnet {

struct OriginFrameCamera {
  int cam = 0;
  double sigma3_area_m2 = 0.0;    // 3-sigma x-y ellipse of w_k
  double position_error_m = 0.0;  // as above
};

struct OriginFrameMetrics {
  int origin_cam = 0;
  std::vector<OriginFrameCamera> cameras;  // every mapped camera but the origin, ascending id
  double sigma3_area_m2_mean = 0.0;        // NaN with no other camera
  double position_rmse_m = 0.0;            // NaN with no other camera
};

// `joint` is the 6n x 6n covariance of map.cameras in their order (Estimator::
// CamerasCovariance). Cameras without truth are skipped. Throws std::invalid_argument when
// joint's size does not match the map or the origin camera is not in it.
OriginFrameMetrics ComputeOriginFrameMetrics(const GroundTruth& truth, const MapEstimate& map,
                                             const Eigen::MatrixXd& joint, int origin_cam);

}  // namespace camnet
