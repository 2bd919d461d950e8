#pragma once
// Trajectories in the TUM RGB-D format that evo and most SLAM tools read:
//
//   # t x y z qx qy qz qw
//   12.500000000 1.25 -0.5 0 0 0 0.38268343236508978 0.92387953251128674
//
// one pose T_world_body per line: t in seconds, written as exact decimals with 9 digits (the
// int64 nanosecond stamp survives a round trip), the translation and the unit quaternion
// (x, y, z, w) written losslessly (shortest round-trip decimals). The robot's SE(2) poses are
// lifted to SE(3) with z = 0 and a rotation about z.
//
// Reading is strict, because eval trusts what it reads: lines starting with '#' are comments,
// every other line has exactly 8 numbers, times strictly increase, quaternions have unit norm
// (within 1e-6; they are renormalized), and the file ends with a newline (a missing one means it
// was cut short). Anything else throws ConfigError "file:line: what is wrong".

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "camnet/core/stamped_pose.h"
#include "camnet/geometry/types.h"

namespace camnet {

// The file's text (header line included). Throws std::invalid_argument for a non-finite pose.
std::string TumText(const std::vector<StampedPose3>& poses);

// Writes atomically (a temporary file renamed over `path`). Throws std::invalid_argument for a
// non-finite pose or times that do not strictly increase, std::runtime_error on I/O failure.
void WriteTumTrajectory(const std::filesystem::path& path, const std::vector<StampedPose3>& poses);
void WriteTumTrajectory(const std::filesystem::path& path, const std::vector<StampedPose2>& poses);

// Throws ConfigError "file:line: ..." for a missing or malformed file.
std::vector<StampedPose3> ReadTumTrajectory(const std::filesystem::path& path);
// The same, for a trajectory on the floor: every pose must be planar (|z|, |qx|, |qy| <= 1e-9),
// else ConfigError at its line.
std::vector<StampedPose2> ReadTumTrajectory2D(const std::filesystem::path& path);

// Lift / project a whole trajectory (Lift and ProjectToPose2 of pose2.h, pose by pose).
std::vector<StampedPose3> LiftTrajectory(const std::vector<StampedPose2>& poses);

}  // namespace camnet
