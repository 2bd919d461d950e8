// `camnet version`: camnet's version and every library's, and whether Ceres
// can use SuiteSparse (the smoother's sparse solvers need it).

#include <ceres/types.h>
#include <ceres/version.h>
#include <spdlog/version.h>
#include <opencv2/core/version.hpp>

#include <Eigen/Core>
#include <iostream>
#include <nlohmann/json.hpp>

#include "camnet/commands.h"

namespace camnet::cli {

void AddVersionCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("version", "Print camnet's and its libraries' versions");
  cmd->callback([] {
    const bool suitesparse = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE);
    std::cout << "camnet        " << CAMNET_VERSION_STRING << "\n"
              << "Eigen         " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "."
              << EIGEN_MINOR_VERSION << "\n"
              << "Ceres         " << CERES_VERSION_STRING
              << (suitesparse ? "  (SuiteSparse: yes)" : "  (SuiteSparse: NO)") << "\n"
              << "OpenCV        " << CV_VERSION << "\n"
              << "AprilTag      " << CAMNET_APRILTAG_VERSION << "\n"
              << "yaml-cpp      " << CAMNET_YAMLCPP_VERSION << "\n"
              << "nlohmann-json " << NLOHMANN_JSON_VERSION_MAJOR << "."
              << NLOHMANN_JSON_VERSION_MINOR << "." << NLOHMANN_JSON_VERSION_PATCH << "\n"
              << "CLI11         " << CLI11_VERSION << "\n"
              << "spdlog        " << SPDLOG_VER_MAJOR << "." << SPDLOG_VER_MINOR << "."
              << SPDLOG_VER_PATCH << "\n";
  });
}

}  // namespace camnet::cli
