#include "camnet/pipeline/camera_status.h"

namespace camnet {

const char* CameraStateName(CameraState state) {
  switch (state) {
    case CameraState::kUnseen:
      return "unseen";
    case CameraState::kCollecting:
      return "collecting";
    case CameraState::kCalibrated:
      return "calibrated";
    case CameraState::kMapped:
      return "mapped";
    case CameraState::kRefused:
      return "refused";
  }
  return "unknown";
}

}  // namespace camnet
