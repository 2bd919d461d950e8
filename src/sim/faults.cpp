#include "camnet/sim/faults.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

#include "camnet/target/target_model.h"

namespace camnet {
namespace {

bool IsFraction(double f) { return f >= 0.0 && f <= 1.0; }

// Its own stream of the image's seed, so outliers never change the pixel noise.
constexpr std::uint64_t kOutlierSalt = 0x6f75746c69657273ull;

}  // namespace

bool FaultOptions::Any() const {
  return wrong_tag_id_fraction > 0.0 || corrupted_corner_fraction > 0.0 || !camera_moves.empty() ||
         !image_gaps.empty() || !clock_jumps.empty();
}

void FaultOptions::Validate() const {
  if (!IsFraction(wrong_tag_id_fraction)) {
    throw std::invalid_argument("faults: wrong_tag_id_fraction must be in [0, 1]");
  }
  if (!IsFraction(corrupted_corner_fraction)) {
    throw std::invalid_argument("faults: corrupted_corner_fraction must be in [0, 1]");
  }
  if (wrong_tag_id_fraction + corrupted_corner_fraction > 1.0) {
    throw std::invalid_argument(
        "faults: wrong_tag_id_fraction + corrupted_corner_fraction must be at most 1");
  }
  if (!(corner_displacement_px > 0.0 && corner_displacement_px <= 1e4)) {
    throw std::invalid_argument("faults: corner_displacement_px must be in (0, 10000]");
  }
  std::set<int> moved;
  for (const CameraMove& m : camera_moves) {
    if (!(m.t_s >= 0.0 && std::isfinite(m.t_s))) {
      throw std::invalid_argument("faults: camera_moves: t_s must be finite and >= 0");
    }
    if (!m.translation_m.allFinite() || !m.rotation_deg.allFinite()) {
      throw std::invalid_argument("faults: camera_moves: non-finite translation or rotation");
    }
    if (m.rotation_deg.norm() >= 180.0) {
      throw std::invalid_argument("faults: camera_moves: rotation_deg must be shorter than 180");
    }
    if (!moved.insert(m.cam).second) {
      throw std::invalid_argument("faults: camera_moves: camera " + std::to_string(m.cam) +
                                  " is moved twice");
    }
  }
  for (const ImageGap& g : image_gaps) {
    if (!(g.begin_s >= 0.0 && g.end_s >= g.begin_s && std::isfinite(g.end_s))) {
      throw std::invalid_argument("faults: image_gaps: need 0 <= begin_s <= end_s (finite)");
    }
  }
  if (clock_jumps.size() > 1) throw std::invalid_argument("faults: at most one clock jump");
  for (const ClockJump& j : clock_jumps) {
    if (!(j.t_s >= 0.0 && std::isfinite(j.t_s) && std::isfinite(j.jump_s) &&
          std::abs(j.jump_s) <= 1e6)) {
      throw std::invalid_argument(
          "faults: clock_jumps: need t_s >= 0 and |jump_s| <= 1e6 (finite)");
    }
  }
}

namespace {

// `corner` moved by `displacement`, reflected back at the image border it would cross (a
// detector reports only corners inside its image), so the distance is kept whenever the
// displacement is less than the image's half size; clamped to the image if it is still out.
Eigen::Vector2d DisplaceInsideImage(const Eigen::Vector2d& corner, Eigen::Vector2d displacement,
                                    const CameraModel& camera) {
  const Eigen::Vector2d low(-0.5, -0.5);
  const Eigen::Vector2d high(camera.width - 0.5, camera.height - 0.5);
  for (int i = 0; i < 2; ++i) {
    const double moved = corner[i] + displacement[i];
    if (moved < low[i] || moved > high[i]) displacement[i] = -displacement[i];
  }
  return (corner + displacement).cwiseMax(low).cwiseMin(high);
}

}  // namespace

int ApplyOutliers(const FaultOptions& faults, const TargetModel& target, const CameraModel& camera,
                  std::uint64_t seed, ImageObservation* observation) {
  if (faults.wrong_tag_id_fraction <= 0.0 && faults.corrupted_corner_fraction <= 0.0) return 0;
  std::mt19937_64 rng(seed ^ kOutlierSalt);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::set<int> shown;
  for (const TagObservation& t : observation->tags) shown.insert(t.tag_id);
  int changed = 0;
  for (TagObservation& tag : observation->tags) {
    const double u = uniform(rng);
    if (u < faults.wrong_tag_id_fraction) {
      // Another tag of the target that this image does not report (a repeated id in one image
      // would be refused by the dataset reader, not be an outlier).
      std::vector<int> candidates;
      for (const TargetTag& t : target.tags()) {
        if (shown.count(t.id) == 0) candidates.push_back(t.id);
      }
      if (candidates.empty()) continue;
      std::uniform_int_distribution<std::size_t> pick(0, candidates.size() - 1);
      tag.tag_id = candidates[pick(rng)];
      shown.insert(tag.tag_id);
      ++changed;
    } else if (u < faults.wrong_tag_id_fraction + faults.corrupted_corner_fraction) {
      for (Eigen::Vector2d& corner : tag.corners) {
        const double angle = 2.0 * std::numbers::pi * uniform(rng);
        corner = DisplaceInsideImage(
            corner,
            faults.corner_displacement_px * Eigen::Vector2d(std::cos(angle), std::sin(angle)),
            camera);
      }
      ++changed;
    }
  }
  // The detector reports tags sorted by id.
  std::sort(observation->tags.begin(), observation->tags.end(),
            [](const TagObservation& a, const TagObservation& b) { return a.tag_id < b.tag_id; });
  return changed;
}

bool ImageMissing(const FaultOptions& faults, int cam, std::int64_t t_ns, std::int64_t start_ns) {
  const double t_s = static_cast<double>(t_ns - start_ns) * 1e-9;
  for (const ImageGap& g : faults.image_gaps) {
    if ((g.cam < 0 || g.cam == cam) && t_s >= g.begin_s && t_s <= g.end_s) return true;
  }
  return false;
}

}  // namespace camnet
