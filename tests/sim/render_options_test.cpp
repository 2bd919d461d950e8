// RenderOptions validation and its YAML form.

#include <gtest/gtest.h>

#include <cmath>

#include <functional>
#include <string>
#include <vector>

#include "camnet/config/config_node.h"
#include "camnet/sim/render_config.h"
#include "camnet/sim/render_options.h"

namespace camnet {
namespace {

TEST(RenderOptions, DefaultsAreValid) { EXPECT_NO_THROW(RenderOptions{}.Validate()); }

TEST(RenderOptions, EachOutOfRangeFieldIsRejectedByName) {
  struct Case {
    const char* field;
    std::function<void(RenderOptions&)> spoil;
  };
  const std::vector<Case> cases = {
      {"supersample", [](RenderOptions& o) { o.supersample = 0; }},
      {"supersample", [](RenderOptions& o) { o.supersample = 9; }},
      {"blur_sigma_px", [](RenderOptions& o) { o.blur_sigma_px = -0.1; }},
      {"noise_sigma", [](RenderOptions& o) { o.noise_sigma = std::nan(""); }},
      {"exposure_min", [](RenderOptions& o) { o.exposure_min = 0.0; }},
      {"exposure_max", [](RenderOptions& o) { o.exposure_max = 0.5; }},
      {"background_texture", [](RenderOptions& o) { o.background_texture = 1.5; }},
      {"plate_margin_m", [](RenderOptions& o) { o.plate_margin_m = -0.001; }},
      {"panel_shading", [](RenderOptions& o) { o.panel_shading = -0.2; }},
      {"white_level", [](RenderOptions& o) { o.white_level = 300.0; }},
      {"black_level", [](RenderOptions& o) { o.black_level = 210.0; }},
      {"plate_level", [](RenderOptions& o) { o.plate_level = -1.0; }},
      {"background_level", [](RenderOptions& o) { o.background_level = 256.0; }},
      {"near_clip_m", [](RenderOptions& o) { o.near_clip_m = 0.0; }},
      {"max_cached_cameras", [](RenderOptions& o) { o.max_cached_cameras = 0; }},
  };
  for (const Case& c : cases) {
    RenderOptions options;
    c.spoil(options);
    try {
      options.Validate();
      ADD_FAILURE() << c.field << ": accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
    }
  }
}

RenderOptions Parse(const std::string& yaml) {
  const ConfigNode root = ConfigNode::LoadString(yaml, "render.yaml");
  return ParseRenderOptions(root["render"]);
}

// The ConfigError message, or "" if parsing succeeded.
std::string ParseError(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RenderConfig, ReadsEveryKey) {
  const RenderOptions o = Parse(R"(render:
  supersample: 4
  blur_sigma_px: 0.7
  noise_sigma: 1.5
  exposure: [0.9, 1.2]
  background_texture: 0.5
  background_seed: 42
  draw_plate_edges: false
  plate_margin_m: 0.01
  panel_shading: 0.1
  levels: {white: 190, black: 30, plate: 80, background: 110}
  near_clip_m: 0.1
  max_cached_cameras: 4
)");
  EXPECT_EQ(o.supersample, 4);
  EXPECT_EQ(o.blur_sigma_px, 0.7);
  EXPECT_EQ(o.noise_sigma, 1.5);
  EXPECT_EQ(o.exposure_min, 0.9);
  EXPECT_EQ(o.exposure_max, 1.2);
  EXPECT_EQ(o.background_texture, 0.5);
  EXPECT_EQ(o.background_seed, 42u);
  EXPECT_FALSE(o.draw_plate_edges);
  EXPECT_EQ(o.plate_margin_m, 0.01);
  EXPECT_EQ(o.panel_shading, 0.1);
  EXPECT_EQ(o.white_level, 190.0);
  EXPECT_EQ(o.black_level, 30.0);
  EXPECT_EQ(o.plate_level, 80.0);
  EXPECT_EQ(o.background_level, 110.0);
  EXPECT_EQ(o.near_clip_m, 0.1);
  EXPECT_EQ(o.max_cached_cameras, 4);
}

TEST(RenderConfig, MissingKeysKeepTheDefaults) {
  const RenderOptions o = Parse("render: {noise_sigma: 0}\n");
  const RenderOptions defaults;
  EXPECT_EQ(o.noise_sigma, 0.0);
  EXPECT_EQ(o.supersample, defaults.supersample);
  EXPECT_EQ(o.white_level, defaults.white_level);
}

TEST(RenderConfig, LevelsAreCheckedAsAPair) {
  // Darker white and black together are fine even though white alone is below the default black.
  const RenderOptions o = Parse("render:\n  levels: {white: 20, black: 10}\n");
  EXPECT_EQ(o.white_level, 20.0);
  EXPECT_EQ(o.black_level, 10.0);
}

TEST(RenderConfig, ErrorsNameTheFileLineAndProblem) {
  EXPECT_NE(ParseError("render:\n  supersampel: 3\n").find("render.yaml:2:"), std::string::npos);
  EXPECT_NE(ParseError("render:\n  supersampel: 3\n").find("supersampel"), std::string::npos);
  const std::string out_of_range = ParseError("render:\n  noise_sigma: 1\n  supersample: 0\n");
  EXPECT_NE(out_of_range.find("render.yaml:3:"), std::string::npos) << out_of_range;
  EXPECT_NE(out_of_range.find("supersample"), std::string::npos) << out_of_range;
  EXPECT_NE(ParseError("render:\n  exposure: [1.2, 1.0]\n").find("render.yaml:2:"),
            std::string::npos);
  EXPECT_NE(ParseError("render:\n  exposure: [1.2]\n").find("render.yaml:2:"), std::string::npos);
  EXPECT_NE(ParseError("render:\n  blur_sigma_px: soft\n").find("render.yaml:2:"),
            std::string::npos);
  EXPECT_NE(ParseError("render:\n  background_seed: -1\n").find("background_seed"),
            std::string::npos);
  EXPECT_NE(ParseError("render:\n  levels: {white: 100, grey: 3}\n").find("grey"),
            std::string::npos);
  EXPECT_NE(ParseError("render: [1, 2]\n").find("render.yaml:1:"), std::string::npos);
}

}  // namespace
}  // namespace camnet
