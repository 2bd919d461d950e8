#pragma once
// Where each camera of a mapping session stands (camnet/pipeline/mapping_session.h):
//
//   unseen --first detection--> collecting --calibrated--> calibrated --placed--> mapped
//                                    |                          |
//                                    +--> refused (reason) <----+
//
// A collecting camera gathers calibration images (and, with delayed placement, the robot pose
// of its first detection is held); a calibrated one waits for its first measurement, which
// puts it into the estimator's map; refused means its calibration was refused after every
// attempt, or the estimator would not place it.

#include <cstdint>
#include <string>

namespace camnet {

enum class CameraState { kUnseen, kCollecting, kCalibrated, kMapped, kRefused };

// "unseen", "collecting", "calibrated", "mapped", "refused".
const char* CameraStateName(CameraState state);

struct CameraStatus {
  int cam = 0;
  CameraState state = CameraState::kUnseen;
  int num_detections = 0;     // images of the target so far
  int num_usable_images = 0;  // of them with enough corners to calibrate from
  int attempts = 0;           // calibrator runs so far
  std::int64_t t_first_seen_ns = 0;
  std::int64_t t_calibrated_ns = 0;  // when state is calibrated or mapped
  // The calibrator's summary, the reason for a refusal, or what the camera waits for.
  std::string message;
};

}  // namespace camnet
