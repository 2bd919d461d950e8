// The odometry model against independent truth: Monte-Carlo statistics of
// sampled paths, numeric Jacobians of the sampling function, and closed-form
// variances of a straight leg.

#include "camnet/odometry/odometry_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace camnet {
namespace {

constexpr double kPi = std::numbers::pi;

// Endpoint covariance of a chain of increments, propagated with the SE(2)
// compose Jacobians (the first-order truth the MC is compared against).
Eigen::Matrix3d PropagateCovariance(const OdometryModel& model, const std::vector<Pose2>& steps,
                                    Pose2* endpoint) {
  Pose2 pose;
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  for (const Pose2& step : steps) {
    const Eigen::Matrix3d Ja = ComposeJacobianLeft(pose, step);
    const Eigen::Matrix3d Jb = ComposeJacobianRight(pose, step);
    P = Ja * P * Ja.transpose() + Jb * model.IncrementCovariance(step) * Jb.transpose();
    pose = Compose(pose, step);
  }
  *endpoint = pose;
  return P;
}

// Error of `p` relative to `nominal`, with the angle wrapped.
Eigen::Vector3d Difference(const Pose2& p, const Pose2& nominal) {
  return Eigen::Vector3d(p.x - nominal.x, p.y - nominal.y, WrapAngle(p.theta - nominal.theta));
}

TEST(OdometryNoise, DefaultsMatchDesignSigmas) {
  const OdometryNoise noise;
  EXPECT_NEAR(std::sqrt(noise.k_d * 1.0), 0.02, 1e-4);                 // 2 cm after 1 m
  EXPECT_NEAR(std::sqrt(noise.k_r * kPi / 2) * 180 / kPi, 2.0, 0.01);  // 2 deg after 90 deg
  EXPECT_NEAR(std::sqrt(noise.k_drift * 1.0) * 180 / kPi, 1.0, 0.01);  // 1 deg after 1 m
}

TEST(OdometryNoise, ValidateRejectsNegativeAndNonFinite) {
  EXPECT_NO_THROW(OdometryNoise{}.Validate());
  EXPECT_NO_THROW((OdometryNoise{0.0, 0.0, 0.0}.Validate()));
  EXPECT_THROW((OdometryNoise{-1e-6, 1e-4, 1e-4}.Validate()), std::invalid_argument);
  EXPECT_THROW((OdometryNoise{1e-4, std::numeric_limits<double>::quiet_NaN(), 1e-4}.Validate()),
               std::invalid_argument);
  EXPECT_THROW((OdometryNoise{1e-4, 1e-4, std::numeric_limits<double>::infinity()}.Validate()),
               std::invalid_argument);
  EXPECT_THROW(OdometryModel(OdometryNoise{-1.0, 0.0, 0.0}), std::invalid_argument);
}

TEST(OdometryModel, TurnAndDistanceRoundTrip) {
  for (double dtheta : {-2.0, -0.3, 0.0, 0.7, 3.0}) {
    for (double d : {-0.4, 0.0, 0.1, 1.5}) {
      double t = 0, r = 0;
      TurnAndDistanceFromIncrement(IncrementFromTurnAndDistance(dtheta, d), &t, &r);
      EXPECT_NEAR(t, dtheta, 1e-15);
      EXPECT_NEAR(r, d, 1e-15);
    }
  }
}

TEST(OdometryModel, ZeroNoiseSampleIsExact) {
  const OdometryModel model(OdometryNoise{0.0, 0.0, 0.0});
  std::mt19937_64 rng(1);
  const Pose2 step = IncrementFromTurnAndDistance(0.4, 0.25);
  const Pose2 s = model.Sample(step, rng);
  EXPECT_DOUBLE_EQ(s.x, step.x);
  EXPECT_DOUBLE_EQ(s.y, step.y);
  EXPECT_DOUBLE_EQ(s.theta, step.theta);
}

TEST(OdometryModel, StationaryStepHasNoNoise) {
  const OdometryModel model(OdometryNoise{});
  EXPECT_TRUE(model.IncrementCovariance(Pose2{}).isZero(0.0));
  std::mt19937_64 rng(2);
  const Pose2 s = model.Sample(Pose2{}, rng);
  EXPECT_EQ(s.x, 0.0);
  EXPECT_EQ(s.y, 0.0);
  EXPECT_EQ(s.theta, 0.0);
}

// The covariance is J Sigma_n J^T: check J against central differences of the
// noise-to-increment map written out independently here.
TEST(OdometryModel, IncrementCovarianceMatchesNumericJacobian) {
  const OdometryNoise noise;
  const OdometryModel model(noise);
  const double dtheta = 0.6;
  const double d = 0.3;
  auto measured = [&](const Eigen::Vector3d& n) {
    const double turn = dtheta + n[0];
    const double dist = d + n[1];
    return Eigen::Vector3d(dist * std::cos(turn), dist * std::sin(turn), turn + n[2]);
  };
  Eigen::Matrix3d J;
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[k] = h;
    J.col(k) = (measured(e) - measured(-e)) / (2 * h);
  }
  const Eigen::Vector3d var(noise.k_r * dtheta, noise.k_d * d, noise.k_drift * d);
  const Eigen::Matrix3d expected = J * var.asDiagonal() * J.transpose();
  const Eigen::Matrix3d actual = model.IncrementCovariance(IncrementFromTurnAndDistance(dtheta, d));
  EXPECT_LT((actual - expected).norm(), 1e-9 * expected.norm());
}

// A 20-step path with turns of both signs: the sample covariance of 20000
// noisy endpoints matches the propagated prediction entry by entry, within 4
// standard errors of a sample covariance (Var(S_ij) = (P_ii P_jj + P_ij^2)/N
// for Gaussian data). The sample mean is not compared: heading noise biases
// the endpoint toward the start at second order (E cos n = 1 - sigma^2/2),
// which first-order propagation does not model; the covariance is taken about
// the sample mean so that bias does not leak into it.
TEST(OdometryModel, MonteCarloEndpointCovarianceMatchesPropagation) {
  const OdometryModel model(OdometryNoise{});
  std::vector<Pose2> steps;
  for (int i = 0; i < 20; ++i) {
    const double turn = (i % 5 == 0) ? ((i % 10 == 0) ? kPi / 2 : -kPi / 3) : 0.05;
    steps.push_back(IncrementFromTurnAndDistance(turn, 0.25));
  }
  Pose2 nominal;
  const Eigen::Matrix3d P = PropagateCovariance(model, steps, &nominal);

  constexpr int kSamples = 20000;
  std::mt19937_64 rng(20240601);
  std::vector<Eigen::Vector3d> errors;
  errors.reserve(kSamples);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int s = 0; s < kSamples; ++s) {
    Pose2 pose;
    for (const Pose2& step : steps) pose = Compose(pose, model.Sample(step, rng));
    errors.push_back(Difference(pose, nominal));
    mean += errors.back();
  }
  mean /= kSamples;
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& e : errors) S += (e - mean) * (e - mean).transpose();
  S /= (kSamples - 1);

  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double se = std::sqrt((P(i, i) * P(j, j) + P(i, j) * P(i, j)) / kSamples);
      EXPECT_NEAR(S(i, j), P(i, j), 4.0 * se) << "entry " << i << "," << j;
    }
  }
}

// A leg = turn by `turn`, then drive `length` straight, split into n steps
// (the first carries the turn). Closed forms in the leg's own frame
// (x along the new heading, y lateral):
//   var(x) = k_d L,  var(theta) = k_r |turn| + k_drift L            (any n)
//   var(y) = k_r |turn| L^2 + k_drift (L/n) sum_{i=1..n} (L - i L/n)^2
//          -> k_r |turn| L^2 + k_drift L^3 / 3  as n -> inf (from below)
// because the drift of step i only bends the n - i steps after it.
struct LegVariances {
  double longitudinal, lateral, heading;
};

LegVariances PropagatedLeg(const OdometryModel& model, double turn, double length, int n) {
  std::vector<Pose2> steps;
  for (int i = 0; i < n; ++i) {
    steps.push_back(IncrementFromTurnAndDistance(i == 0 ? turn : 0.0, length / n));
  }
  Pose2 end;
  const Eigen::Matrix3d P = PropagateCovariance(model, steps, &end);
  // Rotate the position block into the leg frame (heading = turn).
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(-turn).toRotationMatrix();
  const Eigen::Matrix3d Q = R * P * R.transpose();
  return {Q(0, 0), Q(1, 1), Q(2, 2)};
}

TEST(OdometryModel, SplittingALegKeepsLongitudinalAndHeadingVariance) {
  const OdometryNoise noise;
  const OdometryModel model(noise);
  const double turn = 0.8;
  const double length = 3.0;
  const double var_x = noise.k_d * length;
  const double var_theta = noise.k_r * turn + noise.k_drift * length;
  double previous_lateral = 0.0;
  for (int n : {1, 2, 5, 20, 200}) {
    const LegVariances v = PropagatedLeg(model, turn, length, n);
    EXPECT_NEAR(v.longitudinal, var_x, 1e-12 * var_x) << "n = " << n;
    EXPECT_NEAR(v.heading, var_theta, 1e-12 * var_theta) << "n = " << n;
    double drift_sum = 0.0;
    for (int i = 1; i <= n; ++i) drift_sum += std::pow(length - i * length / n, 2);
    const double var_y =
        noise.k_r * turn * length * length + noise.k_drift * (length / n) * drift_sum;
    EXPECT_NEAR(v.lateral, var_y, 1e-12 * var_y) << "n = " << n;
    EXPECT_GE(v.lateral, previous_lateral) << "lateral variance grows toward its limit";
    previous_lateral = v.lateral;
  }
  const double limit =
      noise.k_r * turn * length * length + noise.k_drift * std::pow(length, 3) / 3.0;
  const LegVariances fine = PropagatedLeg(model, turn, length, 2000);
  EXPECT_LT(fine.lateral, limit);
  EXPECT_NEAR(fine.lateral, limit, 1e-3 * limit);
}

// The same invariance seen by sampling: a 2 m leg in 2 and in 20 steps has the
// same along-track and heading spread (within 5 % at 40000 samples, ~3.5
// standard errors of a variance).
TEST(OdometryModel, SplittingALegMonteCarlo) {
  const OdometryModel model(OdometryNoise{});
  auto sample_leg = [&](int n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    constexpr int kSamples = 40000;
    double sxx = 0, stt = 0;
    for (int s = 0; s < kSamples; ++s) {
      Pose2 pose;
      for (int i = 0; i < n; ++i) {
        pose = Compose(pose, model.Sample(IncrementFromTurnAndDistance(0.0, 2.0 / n), rng));
      }
      sxx += (pose.x - 2.0) * (pose.x - 2.0);
      stt += pose.theta * pose.theta;
    }
    return std::pair<double, double>(sxx / kSamples, stt / kSamples);
  };
  const auto coarse = sample_leg(2, 7);
  const auto fine = sample_leg(20, 8);
  const OdometryNoise noise;
  EXPECT_NEAR(coarse.first, noise.k_d * 2.0, 0.05 * noise.k_d * 2.0);
  EXPECT_NEAR(fine.first, noise.k_d * 2.0, 0.05 * noise.k_d * 2.0);
  EXPECT_NEAR(coarse.second, noise.k_drift * 2.0, 0.05 * noise.k_drift * 2.0);
  EXPECT_NEAR(fine.second, noise.k_drift * 2.0, 0.05 * noise.k_drift * 2.0);
}

TEST(OdometryModel, SameSeedSameSamples) {
  const OdometryModel model(OdometryNoise{});
  std::mt19937_64 a(99), b(99);
  const Pose2 step = IncrementFromTurnAndDistance(0.3, 0.2);
  for (int i = 0; i < 100; ++i) {
    const Pose2 sa = model.Sample(step, a);
    const Pose2 sb = model.Sample(step, b);
    ASSERT_EQ(sa.x, sb.x);
    ASSERT_EQ(sa.y, sb.y);
    ASSERT_EQ(sa.theta, sb.theta);
  }
}

}  // namespace
}  // namespace camnet
