#pragma once
// A dataset's identity: a fingerprint of the files a mapping run reads (dataset.yaml,
// target.yaml, odometry.csv, detections.csv and every cam<i>/data.csv, each with its name), so
// a results folder can say which data it was computed from and `camnet eval` can refuse to
// score it against another dataset (docs/reliability.md). The image pixels and the ground
// truth are not in it: the image lists are, and the ground truth is what a run is scored
// against, not what it was computed from.
//
// "fnv1a64:<16 hex digits>": FNV-1a over the bytes (64-bit). It detects a different or an
// edited dataset, not a forger.

#include <filesystem>
#include <string>
#include <vector>

namespace camnet {

// Throws ConfigError "file: cannot open file" if one of the files named in `cameras`' folders
// or the required files is unreadable; detections.csv is hashed when present.
std::string DatasetIdentity(const std::filesystem::path& dataset_dir,
                            const std::vector<int>& cameras);

}  // namespace camnet
