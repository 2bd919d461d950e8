#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "camnet/config/config_node.h"
#include "camnet/core/limits.h"
#include "camnet/sim/render_config.h"
#include "camnet/sim/scenario.h"
#include "camnet/target/target_config.h"
#include "sim/scenario_parts.h"

namespace camnet {
namespace {

using scenario_parts::ValidateAt;
constexpr double kDegree = std::numbers::pi / 180.0;

void ParseOdometryNoise(const ConfigNode& node, OdometryNoise* noise) {
  node.ExpectMap();
  node.ExpectKeys({"k_d", "k_r", "k_drift"});
  noise->k_d = node.Get<double>("k_d", noise->k_d);
  noise->k_r = node.Get<double>("k_r", noise->k_r);
  noise->k_drift = node.Get<double>("k_drift", noise->k_drift);
  ValidateAt(node, [&] { noise->Validate(); });
}

void ParseObservation(const ConfigNode& node, SimulatorOptions* o) {
  node.ExpectMap();
  node.ExpectKeys({"pixel_sigma", "max_view_angle_deg", "image_margin_px", "min_tag_side_px",
                   "min_tags", "every_n_steps", "max_per_pass"});
  FastObservationOptions& f = o->observation;
  f.pixel_sigma = node.Get<double>("pixel_sigma", f.pixel_sigma);
  f.visibility.max_view_angle_deg =
      node.Get<double>("max_view_angle_deg", f.visibility.max_view_angle_deg);
  f.visibility.image_margin_px = node.Get<double>("image_margin_px", f.visibility.image_margin_px);
  f.visibility.min_tag_side_px = node.Get<double>("min_tag_side_px", f.visibility.min_tag_side_px);
  o->observe.min_tags = node.Get<int>("min_tags", o->observe.min_tags);
  o->observe.every_n_steps = node.Get<int>("every_n_steps", o->observe.every_n_steps);
  o->observe.max_per_pass = node.Get<int>("max_per_pass", o->observe.max_per_pass);
  ValidateAt(node, [&] {
    f.Validate();
    o->observe.Validate();
  });
}

void ParseMotion(const ConfigNode& node, MotionOptions* m) {
  node.ExpectMap();
  node.ExpectKeys({"step_length_m", "speed_mps", "turn_rate_deg_s", "image_interval_s"});
  m->step_length_m = node.Get<double>("step_length_m", m->step_length_m);
  m->speed_mps = node.Get<double>("speed_mps", m->speed_mps);
  m->turn_rate_rad_s = node.Get<double>("turn_rate_deg_s", m->turn_rate_rad_s / kDegree) * kDegree;
  m->image_interval_s = node.Get<double>("image_interval_s", m->image_interval_s);
  ValidateAt(node, [&] { m->Validate(); });
}

void ParseCalibration(const ConfigNode& node, SimulatorOptions* o) {
  node.ExpectMap();
  node.ExpectKeys({"manoeuvre", "images", "images_per_stop", "square_side_m", "translation_span_m",
                   "min_tags_per_panel", "heading_search_step_deg"});
  if (const auto m = node.Optional("manoeuvre")) {
    ValidateAt(*m, [&] { o->calibration_path = ParseLocalPath(m->As<std::string>()); });
  }
  ManoeuvreOptions& c = o->calibration;
  c.num_images = node.Get<int>("images", c.num_images);
  c.images_per_stop = node.Get<int>("images_per_stop", c.images_per_stop);
  c.square_side_m = node.Get<double>("square_side_m", c.square_side_m);
  c.translation_span_m = node.Get<double>("translation_span_m", c.translation_span_m);
  c.min_tags_per_panel = node.Get<int>("min_tags_per_panel", c.min_tags_per_panel);
  c.heading_search_step_deg =
      node.Get<double>("heading_search_step_deg", c.heading_search_step_deg);
  ValidateAt(node, [&] { c.Validate(); });
}

Eigen::Vector2d Point2(const ConfigNode& node) {
  node.Check(node.IsSequence() && node.size() == 2, "expected [x, y]");
  return Eigen::Vector2d(node.at(0).As<double>(), node.at(1).As<double>());
}

Eigen::Vector3d Point3(const ConfigNode& node) {
  node.Check(node.IsSequence() && node.size() == 3, "expected [x, y, z]");
  return Eigen::Vector3d(node.at(0).As<double>(), node.at(1).As<double>(), node.at(2).As<double>());
}

void ParseListedCameras(const ConfigNode& list, const CameraModel& lens, Scenario* s) {
  list.Check(list.IsSequence() && list.size() > 0, "expected a non-empty list of cameras");
  list.Check(list.size() <= static_cast<std::size_t>(limits::kMaxCameras),
             "at most " + std::to_string(limits::kMaxCameras) + " cameras");
  std::set<int> ids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode node = list.at(i);
    node.ExpectMap();
    node.ExpectKeys(
        {"id", "position", "look_at", "roll_deg", "resolution", "intrinsics", "distortion"});
    WorldCamera cam;
    cam.id = node.Get<int>("id");
    node["id"].Check(cam.id >= 0, "camera ids must be >= 0");
    node["id"].Check(ids.insert(cam.id).second, "duplicate camera id " + std::to_string(cam.id));
    const Eigen::Vector3d position = Point3(node["position"]);
    const Eigen::Vector3d look_at = Point3(node["look_at"]);
    ValidateAt(node, [&] {
      cam.T_world_cam = LookAtPose(position, look_at, node.Get<double>("roll_deg", 0.0) * kDegree);
    });
    cam.camera = scenario_parts::ParseLens(node, lens);
    s->cameras.push_back(cam);
  }
  std::sort(s->cameras.begin(), s->cameras.end(),
            [](const WorldCamera& a, const WorldCamera& b) { return a.id < b.id; });
}

void ParseWaypointRoute(const ConfigNode& root, Scenario* s) {
  const auto start = root.GetNumbers("start", 3);
  s->start = Pose2{start[0], start[1], WrapAngle(start[2] * kDegree)};
  const ConfigNode route = root["route"];
  route.ExpectMap();
  route.ExpectKeys({"laps", "waypoints"});
  s->laps = route.Get<int>("laps", 1);
  (route.Has("laps") ? route["laps"] : route)
      .Check(s->laps >= 1 && s->laps <= limits::kMaxLaps,
             "laps must be in [1, " + std::to_string(limits::kMaxLaps) + "]");
  const ConfigNode points = route["waypoints"];
  points.Check(points.IsSequence() && points.size() > 0, "expected a list of [x, y]");
  for (std::size_t i = 0; i < points.size(); ++i) s->lap.push_back(Point2(points.at(i)));
}

}  // namespace

namespace scenario_parts {

CameraModel ParseLens(const ConfigNode& node, const CameraModel& base) {
  CameraModel lens = base;
  if (const auto res = node.Optional("resolution")) {
    const auto wh = res->As<std::vector<int>>();
    res->Check(wh.size() == 2, "expected [width, height]");
    lens.width = wh[0];
    lens.height = wh[1];
  }
  if (node.Has("intrinsics")) {
    const auto k = node.GetNumbers("intrinsics", 4);
    lens.params.head<4>() << k[0], k[1], k[2], k[3];
  }
  if (node.Has("distortion")) {
    const auto d = node.GetNumbers("distortion", 5);
    lens.params.tail<5>() << d[0], d[1], d[2], d[3], d[4];
  }
  ValidateAt(node, [&] { lens.Validate(); });
  return lens;
}

}  // namespace scenario_parts

namespace {

// `yaml` names the document: relative paths in it are relative to its folder.
Scenario ParseScenario(const ConfigNode& root, const std::filesystem::path& yaml) {
  root.ExpectMap();
  root.ExpectKeys({"name", "seed", "target", "odometry_noise", "observation", "motion",
                   "calibration", "world", "camera_defaults", "cameras", "camera_placement",
                   "start", "route", "render", "faults"});
  Scenario s;
  s.source = yaml;
  s.name = root.Get<std::string>("name");
  const auto seed = root.Get<std::int64_t>("seed", 0);
  root["name"].Check(!s.name.empty(), "name must not be empty");
  if (root.Has("seed")) root["seed"].Check(seed >= 0, "seed must be >= 0");
  s.seed = static_cast<std::uint64_t>(seed);

  const ConfigNode target = root["target"];
  s.target_config = yaml.parent_path() / target.As<std::string>();
  target.Check(std::filesystem::is_regular_file(s.target_config),
               "target file '" + s.target_config.string() + "' does not exist");
  const TargetModel target_model = LoadTarget(s.target_config);
  s.inputs = {yaml, s.target_config};
  const auto [lo, hi] = target_model.ExtentInRobot();
  const double centre_height = (lo.z() + hi.z()) / 2;

  if (const auto n = root.Optional("odometry_noise"))
    ParseOdometryNoise(*n, &s.options.odometry_noise);
  if (const auto n = root.Optional("observation")) ParseObservation(*n, &s.options);
  if (const auto n = root.Optional("motion")) ParseMotion(*n, &s.options.motion);
  if (const auto n = root.Optional("calibration")) ParseCalibration(*n, &s.options);
  if (const auto n = root.Optional("render")) s.render = ParseRenderOptions(*n);

  CameraModel lens = DefaultWebcam();
  if (const auto n = root.Optional("camera_defaults")) {
    n->ExpectMap();
    n->ExpectKeys({"resolution", "intrinsics", "distortion"});
    lens = scenario_parts::ParseLens(*n, lens);
  }

  const ConfigNode world = root["world"];
  world.ExpectMap();
  const std::string type = world.Get<std::string>("type");
  if (type == "waypoints") {
    world.ExpectKeys({"type"});
    for (const char* key : {"camera_placement"}) {
      if (root.Has(key)) root[key].Fail(std::string(key) + " applies to generated worlds only");
    }
    ParseListedCameras(root["cameras"], lens, &s);
    ParseWaypointRoute(root, &s);
  } else if (type == "random_graph" || type == "floor_plan") {
    for (const char* key : {"cameras", "start"}) {
      if (root.Has(key)) {
        root[key].Fail(std::string(key) + " is generated for world type '" + type + "'");
      }
    }
    scenario_parts::BuildGeneratedWorld(root, lens, centre_height, &s);
  } else {
    world["type"].Fail("unknown world type '" + type +
                       "' (expected waypoints, random_graph or floor_plan)");
  }
  if (const auto n = root.Optional("faults")) scenario_parts::ParseFaults(*n, &s);
  ValidateAt(root, [&] { s.options.Validate(); });
  return s;
}

}  // namespace

void LoadFaults(const std::filesystem::path& yaml, Scenario* scenario) {
  const ConfigNode root = ConfigNode::LoadFile(yaml);
  scenario->options.faults = FaultOptions{};
  scenario_parts::ParseFaults(root, scenario);
  scenario->inputs.push_back(yaml);
}

Scenario LoadScenario(const std::filesystem::path& yaml) {
  return ParseScenario(ConfigNode::LoadFile(yaml), yaml);
}

Scenario LoadScenarioFromString(const std::string& yaml_text, const std::string& source_name,
                                const std::filesystem::path& base_dir) {
  return ParseScenario(ConfigNode::LoadString(yaml_text, source_name), base_dir / source_name);
}

}  // namespace camnet
