// The online mapping session on the small simulated loop: fed the dataset's events one at a
// time it gives the batch pipeline's preparation and the batch filter's run, bit for bit; its
// camera states follow the run (collecting, then mapped once calibrated); it answers at any
// moment; it refuses time going backwards; and a live smoother re-solves when a camera is
// added and lands near the simulator's truth.

#include "camnet/pipeline/mapping_session.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "camnet/estimation/smoother/network_smoother.h"
#include "camnet/eval/metrics.h"
#include "camnet/pipeline/backend.h"
#include "camnet/pipeline/ekf_ground_truth.h"
#include "camnet/pipeline/pipeline_config.h"
#include "camnet/pipeline/run_mapping.h"
#include "camnet/target/target_config.h"
#include "pipeline_scenario.h"

namespace camnet {
namespace {

// The dataset's events, odometry first at equal times (detections of one time by camera, as
// the pipeline orders them), fed up to (not including) time t_end.
void Replay(const Dataset& dataset, MappingSession* session,
            std::int64_t t_end = std::numeric_limits<std::int64_t>::max(),
            std::int64_t t_begin = std::numeric_limits<std::int64_t>::min()) {
  std::vector<ImageObservation> detections = *dataset.detections;
  std::stable_sort(detections.begin(), detections.end(),
                   [](const ImageObservation& a, const ImageObservation& b) {
                     return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.cam < b.cam;
                   });
  std::size_t next = 0;
  while (next < detections.size() && detections[next].t_ns < t_begin) ++next;
  for (const OdometryRecord& record : dataset.odometry) {
    if (record.t_ns >= t_end) break;
    for (; next < detections.size() && detections[next].t_ns < record.t_ns; ++next) {
      session->AddDetections(detections[next]);
    }
    if (record.t_ns >= t_begin) session->AddOdometry(record);
  }
  for (; next < detections.size() && detections[next].t_ns < t_end; ++next) {
    session->AddDetections(detections[next]);
  }
}

void ExpectSameMap(const MapEstimate& a, const MapEstimate& b) {
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    EXPECT_EQ(a.trajectory[k].t_ns, b.trajectory[k].t_ns);
    EXPECT_EQ(a.trajectory[k].pose.x, b.trajectory[k].pose.x) << "pose " << k;
    EXPECT_EQ(a.trajectory[k].pose.y, b.trajectory[k].pose.y) << "pose " << k;
    EXPECT_EQ(a.trajectory[k].pose.theta, b.trajectory[k].pose.theta) << "pose " << k;
  }
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (std::size_t i = 0; i < a.cameras.size(); ++i) {
    EXPECT_EQ(a.cameras[i].cam, b.cameras[i].cam);
    EXPECT_EQ(a.cameras[i].t_added_ns, b.cameras[i].t_added_ns);
    EXPECT_TRUE(a.cameras[i].T_world_cam.matrix() == b.cameras[i].T_world_cam.matrix());
    EXPECT_TRUE(a.cameras[i].covariance == b.cameras[i].covariance);
  }
}

TEST(MappingSession, ReplayGivesTheBatchPipelinesRunBitForBit) {
  const Dataset& dataset = testing::SmallLoopDataset(1);
  const MappingPipeline pipeline{MappingPipelineOptions{}};
  const TargetModel target = LoadTarget(dataset.target_config);
  const PreparedRun batch = pipeline.Prepare(dataset, {}, target);
  std::unique_ptr<Estimator> ekf = MakeEstimator(Backend::kEkf, dataset, BackendOptions{});
  const MappingRun batch_run = pipeline.Filter(dataset, batch, *ekf, "ekf");

  MappingSession session(SessionSetupOf(dataset, {}), SessionOptions{});
  Replay(dataset, &session);
  const SessionResults online = session.Finish(false);

  ASSERT_EQ(online.prepared.detections.size(), batch.detections.size());
  ASSERT_EQ(online.prepared.measurements.size(), batch.measurements.size());
  for (std::size_t i = 0; i < batch.measurements.size(); ++i) {
    EXPECT_EQ(online.prepared.measurement_detection[i], batch.measurement_detection[i]);
    EXPECT_TRUE(online.prepared.measurements[i].T_cam_robot.matrix() ==
                batch.measurements[i].T_cam_robot.matrix());
    EXPECT_TRUE(online.prepared.measurements[i].covariance == batch.measurements[i].covariance);
    EXPECT_TRUE(online.prepared.measurement_shared_covariance[i] ==
                batch.measurement_shared_covariance[i]);
  }
  EXPECT_EQ(online.prepared.num_before_calibration, batch.num_before_calibration);
  EXPECT_EQ(online.prepared.num_pose_failures, batch.num_pose_failures);
  ASSERT_EQ(online.prepared.calibrations.size(), batch.calibrations.size());
  for (const auto& [cam, c] : batch.calibrations) {
    const CameraCalibrationOutcome& o = online.prepared.calibrations.at(cam);
    EXPECT_EQ(o.calibrated, c.calibrated);
    EXPECT_EQ(o.t_calibrated_ns, c.t_calibrated_ns);
    EXPECT_EQ(o.num_usable_images, c.num_usable_images);
    EXPECT_TRUE(o.result.camera.params == c.result.camera.params);
  }
  EXPECT_EQ(online.ekf.statistics.num_observations, batch_run.statistics.num_observations);
  EXPECT_EQ(online.ekf.statistics.num_delayed_placements,
            batch_run.statistics.num_delayed_placements);
  ExpectSameMap(online.ekf.results.estimate, batch_run.results.estimate);
  ExpectSameMap(*online.ekf.results.dead_reckoning, *batch_run.results.dead_reckoning);
}

TEST(MappingSession, CameraStatesFollowTheRun) {
  const Dataset& dataset = testing::SmallLoopDataset(2);
  MappingSession session(SessionSetupOf(dataset, {}), SessionOptions{});
  EXPECT_FALSE(session.Started());
  EXPECT_THROW(session.Filter(), std::logic_error);
  // Halfway through the first camera's calibration images it is collecting, not mapped.
  const std::vector<ImageObservation>& detections = *dataset.detections;
  const int first_cam = detections.front().cam;
  int seen = 0;
  std::int64_t t_half = 0;
  for (const ImageObservation& d : detections) {
    if (d.cam == first_cam && ++seen == 15) t_half = d.t_ns + 1;
  }
  Replay(dataset, &session, t_half);
  ASSERT_TRUE(session.Started());
  CameraStatus status = session.Camera(first_cam);
  EXPECT_EQ(status.state, CameraState::kCollecting) << status.message;
  EXPECT_EQ(status.num_detections, 15);
  EXPECT_FALSE(session.Filter().HasCamera(first_cam));
  EXPECT_EQ(session.Camera(999).state, CameraState::kUnseen);

  MappingSession full(SessionSetupOf(dataset, {}), SessionOptions{});
  Replay(dataset, &full);
  for (const CameraStatus& c : full.Cameras()) {
    EXPECT_EQ(c.state, CameraState::kMapped) << "camera " << c.cam << ": " << c.message;
    EXPECT_GT(c.t_calibrated_ns, c.t_first_seen_ns);
    EXPECT_TRUE(full.Filter().HasCamera(c.cam));
  }
  // At any moment the seam answers, here the joint covariance of every camera.
  const std::vector<int> cams = full.Filter().Cameras();
  const Eigen::MatrixXd P = full.Filter().CamerasCovariance(cams);
  EXPECT_EQ(P.rows(), 6 * static_cast<int>(cams.size()));
  EXPECT_GT(P.diagonal().minCoeff(), 0.0);
}

// A muted camera is as if it had not seen the robot: the run equals the batch pipeline's on the
// dataset without its detections from that moment, and each dropped detection is counted.
TEST(MappingSession, AMutedCameraIsAsIfItHadNotSeen) {
  const Dataset& dataset = testing::SmallLoopDataset(1);
  const std::vector<ImageObservation>& detections = *dataset.detections;
  const int cam = detections.front().cam;  // the first camera: measured all along the run
  const std::int64_t t_mute = (dataset.odometry.front().t_ns + dataset.odometry.back().t_ns) / 2;
  MappingSession session(SessionSetupOf(dataset, {}), SessionOptions{});
  Replay(dataset, &session, t_mute);
  session.MuteCameras({cam});
  Replay(dataset, &session, std::numeric_limits<std::int64_t>::max(), t_mute);
  const SessionResults online = session.Finish(false);

  Dataset without = dataset;
  std::vector<ImageObservation> kept;
  int dropped = 0;
  for (const ImageObservation& d : detections) {
    if (d.cam == cam && d.t_ns >= t_mute) {
      ++dropped;
    } else {
      kept.push_back(d);
    }
  }
  without.detections = kept;
  ASSERT_GT(dropped, 0);
  EXPECT_EQ(session.MutedDetections(), dropped);
  EXPECT_EQ(online.run.detections->size(), kept.size());
  const MappingPipeline pipeline{MappingPipelineOptions{}};
  const TargetModel target = LoadTarget(without.target_config);
  const PreparedRun batch = pipeline.Prepare(without, {}, target);
  std::unique_ptr<Estimator> ekf = MakeEstimator(Backend::kEkf, without, BackendOptions{});
  const MappingRun batch_run = pipeline.Filter(without, batch, *ekf, "ekf");
  EXPECT_EQ(online.ekf.statistics.num_observations, batch_run.statistics.num_observations);
  ExpectSameMap(online.ekf.results.estimate, batch_run.results.estimate);

  // Unmuted, it is measured again.
  MappingSession again(SessionSetupOf(dataset, {}), SessionOptions{});
  Replay(dataset, &again, t_mute);
  again.MuteCameras({cam});
  again.MuteCameras({});
  Replay(dataset, &again, std::numeric_limits<std::int64_t>::max(), t_mute);
  EXPECT_EQ(again.MutedDetections(), 0);
  EXPECT_EQ(
      again.Finish(false).ekf.statistics.num_observations,
      RunMapping(dataset, {}, SessionOptions{}, false).session.ekf.statistics.num_observations);
}

TEST(MappingSession, RefusesTimeGoingBackwards) {
  const Dataset& dataset = testing::SmallLoopDataset(1);
  MappingSession session(SessionSetupOf(dataset, {}), SessionOptions{});
  session.AddOdometry(dataset.odometry[0]);
  session.AddOdometry(dataset.odometry[1]);
  EXPECT_THROW(session.AddOdometry(dataset.odometry[0]), std::invalid_argument);
  ImageObservation old;
  old.cam = 0;
  old.t_ns = dataset.odometry[0].t_ns;
  EXPECT_THROW(session.AddDetections(old), std::invalid_argument);
  // What was there stays: the next record in order is still taken.
  EXPECT_NO_THROW(session.AddOdometry(dataset.odometry[2]));
  EXPECT_EQ(session.TimeNs(), dataset.odometry[2].t_ns);
}

TEST(MappingSession, LiveSmootherResolvesOnNewCamerasAndMapsNearTheTruth) {
  const Dataset& dataset = testing::SmallLoopDataset(1);
  SessionOptions options;
  options.live_smoother = true;  // corners, intrinsics free: the offline refinement's settings
  MappingSession session(SessionSetupOf(dataset, {}), options);
  Replay(dataset, &session);
  const Estimator* smoother = session.LiveSmoother();
  ASSERT_NE(smoother, nullptr);
  const std::vector<int> cams = smoother->Cameras();
  ASSERT_EQ(cams.size(), dataset.groundtruth->cameras.size());
  EXPECT_EQ(session.NumResolves(), static_cast<int>(cams.size()));  // one per new camera
  ASSERT_NE(session.LastResolve(), nullptr);
  EXPECT_TRUE(session.LastResolve()->usable) << session.LastResolve()->message;
  // The last re-solve saw every camera: each is within 5 sigma of the truth in position.
  session.RequestSolve();
  for (int cam : cams) {
    const Vec3 error = smoother->CameraPose(cam).translation() -
                       dataset.groundtruth->FindCamera(cam)->T_world_cam.translation();
    const Mat3 P = smoother->CameraCovariance(cam).topLeftCorner<3, 3>();
    EXPECT_LT(std::sqrt(error.dot(P.ldlt().solve(error))), 5.0) << "camera " << cam;
  }
  // The calibration images stay out of the live smoother, so its free intrinsics carry the
  // calibration's covariance as a prior: later views can only add information, and each
  // camera's intrinsics covariance is at most the calibration's (in the Loewner order). Without
  // the prior they rest on the few views after the calibration alone, and come out less certain.
  const auto* network = dynamic_cast<const NetworkSmoother*>(smoother);
  ASSERT_NE(network, nullptr);
  for (int cam : cams) {
    const IntrinsicsCovariance prior = session.Calibration(cam)->intrinsics_covariance;
    const IntrinsicsCovariance posterior = network->IntrinsicsCovarianceOf(cam);
    const double scale = prior.diagonal().maxCoeff();
    const Eigen::SelfAdjointEigenSolver<IntrinsicsCovariance> gain(prior - posterior);
    EXPECT_GT(gain.eigenvalues()(0), -1e-9 * scale) << "camera " << cam;
    EXPECT_LT(posterior(0, 0), prior(0, 0)) << "camera " << cam;  // fx: the views did add
  }
}

// RunMapping is the replay, and two mappings in one process give the same bits: nothing may
// depend on what the first left on the heap (the calibration's covariance once did, through
// SuiteSparse and the system BLAS).
TEST(MappingSession, RunMappingIsTheReplay) {
  const Dataset& dataset = testing::SmallLoopDataset(3);
  const MappingOutcome outcome = RunMapping(dataset, {}, SessionOptions{}, false);
  MappingSession session(SessionSetupOf(dataset, {}), SessionOptions{});
  Replay(dataset, &session);
  const SessionResults replayed = session.Finish(false);
  for (const auto& [cam, c] : outcome.session.prepared.calibrations) {
    EXPECT_TRUE(c.result.intrinsics_covariance ==
                replayed.prepared.calibrations.at(cam).result.intrinsics_covariance)
        << "camera " << cam;
  }
  ASSERT_EQ(outcome.session.prepared.measurements.size(), replayed.prepared.measurements.size());
  for (std::size_t i = 0; i < replayed.prepared.measurements.size(); ++i) {
    EXPECT_TRUE(outcome.session.prepared.measurements[i].covariance ==
                replayed.prepared.measurements[i].covariance)
        << "measurement " << i;
  }
  ExpectSameMap(outcome.session.ekf.results.estimate, replayed.ekf.results.estimate);
  EXPECT_FALSE(outcome.session.smoother.has_value());
}

// The smoother's refinement too: two of the same run in one process give the same bits, with
// the heap rearranged in between (its marginals once ordered the variables by address).
TEST(MappingSession, TwoSmootherRefinementsInOneProcessGiveTheSameBits) {
  const Dataset& dataset = testing::SmallLoopDataset(3);
  const MappingOutcome first = RunMapping(dataset, {}, SessionOptions{}, true);
  std::vector<std::vector<double>> clutter;  // blocks of assorted sizes left on the heap
  for (int i = 0; i < 2000; ++i) clutter.emplace_back(1 + (i * 37) % 23);
  const MappingOutcome second = RunMapping(dataset, {}, SessionOptions{}, true);
  ASSERT_TRUE(first.session.smoother.has_value() && second.session.smoother.has_value());
  ASSERT_TRUE(first.session.smoother->summary.covariance_ok);
  EXPECT_EQ(first.session.smoother->chosen_start, second.session.smoother->chosen_start);
  ExpectSameMap(first.session.smoother->run.results.estimate,
                second.session.smoother->run.results.estimate);
}

// The ideal EKF (EkfOptions::truth_jacobians) in the session: it needs the true state
// (SessionOptions::ekf_truth), which RunMapping takes from the dataset's ground truth when not
// given; the session's filter is then the batch one given the same truth, and not the
// first-estimate filter.
TEST(MappingSession, TheIdealEkfIsGivenTheTruth) {
  const Dataset& dataset = testing::SmallLoopDataset(1);
  SessionOptions ideal;
  ideal.config.ekf = WithEkfJacobians(ideal.config.ekf, "truth");
  EXPECT_THROW(MappingSession(SessionSetupOf(dataset, {}), ideal), std::invalid_argument);
  Dataset no_truth = dataset;
  no_truth.groundtruth.reset();
  EXPECT_THROW(RunMapping(no_truth, {}, ideal, false), std::invalid_argument);

  const MappingOutcome outcome = RunMapping(dataset, {}, ideal, false);
  SessionOptions given = ideal;
  given.ekf_truth = EkfTruthFromGroundTruth(*dataset.groundtruth);
  MappingSession session(SessionSetupOf(dataset, {}), given);
  Replay(dataset, &session);
  ExpectSameMap(outcome.session.ekf.results.estimate, session.Finish(false).ekf.results.estimate);

  const MappingPipeline pipeline{MappingPipelineOptions{}};
  const TargetModel target = LoadTarget(dataset.target_config);
  const PreparedRun batch = pipeline.Prepare(dataset, {}, target);
  std::unique_ptr<Estimator> ekf =
      MakeEstimator(Backend::kEkf, dataset, BackendOptions{ideal.config.ekf});
  ExpectSameMap(outcome.session.ekf.results.estimate,
                pipeline.Filter(dataset, batch, *ekf, "ekf").results.estimate);

  const MappingOutcome first_estimate = RunMapping(dataset, {}, SessionOptions{}, false);
  ASSERT_EQ(first_estimate.session.ekf.results.estimate.cameras.size(),
            outcome.session.ekf.results.estimate.cameras.size());
  double largest = 0.0;
  for (std::size_t i = 0; i < outcome.session.ekf.results.estimate.cameras.size(); ++i) {
    const CameraPoseEstimate& a = outcome.session.ekf.results.estimate.cameras[i];
    const CameraPoseEstimate& b = first_estimate.session.ekf.results.estimate.cameras[i];
    largest = std::max(largest, (a.covariance - b.covariance).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(largest, 0.0);
}

}  // namespace
}  // namespace camnet
