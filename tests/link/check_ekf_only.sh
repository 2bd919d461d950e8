#!/usr/bin/env bash
# Usage: check_ekf_only.sh BINARY. Fails if the EKF-only program pulled in Ceres, OpenCV,
# AprilTag (or glog, which only Ceres brings): no such shared library in ldd, no such symbol.
set -euo pipefail
bin=${1:?binary}
libs=$(ldd "$bin")
if echo "$libs" | grep -Eiq 'opencv|apriltag|ceres|glog|gflags|cholmod|yaml'; then
  echo "the EKF-only program links:"; echo "$libs" | grep -Ei 'opencv|apriltag|ceres|glog|gflags|cholmod|yaml'
  exit 1
fi
if nm -C "$bin" | grep -Eq 'ceres::|cv::|apriltag_|YAML::'; then
  echo "the EKF-only program holds Ceres, OpenCV, AprilTag or yaml-cpp code:"
  nm -C "$bin" | grep -E 'ceres::|cv::|apriltag_|YAML::' | head
  exit 1
fi
"$bin"
echo "ok: the EKF-only program links none of Ceres, OpenCV, AprilTag, yaml-cpp"
