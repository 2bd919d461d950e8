#pragma once
// Checks that a results folder and a dataset belong together before `camnet eval` scores one
// against the other (docs/reliability.md): the results must have been computed from this
// dataset (the identity the run recorded, camnet/io/dataset_identity.h, against the dataset's
// own; the names when the results carry no identity), and the dataset's ground truth must
// overlap the estimated trajectory in time.

#include <filesystem>
#include <string>

#include "camnet/io/dataset.h"
#include "camnet/io/results.h"

namespace camnet {

// Throws ConfigError naming both folders when they do not belong together. Returns a warning
// ("" if none): the results carry no dataset identity (written before identities existed, or
// by a live run), so only the names could be compared; or the ground truth covers only part
// of the run.
std::string CheckResultsMatchDataset(const Dataset& dataset,
                                     const std::filesystem::path& dataset_dir,
                                     const MappingResults& results,
                                     const std::filesystem::path& results_dir);

}  // namespace camnet
