#pragma once
// The session setup of `camnet online --setup FILE` (camnet/pipeline/mapping_session.h), for a
// live run that has no dataset folder. Every key but `target` is optional:
//
//   name: lab_run                   # the run's name in the results (default "online")
//   target: target_paper.yaml       # the robot's target (relative to this file)
//   initial_pose: [0.0, 0.0, 0.0]   # x m, y m, theta rad at the first odometry record
//   odometry_noise: {k_d: 4.0e-4, k_r: 7.76e-4, k_drift: 3.05e-4}
//   pixel_sigma: 0.3                # corner noise, px
//   image_size: [640, 480]          # every camera's, unless listed below
//   cameras:                        # per camera, overriding image_size
//     - {cam: 3, image_size: [1280, 720]}
//
// A camera whose images come as `image` events takes its size from its first image; one
// whose detections come as `detection` rows needs a size here. Unknown keys and bad values
// throw ConfigError "file:line:col: what is wrong".

#include <filesystem>
#include <string>

#include "camnet/pipeline/mapping_session.h"

namespace camnet {

SessionSetup LoadSessionSetup(const std::filesystem::path& yaml_path);
SessionSetup LoadSessionSetupFromString(const std::string& yaml_text,
                                        const std::string& source_name,
                                        const std::filesystem::path& base_dir);

}  // namespace camnet
