#pragma once
// The paper's five local calibration paths (Rekleitis et al. 2006, Sec. 4,
// Table 1) as step generators in front of one camera. Each starts and ends
// at the robot's current pose (so a route continues unchanged) and says after
// which steps the robot stands still and takes how many images.
//
//   stationary               turn to the best heading, take every image there
//   one_panel_translation    a single panel faces the camera; drive back and
//                            forth along the robot's x axis (parallel planes:
//                            degenerate for Zhang's method, on purpose)
//   multi_panel_translation  the same with two panels in view
//   rotation                 turn in place in 90 deg steps; at each heading
//                            that shows two panels take images_per_stop images
//   square                   drive a square_side_m square with 90 deg turns,
//                            one image at each corner that shows two panels
//
// Headings are chosen by evaluating the visibility model at candidate poses
// (the planner knows where the camera is, as in the paper's experiments).

#include <string>
#include <vector>

#include "camnet/geometry/pose2.h"
#include "camnet/world/visibility.h"
#include "camnet/world/world_camera.h"

namespace camnet {

enum class LocalPath {
  kStationary,
  kOnePanelTranslation,
  kMultiPanelTranslation,
  kRotationOnly,
  kSquare,
};

// "stationary", "one_panel_translation", "multi_panel_translation",
// "rotation", "square".
const char* LocalPathName(LocalPath path);
// Inverse of LocalPathName; throws std::invalid_argument listing the names.
LocalPath ParseLocalPath(const std::string& name);

struct ManoeuvreOptions {
  int num_images = 30;                   // images the manoeuvre takes, >= 1
  int images_per_stop = 4;               // rotation: images at each 90 deg stop, >= 1
  double square_side_m = 0.08;           // square: side length, > 0
  double translation_span_m = 0.6;       // translations: total back-and-forth span, > 0
  int min_tags_per_panel = 4;            // a panel counts as seen with this many visible tags, >= 1
  double heading_search_step_deg = 5.0;  // resolution of the heading search, in (0, 90]

  void Validate() const;  // std::invalid_argument naming the field
};

struct ManoeuvreStep {
  Pose2 increment;  // rotate-then-translate, in the previous robot frame
  int images = 0;   // images taken after the step, standing still
};

struct Manoeuvre {
  LocalPath path = LocalPath::kRotationOnly;
  std::vector<ManoeuvreStep> steps;
  int num_images = 0;  // sum of steps[i].images
};

// Plans `path` for `camera` with the robot at `T_world_start`. Throws
// std::runtime_error naming the camera when no heading shows the target
// (with at least min_tags_per_panel tags of some panel) from this pose.
Manoeuvre PlanManoeuvre(LocalPath path, const Pose2& T_world_start, const WorldCamera& camera,
                        const VisibilityModel& visibility, const ManoeuvreOptions& options);

}  // namespace camnet
