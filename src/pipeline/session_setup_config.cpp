#include "camnet/pipeline/session_setup_config.h"

#include <map>
#include <stdexcept>
#include <string>

#include "camnet/config/config_node.h"
#include "camnet/core/limits.h"
#include "camnet/target/target_config.h"

namespace camnet {
namespace {

ImageSize ParseImageSize(const ConfigNode& node) {
  const std::vector<int> wh = node.As<std::vector<int>>();
  node.Check(wh.size() == 2, "expected [width, height]");
  node.Check(
      wh[0] > 0 && wh[1] > 0 && wh[0] <= limits::kMaxImageSide && wh[1] <= limits::kMaxImageSide,
      "width and height must be in 1.." + std::to_string(limits::kMaxImageSide));
  return ImageSize{wh[0], wh[1]};
}

SessionSetup Parse(const ConfigNode& root, const std::filesystem::path& base_dir) {
  root.ExpectKeys(
      {"name", "target", "initial_pose", "odometry_noise", "pixel_sigma", "image_size", "cameras"});
  SessionSetup setup;
  setup.name = root.Get<std::string>("name", setup.name);
  const ConfigNode target = root["target"];
  std::filesystem::path target_file = target.As<std::string>();
  if (target_file.is_relative()) target_file = base_dir / target_file;
  setup.target = std::make_shared<const TargetModel>(LoadTarget(target_file));
  if (root.Has("initial_pose")) {
    const std::vector<double> p = root.GetNumbers("initial_pose", 3);
    setup.initial_pose = Pose2{p[0], p[1], p[2]};
  }
  if (const auto noise = root.Optional("odometry_noise")) {
    noise->ExpectKeys({"k_d", "k_r", "k_drift"});
    setup.odometry_noise.k_d = noise->Get<double>("k_d", setup.odometry_noise.k_d);
    setup.odometry_noise.k_r = noise->Get<double>("k_r", setup.odometry_noise.k_r);
    setup.odometry_noise.k_drift = noise->Get<double>("k_drift", setup.odometry_noise.k_drift);
    try {
      setup.odometry_noise.Validate();
    } catch (const std::invalid_argument& e) {
      noise->Fail(e.what());
    }
  }
  setup.pixel_sigma = root.Get<double>("pixel_sigma", setup.pixel_sigma);
  root.Check(setup.pixel_sigma > 0.0, "pixel_sigma must be > 0");
  std::optional<ImageSize> default_size;
  if (const auto size = root.Optional("image_size")) default_size = ParseImageSize(*size);
  std::map<int, ImageSize> sizes;
  if (const auto cameras = root.Optional("cameras")) {
    for (std::size_t i = 0; i < cameras->size(); ++i) {
      const ConfigNode c = cameras->at(i);
      c.ExpectKeys({"cam", "image_size"});
      const int cam = c.Get<int>("cam");
      c["cam"].Check(cam >= 0, "cam must be >= 0");
      c["cam"].Check(sizes.count(cam) == 0, "camera " + std::to_string(cam) + " listed twice");
      sizes[cam] = ParseImageSize(c["image_size"]);
    }
  }
  const std::string source = root.SourceName();
  setup.image_size = [sizes, default_size, source](int cam) {
    if (const auto it = sizes.find(cam); it != sizes.end()) return it->second;
    if (default_size) return *default_size;
    throw std::runtime_error("camera " + std::to_string(cam) + ": image size unknown (give " +
                             "image_size in " + source + ", or send its images)");
  };
  return setup;
}

}  // namespace

SessionSetup LoadSessionSetup(const std::filesystem::path& yaml_path) {
  return Parse(ConfigNode::LoadFile(yaml_path), yaml_path.parent_path());
}

SessionSetup LoadSessionSetupFromString(const std::string& yaml_text,
                                        const std::string& source_name,
                                        const std::filesystem::path& base_dir) {
  return Parse(ConfigNode::LoadString(yaml_text, source_name), base_dir);
}

}  // namespace camnet
