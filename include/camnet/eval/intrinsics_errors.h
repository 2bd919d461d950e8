#pragma once
// How far a map's camera intrinsics are from the ground truth's, for the per-camera
// calibrations (the EKF's results) and the smoother's joint refinement alike.

#include <vector>

#include "camnet/camera/camera_model.h"
#include "camnet/eval/metrics.h"
#include "camnet/io/dataset.h"
#include "camnet/io/results.h"

namespace camnet {

struct CameraIntrinsicsError {
  int cam = 0;
  IntrinsicsVector error = IntrinsicsVector::Zero();  // estimate - truth, IntrinsicsVector order
};

struct IntrinsicsErrors {
  std::vector<CameraIntrinsicsError> cameras;  // mapped cameras with intrinsics and truth
  double focal_rmse_px = kNaN;                 // over fx and fy of those cameras
  double principal_point_rmse_px = kNaN;       // over cx and cy
};

IntrinsicsErrors ComputeIntrinsicsErrors(const MapEstimate& map, const GroundTruth& truth);

}  // namespace camnet
