#pragma once
// Synthetic pose graphs with known truth for the pose-graph tests: a robot path with odometry
// edges between consecutive poses and loop closures between poses that come close again, and
// measurements perturbed with a known (non-diagonal) covariance so that the factors' errors at
// the truth are exactly the drawn noise.

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "camnet/geometry/pose2.h"
#include "camnet/geometry/pose3.h"
#include "camnet/geometry/so3.h"
#include "camnet/io/g2o.h"

namespace camnet::testing {

struct Synthetic2d {
  PoseGraph2d truth;  // true poses, noise-free measurements
  PoseGraph2d noisy;  // the same graph with noisy measurements; poses = dead reckoning
};

struct Synthetic3d {
  PoseGraph3d truth;
  PoseGraph3d noisy;
};

// Draws from N(0, Σ) with Σ = L Lᵀ.
template <int N>
Eigen::Matrix<double, N, 1> Gaussian(const Eigen::Matrix<double, N, N>& covariance,
                                     std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, N, 1> z;
  for (int k = 0; k < N; ++k) z[k] = n(rng);
  return Eigen::LLT<Eigen::Matrix<double, N, N>>(covariance).matrixL() * z;
}

// A 1-m-step walk on a grid in the plane that turns ±90° at random, with loop closures to
// every earlier pose (not the previous one) within 1.1 m and a heading difference < 100°.
// The noise of every measurement is n ~ N(0, Σ) on (dx, dy, dθ), so the factors' information
// is Σ⁻¹ (read as given).
inline Synthetic2d MakeSynthetic2d(int num_poses, const Mat3& covariance, std::mt19937_64& rng) {
  Synthetic2d s;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Pose2 pose{0.0, 0.0, 0.0};
  for (int k = 0; k < num_poses; ++k) {
    s.truth.poses[k] = pose;
    const double r = u(rng);
    const double turn = r < 0.2 ? std::numbers::pi / 2 : (r < 0.4 ? -std::numbers::pi / 2 : 0.0);
    pose = Compose(pose, Pose2{0.0, 0.0, turn});
    pose = Compose(pose, Pose2{1.0, 0.0, 0.0});
  }
  const Mat3 information = covariance.inverse();
  const auto add_edge = [&](int i, int j) {
    PoseGraph2dEdge e;
    e.from = i;
    e.to = j;
    e.T_from_to = Between(s.truth.poses[i], s.truth.poses[j]);
    e.information = 0.5 * (information + information.transpose());
    s.truth.edges.push_back(e);
    const Vec3 n = Gaussian<3>(covariance, rng);
    // The factor's error at the truth is Between − z = −n.
    e.T_from_to =
        Pose2{e.T_from_to.x + n[0], e.T_from_to.y + n[1], WrapAngle(e.T_from_to.theta + n[2])};
    s.noisy.edges.push_back(e);
  };
  for (int j = 1; j < num_poses; ++j) {
    add_edge(j - 1, j);
    for (int i = 0; i + 1 < j; ++i) {
      const Pose2 d = Between(s.truth.poses[i], s.truth.poses[j]);
      if (std::hypot(d.x, d.y) < 1.1 && std::abs(d.theta) < 1.75) add_edge(i, j);
    }
  }
  s.noisy.poses[0] = s.truth.poses[0];
  // Dead reckoning along the (noisy) odometry edges, which come first for each j.
  for (const PoseGraph2dEdge& e : s.noisy.edges) {
    if (e.to == e.from + 1) s.noisy.poses[e.to] = Compose(s.noisy.poses[e.from], e.T_from_to);
  }
  return s;
}

// A helix (radius 3 m, ~1 m steps, rising 0.54 m per turn) whose poses' orientations are
// random, with loop closures to earlier poses within 1.5 m (the turns below and above). Each
// measurement is z = T_ij · T(n)⁻¹ with n = (n_t, n_φ) ~ N(0, Σ) and T(n) = (Exp(n_φ), n_t), so
// that the factor's error z⁻¹ T_ij = T(n) is exactly (n_t, n_φ) and its information is Σ⁻¹.
inline Synthetic3d MakeSynthetic3d(int num_poses, const Mat6& covariance, std::mt19937_64& rng) {
  Synthetic3d s;
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int k = 0; k < num_poses; ++k) {
    const double a = 0.35 * k;
    Pose3 T = Pose3::Identity();
    T.translation() = Vec3(3.0 * std::cos(a), 3.0 * std::sin(a), 0.03 * k);
    T.linear() = ExpSO3(Vec3(n01(rng), n01(rng), n01(rng)));
    s.truth.poses[k] = T;
  }
  const Mat6 information = covariance.inverse();
  const auto add_edge = [&](int i, int j) {
    PoseGraph3dEdge e;
    e.from = i;
    e.to = j;
    e.T_from_to = Between(s.truth.poses[i], s.truth.poses[j]);
    e.information = 0.5 * (information + information.transpose());
    s.truth.edges.push_back(e);
    const Vec6 n = Gaussian<6>(covariance, rng);
    Pose3 T_n = Pose3::Identity();
    T_n.linear() = ExpSO3(n.tail<3>());
    T_n.translation() = n.head<3>();
    e.T_from_to = Compose(e.T_from_to, Inverse(T_n));
    s.noisy.edges.push_back(e);
  };
  for (int j = 1; j < num_poses; ++j) {
    add_edge(j - 1, j);
    for (int i = 0; i + 1 < j; ++i) {
      if ((s.truth.poses[i].translation() - s.truth.poses[j].translation()).norm() < 1.5) {
        add_edge(i, j);
      }
    }
  }
  s.noisy.poses[0] = s.truth.poses[0];
  for (const PoseGraph3dEdge& e : s.noisy.edges) {
    if (e.to == e.from + 1) s.noisy.poses[e.to] = Compose(s.noisy.poses[e.from], e.T_from_to);
  }
  return s;
}

// Largest position and rotation differences between two graphs' poses.
inline double MaxPositionError(const PoseGraph2d& a, const PoseGraph2d& b) {
  double m = 0.0;
  for (const auto& [id, p] : a.poses) {
    m = std::max(m, std::hypot(p.x - b.poses.at(id).x, p.y - b.poses.at(id).y));
  }
  return m;
}
inline double MaxHeadingError(const PoseGraph2d& a, const PoseGraph2d& b) {
  double m = 0.0;
  for (const auto& [id, p] : a.poses) {
    m = std::max(m, std::abs(WrapAngle(p.theta - b.poses.at(id).theta)));
  }
  return m;
}
inline double MaxPositionError(const PoseGraph3d& a, const PoseGraph3d& b) {
  double m = 0.0;
  for (const auto& [id, T] : a.poses) {
    m = std::max(m, (T.translation() - b.poses.at(id).translation()).norm());
  }
  return m;
}
inline double MaxRotationError(const PoseGraph3d& a, const PoseGraph3d& b) {
  double m = 0.0;
  for (const auto& [id, T] : a.poses) {
    m = std::max(m, LogSO3(T.linear() * b.poses.at(id).linear().transpose()).norm());
  }
  return m;
}
inline double RmsPositionError(const PoseGraph2d& a, const PoseGraph2d& b) {
  double s = 0.0;
  for (const auto& [id, p] : a.poses) {
    s += std::pow(p.x - b.poses.at(id).x, 2) + std::pow(p.y - b.poses.at(id).y, 2);
  }
  return std::sqrt(s / a.poses.size());
}
inline double RmsPositionError(const PoseGraph3d& a, const PoseGraph3d& b) {
  double s = 0.0;
  for (const auto& [id, T] : a.poses) {
    s += (T.translation() - b.poses.at(id).translation()).squaredNorm();
  }
  return std::sqrt(s / a.poses.size());
}

}  // namespace camnet::testing
