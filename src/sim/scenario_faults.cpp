// The scenario's `faults:` section (camnet/sim/faults.h):
//
//   faults:
//     wrong_tag_id_fraction: 0.025      # of the tags calibrated cameras report
//     corrupted_corner_fraction: 0.025
//     corner_displacement_px: 30
//     camera_moves: [{cam: 2, t_s: 800, translation_m: [0.2, 0, 0], rotation_deg: [0, 0, 0]}]
//     image_gaps: [{cam: -1, begin_s: 100, end_s: 130}]     # cam -1: every camera
//     clock_jump: {t_s: 200, jump_s: 5}                     # odometry stamps only

#include <set>
#include <string>

#include "camnet/sim/faults.h"
#include "sim/scenario_parts.h"

namespace camnet::scenario_parts {
namespace {

Eigen::Vector3d Vector3(const ConfigNode& node, const std::string& key) {
  if (!node.Has(key)) return Eigen::Vector3d::Zero();
  const auto v = node.GetNumbers(key, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

}  // namespace

void ParseFaults(const ConfigNode& node, Scenario* s) {
  node.ExpectMap();
  node.ExpectKeys({"wrong_tag_id_fraction", "corrupted_corner_fraction", "corner_displacement_px",
                   "camera_moves", "image_gaps", "clock_jump"});
  FaultOptions& f = s->options.faults;
  f.wrong_tag_id_fraction = node.Get<double>("wrong_tag_id_fraction", 0.0);
  f.corrupted_corner_fraction = node.Get<double>("corrupted_corner_fraction", 0.0);
  f.corner_displacement_px = node.Get<double>("corner_displacement_px", f.corner_displacement_px);
  std::set<int> cams;
  for (const WorldCamera& c : s->cameras) cams.insert(c.id);
  if (const auto moves = node.Optional("camera_moves")) {
    moves->Check(moves->IsSequence(), "expected a list of {cam, t_s, translation_m, rotation_deg}");
    for (std::size_t i = 0; i < moves->size(); ++i) {
      const ConfigNode m = moves->at(i);
      m.ExpectMap();
      m.ExpectKeys({"cam", "t_s", "translation_m", "rotation_deg"});
      CameraMove move;
      move.cam = m.Get<int>("cam");
      m["cam"].Check(cams.count(move.cam) == 1,
                     "camera " + std::to_string(move.cam) + " is not in the world");
      move.t_s = m.Get<double>("t_s");
      move.translation_m = Vector3(m, "translation_m");
      move.rotation_deg = Vector3(m, "rotation_deg");
      f.camera_moves.push_back(move);
    }
  }
  if (const auto gaps = node.Optional("image_gaps")) {
    gaps->Check(gaps->IsSequence(), "expected a list of {cam, begin_s, end_s}");
    for (std::size_t i = 0; i < gaps->size(); ++i) {
      const ConfigNode g = gaps->at(i);
      g.ExpectMap();
      g.ExpectKeys({"cam", "begin_s", "end_s"});
      ImageGap gap;
      gap.cam = g.Get<int>("cam", -1);
      if (g.Has("cam")) {
        g["cam"].Check(gap.cam == -1 || cams.count(gap.cam) == 1,
                       "camera " + std::to_string(gap.cam) + " is not in the world (-1: all)");
      }
      gap.begin_s = g.Get<double>("begin_s");
      gap.end_s = g.Get<double>("end_s");
      f.image_gaps.push_back(gap);
    }
  }
  if (const auto jump = node.Optional("clock_jump")) {
    jump->ExpectMap();
    jump->ExpectKeys({"t_s", "jump_s"});
    f.clock_jumps.push_back({jump->Get<double>("t_s"), jump->Get<double>("jump_s")});
  }
  ValidateAt(node, [&] { f.Validate(); });
}

}  // namespace camnet::scenario_parts
