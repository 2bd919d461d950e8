#include "camnet/pipeline/cramer_rao.h"

#include <map>
#include <stdexcept>
#include <string>

#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/pipeline/information_bound.h"

namespace camnet {
namespace {

// The dataset with every odometry increment replaced by the true one: the smoother then weighs
// each step with the model's covariance at the truth, not at the noisy draw.
Dataset WithTrueOdometry(const Dataset& dataset) {
  const std::vector<StampedPose2>& truth = dataset.groundtruth->robot;
  if (truth.size() != dataset.odometry.size()) {
    throw std::invalid_argument("ComputeCramerRaoBound: the ground truth has " +
                                std::to_string(truth.size()) + " robot poses for " +
                                std::to_string(dataset.odometry.size()) +
                                " odometry records; the bound needs one at every record");
  }
  Dataset out = dataset;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (truth[k].t_ns != dataset.odometry[k].t_ns) {
      throw std::invalid_argument("ComputeCramerRaoBound: ground-truth pose " + std::to_string(k) +
                                  " is at " + std::to_string(truth[k].t_ns) +
                                  " ns, its odometry record at " +
                                  std::to_string(dataset.odometry[k].t_ns) + " ns");
    }
    out.odometry[k].increment = k == 0 ? Pose2{} : Between(truth[k - 1].pose, truth[k].pose);
  }
  return out;
}

}  // namespace

CramerRaoBound ComputeCramerRaoBound(const MappingPipeline& pipeline, const Dataset& dataset,
                                     const PreparedRun& prepared, const TargetModel& target,
                                     const SmoothingOptions& options) {
  if (!dataset.groundtruth) {
    throw std::invalid_argument("ComputeCramerRaoBound: dataset " + dataset.name +
                                " has no ground truth");
  }
  options.Validate();
  SmootherOptions smoother_options = options.smoother;
  if (smoother_options.measurements != SmootherMeasurements::kCorners ||
      smoother_options.robot_poses != SmootherRobotPoses::kEveryStep) {
    throw std::invalid_argument(
        "ComputeCramerRaoBound: the bound is taken for the corner problem with every odometry "
        "step a pose (smoother measurements: corners, robot_poses: every_step)");
  }
  if (dataset.pixel_sigma > 0.0) smoother_options.pixel_sigma_px = dataset.pixel_sigma;
  if (smoother_options.intrinsics == SmootherIntrinsics::kFreeWithPrior) {
    smoother_options.intrinsics = SmootherIntrinsics::kFree;  // a prior is not data
  }
  const GroundTruth& truth = *dataset.groundtruth;
  const Dataset noise_free = WithTrueOdometry(dataset);
  const PreparedRun input = options.use_calibration_images
                                ? WithCalibrationImagesMeasured(pipeline, target, prepared)
                                : prepared;

  NetworkSmoother smoother(dataset.initial_pose, Mat3::Zero(), InitialTimeNs(dataset), &target,
                           smoother_options);
  pipeline.Filter(noise_free, input, smoother, "crlb");
  std::map<int, Pose3> cameras;
  std::map<int, CameraModel> intrinsics;
  for (int cam : smoother.Cameras()) {
    const CameraTruth* t = truth.FindCamera(cam);
    if (t == nullptr) {
      throw std::invalid_argument("ComputeCramerRaoBound: camera " + std::to_string(cam) +
                                  " has no ground truth");
    }
    cameras[cam] = t->T_world_cam;
    intrinsics[cam] = t->camera;
  }
  smoother.SetInitialEstimate(truth.robot, cameras, intrinsics);
  std::vector<std::int64_t> times;
  for (const OdometryRecord& record : dataset.odometry) times.push_back(record.t_ns);
  CramerRaoBound bound = InformationBound(smoother, times);
  bound.dataset_name = dataset.name;
  return bound;
}

}  // namespace camnet
