#include "camnet/estimation/smoother/pose_graph_options.h"

#include <stdexcept>
#include <string>

#include "camnet/core/limits.h"

namespace camnet {
namespace {

void CheckPositive(double value, const char* field) {
  // Written so that NaN fails too.
  if (!(value > 0.0)) {
    throw std::invalid_argument(std::string("PoseGraphOptions.") + field + " must be > 0 (got " +
                                std::to_string(value) + ")");
  }
}

}  // namespace

void PoseGraphOptions::Validate() const {
  limits::CheckRange("PoseGraphOptions.max_iterations", max_iterations, 1, limits::kMaxIterations);
  CheckPositive(function_tolerance, "function_tolerance");
  CheckPositive(gradient_tolerance, "gradient_tolerance");
  CheckPositive(parameter_tolerance, "parameter_tolerance");
  solver.Validate();
}

std::string ToString(PoseGraphInitialization initialization) {
  switch (initialization) {
    case PoseGraphInitialization::kChordal:
      return "chordal";
    case PoseGraphInitialization::kOdometry:
      return "odometry";
    case PoseGraphInitialization::kFile:
      return "file";
  }
  return "?";
}

std::string ToString(G2oInformationConvention convention) {
  return convention == G2oInformationConvention::kG2o ? "g2o" : "as_given";
}

PoseGraphInitialization ParsePoseGraphInitialization(const std::string& name) {
  if (name == "chordal") return PoseGraphInitialization::kChordal;
  if (name == "odometry") return PoseGraphInitialization::kOdometry;
  if (name == "file") return PoseGraphInitialization::kFile;
  throw std::invalid_argument("unknown initialization '" + name +
                              "' (expected chordal, odometry or file)");
}

G2oInformationConvention ParseG2oInformationConvention(const std::string& name) {
  if (name == "g2o") return G2oInformationConvention::kG2o;
  if (name == "as_given") return G2oInformationConvention::kAsGiven;
  throw std::invalid_argument("unknown information convention '" + name +
                              "' (expected g2o or as_given)");
}

}  // namespace camnet
