#include "camnet/target/target_config.h"

#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <vector>

#include "camnet/config/config_node.h"
#include "target/panel_geometry.h"
#include "target/tag_family.h"

namespace camnet {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// A parsed tag with the config nodes to blame: `node` for its placement,
// `id_node` for its id.
struct ParsedTag {
  TargetTag tag;
  ConfigNode node;
  ConfigNode id_node;
};

// A parsed panel with the node to blame for its pose and name.
struct ParsedPanel {
  TargetPanel panel;
  ConfigNode node;
  ConfigNode name_node;
  std::vector<ParsedTag> tags;
};

double PositiveNumber(const ConfigNode& parent, const std::string& key) {
  const ConfigNode node = parent[key];
  const double value = node.As<double>();
  node.Check(value > 0, "must be positive, got " + std::to_string(value));
  return value;
}

double NonNegativeNumber(const ConfigNode& parent, const std::string& key, double fallback) {
  const auto node = parent.Optional(key);
  if (!node) return fallback;
  const double value = node->As<double>();
  node->Check(value >= 0, "must not be negative, got " + std::to_string(value));
  return value;
}

int CountAtLeastOne(const ConfigNode& parent, const std::string& key) {
  const ConfigNode node = parent[key];
  const int value = node.As<int>();
  node.Check(value >= 1, "must be at least 1, got " + std::to_string(value));
  // No family has more than a few thousand codes (tag36h11: 587); the cap stops a typo from
  // expanding into billions of tags before the id check.
  node.Check(value <= 1000, "must be at most 1000, got " + std::to_string(value));
  return value;
}

Eigen::Vector2d Vector2(const ConfigNode& parent, const std::string& key) {
  const auto v = parent.GetNumbers(key, 2);
  return {v[0], v[1]};
}

// A rows x cols grid centred at `center` (panel frame), ids in reading order
// (left to right, then top to bottom as printed) from `first_id`.
std::vector<ParsedTag> ExpandGrid(const ConfigNode& grid, int panel_index, int first_id,
                                  const ConfigNode& id_node) {
  const int rows = CountAtLeastOne(grid, "rows");
  const int cols = CountAtLeastOne(grid, "cols");
  const double tag_size = PositiveNumber(grid, "tag_size");
  const double gap = NonNegativeNumber(grid, "gap", 0.0);
  const Eigen::Vector2d center =
      grid.Has("center") ? Vector2(grid, "center") : Eigen::Vector2d::Zero();
  const double pitch = tag_size + gap;
  std::vector<ParsedTag> tags;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const Eigen::Vector2d center_panel =
          center + pitch * Eigen::Vector2d(c - (cols - 1) / 2.0, (rows - 1) / 2.0 - r);
      tags.push_back({MakeTargetTag(first_id + r * cols + c, panel_index, center_panel, tag_size),
                      grid, id_node});
    }
  }
  return tags;
}

std::vector<ParsedTag> ParseTags(const ConfigNode& node, int panel_index) {
  if (node.IsMap()) {
    node.ExpectKeys({"grid"});
    const ConfigNode grid = node["grid"];
    grid.ExpectKeys({"rows", "cols", "tag_size", "gap", "first_id", "center"});
    const ConfigNode id_node = grid["first_id"];
    return ExpandGrid(grid, panel_index, id_node.As<int>(), id_node);
  }
  node.Check(node.IsSequence(), "expected a list of tags or a mapping {grid: ...}");
  node.Check(node.size() > 0, "expected at least one tag");
  std::vector<ParsedTag> tags;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const ConfigNode entry = node.at(i);
    entry.ExpectKeys({"id", "center", "size"});
    const ConfigNode id_node = entry["id"];
    tags.push_back({MakeTargetTag(id_node.As<int>(), panel_index, Vector2(entry, "center"),
                                  PositiveNumber(entry, "size")),
                    entry, id_node});
  }
  return tags;
}

Eigen::Isometry3d ParsePose(const ConfigNode& pose) {
  pose.ExpectKeys({"xyz", "rpy_deg", "facing_yaw_deg"});
  const auto xyz = pose.GetNumbers("xyz", 3);
  const bool has_rpy = pose.Has("rpy_deg");
  const bool has_yaw = pose.Has("facing_yaw_deg");
  pose.Check(has_rpy != has_yaw, "give exactly one of 'rpy_deg' or 'facing_yaw_deg'");
  Eigen::Isometry3d T_robot_panel = Eigen::Isometry3d::Identity();
  if (has_rpy) {
    const auto rpy = pose.GetNumbers("rpy_deg", 3);
    T_robot_panel.linear() =
        internal::RotationFromRollPitchYaw(rpy[0] * kDegree, rpy[1] * kDegree, rpy[2] * kDegree);
  } else {
    T_robot_panel.linear() =
        internal::VerticalPanelRotation(pose.Get<double>("facing_yaw_deg") * kDegree);
  }
  T_robot_panel.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  return T_robot_panel;
}

void ParsePanels(const ConfigNode& list, std::vector<ParsedPanel>& out) {
  list.Check(list.IsSequence(), "expected a list of panels");
  list.Check(list.size() > 0, "expected at least one panel");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode node = list.at(i);
    node.ExpectKeys({"name", "size", "pose", "tags"});
    const int index = static_cast<int>(out.size());
    TargetPanel panel;
    panel.index = index;
    const auto name_node = node.Optional("name");
    panel.name = name_node ? name_node->As<std::string>() : "panel" + std::to_string(index);
    if (name_node) name_node->Check(!panel.name.empty(), "panel name must not be empty");
    const ConfigNode size = node["size"];
    const auto wh = node.GetNumbers("size", 2);
    size.Check(wh[0] > 0 && wh[1] > 0, "width and height must be positive");
    panel.width = wh[0];
    panel.height = wh[1];
    panel.T_robot_panel = ParsePose(node["pose"]);
    out.push_back({panel, node, name_node ? *name_node : node, ParseTags(node["tags"], index)});
  }
}

// The compact form: vertical plates meeting on one vertical axis, each carrying
// a panel on both faces (see config/target_paper.yaml).
void ParsePlates(const ConfigNode& plates, std::vector<ParsedPanel>& out) {
  plates.ExpectKeys({"axis_xy", "azimuths_deg", "thickness", "inner_gap", "bottom_z", "panel_size",
                     "first_id", "grid"});
  const Eigen::Vector2d axis_xy =
      plates.Has("axis_xy") ? Vector2(plates, "axis_xy") : Eigen::Vector2d::Zero();
  const ConfigNode azimuths = plates["azimuths_deg"];
  const auto azimuths_deg = azimuths.As<std::vector<double>>();
  azimuths.Check(!azimuths_deg.empty(), "expected at least one plate azimuth");
  // Zero thickness would put a plate's two panels in one plane.
  const double thickness = PositiveNumber(plates, "thickness");
  const double inner_gap = NonNegativeNumber(plates, "inner_gap", 0.0);
  const double bottom_z = plates.Get<double>("bottom_z");
  const ConfigNode size = plates["panel_size"];
  const auto wh = plates.GetNumbers("panel_size", 2);
  size.Check(wh[0] > 0 && wh[1] > 0, "width and height must be positive");
  const auto first_id_node = plates.Optional("first_id");
  const int first_id = first_id_node ? first_id_node->As<int>() : 0;
  const ConfigNode grid = plates["grid"];
  grid.ExpectKeys({"rows", "cols", "tag_size", "gap", "center"});
  const int tags_per_panel = grid.Get<int>("rows") * grid.Get<int>("cols");

  for (std::size_t i = 0; i < azimuths_deg.size(); ++i) {
    const double azimuth = azimuths_deg[i] * kDegree;
    const Eigen::Vector3d radial(std::cos(azimuth), std::sin(azimuth), 0.0);
    for (const int side : {+1, -1}) {
      const int index = static_cast<int>(out.size());
      const double facing_yaw = azimuth + side * std::numbers::pi / 2;
      TargetPanel panel;
      panel.index = index;
      panel.name = "plate" + std::to_string(i) + (side > 0 ? "_ccw" : "_cw");
      panel.width = wh[0];
      panel.height = wh[1];
      panel.T_robot_panel.linear() = internal::VerticalPanelRotation(facing_yaw);
      const Eigen::Vector3d normal = panel.T_robot_panel.linear().col(2);
      panel.T_robot_panel.translation() =
          Eigen::Vector3d(axis_xy.x(), axis_xy.y(), bottom_z) + (inner_gap + wh[0] / 2) * radial +
          (thickness / 2) * normal + Eigen::Vector3d(0, 0, wh[1] / 2);
      const int panel_first_id = first_id + index * tags_per_panel;
      out.push_back(
          {panel, azimuths.at(i), azimuths.at(i),
           ExpandGrid(grid, index, panel_first_id, first_id_node ? *first_id_node : plates)});
    }
  }
}

// The checks that need the whole target, reported at the offending node.
void CheckTarget(const internal::TagFamilyInfo& family, std::vector<ParsedPanel>& panels) {
  std::map<int, std::string> panel_of_id;
  std::map<std::string, std::size_t> panel_of_name;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    ParsedPanel& parsed = panels[k];
    const TargetPanel& panel = parsed.panel;
    const auto [it, fresh] = panel_of_name.emplace(panel.name, k);
    parsed.name_node.Check(fresh, "duplicate panel name '" + panel.name + "' (also panel " +
                                      std::to_string(it->second) + ")");
    for (std::size_t i = 0; i < parsed.tags.size(); ++i) {
      const ParsedTag& tag = parsed.tags[i];
      const int id = tag.tag.id;
      tag.id_node.Check(id >= 0 && id < family.num_codes,
                        "tag id " + std::to_string(id) + " is outside " + family.name + " (0.." +
                            std::to_string(family.num_codes - 1) + ")");
      const auto [where, unique] = panel_of_id.emplace(id, panel.name);
      tag.id_node.Check(unique, "duplicate tag id " + std::to_string(id) + " (already on panel '" +
                                    where->second + "')");
      const double bordered = internal::BorderedTagSize(family, tag.tag.size);
      tag.node.Check(internal::SquareInsideRectangle(tag.tag.center_panel, bordered, panel.width,
                                                     panel.height),
                     "tag " + std::to_string(id) +
                         " (with its white border) extends outside panel '" + panel.name + "' (" +
                         std::to_string(panel.width) + " x " + std::to_string(panel.height) +
                         " m)");
      for (std::size_t j = 0; j < i; ++j) {
        const TargetTag& other = parsed.tags[j].tag;
        tag.node.Check(!internal::SquaresOverlap(tag.tag.center_panel, bordered, other.center_panel,
                                                 internal::BorderedTagSize(family, other.size)),
                       "tag " + std::to_string(id) + " (with its white border) overlaps tag " +
                           std::to_string(other.id) + " on panel '" + panel.name + "'");
      }
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (const auto why = internal::PanelIntersection(panels[j].panel, panel)) {
        parsed.node.Fail("panel '" + panel.name + "' and panel '" + panels[j].panel.name +
                         "' are " + *why);
      }
    }
  }
}

TargetModel BuildTarget(const ConfigNode& root) {
  root.ExpectKeys({"family", "plates", "panels"});
  const ConfigNode family_node = root["family"];
  const std::string family = family_node.As<std::string>();
  const auto info = internal::FindTagFamily(family);
  family_node.Check(info.has_value(), "unsupported tag family '" + family + "' (supported: " +
                                          internal::SupportedTagFamilies() + ")");
  root.Check(root.Has("plates") || root.Has("panels"),
             "expected 'plates' and/or 'panels' to describe the target");

  std::vector<ParsedPanel> parsed;
  if (const auto plates = root.Optional("plates")) ParsePlates(*plates, parsed);
  if (const auto panels = root.Optional("panels")) ParsePanels(*panels, parsed);
  CheckTarget(*info, parsed);

  std::vector<TargetPanel> panels;
  std::vector<TargetTag> tags;
  for (ParsedPanel& p : parsed) {
    for (const ParsedTag& t : p.tags) {
      p.panel.tag_ids.push_back(t.tag.id);
      tags.push_back(t.tag);
    }
    panels.push_back(p.panel);
  }
  try {
    return TargetModel(family, std::move(panels), std::move(tags));
  } catch (const std::invalid_argument& e) {
    // Anything the checks above did not pin to a line.
    root.Fail(e.what());
  }
}

}  // namespace

TargetModel LoadTarget(const std::filesystem::path& yaml_path) {
  return BuildTarget(ConfigNode::LoadFile(yaml_path));
}

TargetModel LoadTargetFromString(const std::string& yaml_text, const std::string& source_name) {
  return BuildTarget(ConfigNode::LoadString(yaml_text, source_name));
}

}  // namespace camnet
