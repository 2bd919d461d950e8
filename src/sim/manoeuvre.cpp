#include "camnet/sim/manoeuvre.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

#include "camnet/core/limits.h"
#include "camnet/odometry/odometry_model.h"

namespace camnet {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kQuarter = std::numbers::pi / 2.0;

struct ViewScore {
  int panels = 0;  // panels with >= min_tags_per_panel visible tags
  int tags = 0;    // visible tags
};

ViewScore Score(const VisibilityModel& visibility, const WorldCamera& camera, const Pose2& pose,
                int min_tags_per_panel) {
  const std::vector<ProjectedTag> visible = visibility.Visible(camera, Lift(pose));
  return ViewScore{CountPanelsSeen(visible, min_tags_per_panel), static_cast<int>(visible.size())};
}

Pose2 Turned(const Pose2& p, double dtheta) { return Pose2{p.x, p.y, WrapAngle(p.theta + dtheta)}; }

// The heading offset in [0, range) (search grid) that maximizes `score`, which
// returns a (primary, secondary) pair compared lexicographically.
double BestOffset(double range, double step,
                  const std::function<std::pair<int, int>(double)>& score,
                  std::pair<int, int>* best_score) {
  double best = 0.0;
  *best_score = {-1, -1};
  for (double offset = 0.0; offset < range - 1e-9; offset += step) {
    const auto s = score(offset);
    if (s > *best_score) {
      *best_score = s;
      best = offset;
    }
  }
  return best;
}

[[noreturn]] void NothingVisible(const WorldCamera& camera, LocalPath path) {
  throw std::runtime_error(std::string("PlanManoeuvre(") + LocalPathName(path) + "): camera " +
                           std::to_string(camera.id) +
                           " sees no panel of the target from the robot's position");
}

// Rotation and square share the structure: 90 deg steps (with a translation
// for the square), images where two panels are in view.
Manoeuvre PlanQuarterTurns(LocalPath path, const Pose2& start, const WorldCamera& camera,
                           const VisibilityModel& visibility, const ManoeuvreOptions& o) {
  const double side = path == LocalPath::kSquare ? o.square_side_m : 0.0;
  const int per_stop = path == LocalPath::kSquare ? 1 : o.images_per_stop;
  // The four stop poses of one cycle for a given initial turn.
  auto stops = [&](double offset) {
    std::vector<Pose2> poses;
    Pose2 p = Turned(start, offset);
    for (int k = 0; k < 4; ++k) {
      p = Compose(p, IncrementFromTurnAndDistance(kQuarter, side));
      poses.push_back(p);
    }
    return poses;
  };
  auto cycle_score = [&](double offset) {
    int good = 0;
    int tags = 0;
    for (const Pose2& p : stops(offset)) {
      const ViewScore s = Score(visibility, camera, p, o.min_tags_per_panel);
      if (s.panels >= 2) ++good;
      tags += s.tags;
    }
    return std::pair<int, int>(good, tags);
  };
  std::pair<int, int> best;
  const double offset = BestOffset(kQuarter, o.heading_search_step_deg * kDeg, cycle_score, &best);
  // Without two panels anywhere, fall back to stops showing one.
  const int needed_panels = best.first > 0 ? 2 : 1;
  const std::vector<Pose2> cycle = stops(offset);
  std::vector<bool> take(4);
  int takers = 0;
  for (int k = 0; k < 4; ++k) {
    take[k] = Score(visibility, camera, cycle[k], o.min_tags_per_panel).panels >= needed_panels;
    takers += take[k] ? 1 : 0;
  }
  if (takers == 0) NothingVisible(camera, path);

  Manoeuvre m;
  m.path = path;
  m.steps.push_back({IncrementFromTurnAndDistance(offset, 0.0), 0});
  int k = 0;
  double turned = offset;
  while (m.num_images < o.num_images || (path == LocalPath::kSquare && k % 4 != 0)) {
    ManoeuvreStep step{IncrementFromTurnAndDistance(kQuarter, side), 0};
    if (take[k % 4] && m.num_images < o.num_images) {
      step.images = std::min(per_stop, o.num_images - m.num_images);
      m.num_images += step.images;
    }
    m.steps.push_back(step);
    turned += kQuarter;
    ++k;
  }
  // Back to the start heading (the square is closed, so the position is back too).
  m.steps.push_back({IncrementFromTurnAndDistance(WrapAngle(-turned), 0.0), 0});
  return m;
}

Manoeuvre PlanStationary(const Pose2& start, const WorldCamera& camera,
                         const VisibilityModel& visibility, const ManoeuvreOptions& o) {
  std::pair<int, int> best;
  const double offset = BestOffset(
      2 * std::numbers::pi, o.heading_search_step_deg * kDeg,
      [&](double a) {
        const ViewScore s = Score(visibility, camera, Turned(start, a), o.min_tags_per_panel);
        return std::pair<int, int>(std::min(s.panels, 2), s.tags);
      },
      &best);
  if (best.first <= 0) NothingVisible(camera, LocalPath::kStationary);
  Manoeuvre m;
  m.path = LocalPath::kStationary;
  m.steps.push_back({IncrementFromTurnAndDistance(WrapAngle(offset), 0.0), o.num_images});
  m.steps.push_back({IncrementFromTurnAndDistance(WrapAngle(-offset), 0.0), 0});
  m.num_images = o.num_images;
  return m;
}

Manoeuvre PlanTranslation(LocalPath path, const Pose2& start, const WorldCamera& camera,
                          const VisibilityModel& visibility, const ManoeuvreOptions& o) {
  const int n = o.num_images;
  const double half = o.translation_span_m / 2;
  const double spacing = n > 1 ? o.translation_span_m / (n - 1) : 0.0;
  const bool one_panel = path == LocalPath::kOnePanelTranslation;
  // Score a heading over the whole sweep: every position must keep the wanted
  // number of panels (exactly one with no second panel at all, or two).
  auto sweep_score = [&](double offset) {
    const Pose2 turned = Turned(start, offset);
    int worst = 1 << 20;
    int tags = 0;
    for (int i = 0; i < n; ++i) {
      const Pose2 p = Compose(turned, Pose2{-half + i * spacing, 0.0, 0.0});
      const std::vector<ProjectedTag> visible = visibility.Visible(camera, Lift(p));
      const int strong = CountPanelsSeen(visible, o.min_tags_per_panel);
      const int any = CountPanelsSeen(visible, 1);
      int value = 0;
      if (one_panel) {
        value = (strong >= 1 && any == 1) ? 1 : 0;
      } else {
        value = std::min(strong, 2);
      }
      worst = std::min(worst, value);
      tags += static_cast<int>(visible.size());
    }
    return std::pair<int, int>(worst, tags);
  };
  std::pair<int, int> best;
  const double offset =
      BestOffset(2 * std::numbers::pi, o.heading_search_step_deg * kDeg, sweep_score, &best);
  if (best.first <= 0 && best.second == 0) NothingVisible(camera, path);

  Manoeuvre m;
  m.path = path;
  m.steps.push_back({IncrementFromTurnAndDistance(WrapAngle(offset), 0.0), 0});
  m.steps.push_back({IncrementFromTurnAndDistance(0.0, -half), 1});  // back to one end
  for (int i = 1; i < n; ++i) m.steps.push_back({IncrementFromTurnAndDistance(0.0, spacing), 1});
  m.steps.push_back({IncrementFromTurnAndDistance(0.0, -half), 0});  // back to the centre
  m.steps.push_back({IncrementFromTurnAndDistance(WrapAngle(-offset), 0.0), 0});
  m.num_images = n;
  return m;
}

}  // namespace

const char* LocalPathName(LocalPath path) {
  switch (path) {
    case LocalPath::kStationary:
      return "stationary";
    case LocalPath::kOnePanelTranslation:
      return "one_panel_translation";
    case LocalPath::kMultiPanelTranslation:
      return "multi_panel_translation";
    case LocalPath::kRotationOnly:
      return "rotation";
    case LocalPath::kSquare:
      return "square";
  }
  return "unknown";
}

LocalPath ParseLocalPath(const std::string& name) {
  for (LocalPath p :
       {LocalPath::kStationary, LocalPath::kOnePanelTranslation, LocalPath::kMultiPanelTranslation,
        LocalPath::kRotationOnly, LocalPath::kSquare}) {
    if (name == LocalPathName(p)) return p;
  }
  throw std::invalid_argument("unknown local path '" + name +
                              "' (expected one of: stationary, one_panel_translation, "
                              "multi_panel_translation, rotation, square)");
}

void ManoeuvreOptions::Validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("ManoeuvreOptions: " + what);
  };
  if (num_images < 1 || num_images > limits::kMaxCalibrationImages) {
    fail("num_images must be in [1, " + std::to_string(limits::kMaxCalibrationImages) + "]");
  }
  if (images_per_stop < 1 || images_per_stop > limits::kMaxCalibrationImages) {
    fail("images_per_stop must be in [1, " + std::to_string(limits::kMaxCalibrationImages) + "]");
  }
  if (!(square_side_m > 0.0) || !std::isfinite(square_side_m)) fail("square_side_m must be > 0");
  if (!(translation_span_m > 0.0) || !std::isfinite(translation_span_m)) {
    fail("translation_span_m must be > 0");
  }
  if (min_tags_per_panel < 1) fail("min_tags_per_panel must be >= 1");
  if (!(heading_search_step_deg > 0.0 && heading_search_step_deg <= 90.0)) {
    fail("heading_search_step_deg must be in (0, 90]");
  }
}

Manoeuvre PlanManoeuvre(LocalPath path, const Pose2& T_world_start, const WorldCamera& camera,
                        const VisibilityModel& visibility, const ManoeuvreOptions& options) {
  options.Validate();
  switch (path) {
    case LocalPath::kStationary:
      return PlanStationary(T_world_start, camera, visibility, options);
    case LocalPath::kOnePanelTranslation:
    case LocalPath::kMultiPanelTranslation:
      return PlanTranslation(path, T_world_start, camera, visibility, options);
    case LocalPath::kRotationOnly:
    case LocalPath::kSquare:
      return PlanQuarterTurns(path, T_world_start, camera, visibility, options);
  }
  throw std::invalid_argument("PlanManoeuvre: unknown local path");
}

}  // namespace camnet
