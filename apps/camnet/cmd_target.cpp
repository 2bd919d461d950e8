// `camnet target`: summarize a target config, or render one panel as a
// printable PNG at true scale.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include "camnet/commands.h"
#include "camnet/config/config_node.h"
#include "camnet/io/output_guard.h"
#include "camnet/io/png.h"
#include "camnet/target/panel_render.h"
#include "camnet/target/target_config.h"

namespace camnet::cli {
namespace {

struct TargetOptions {
  std::string config;
  int render_panel = -1;
  double dpi = 300.0;
  std::string out;
  bool no_caption = false;
};

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string IdRange(const std::vector<int>& ids) {
  if (ids.empty()) return "none";
  bool consecutive = true;
  for (std::size_t i = 1; i < ids.size(); ++i)
    consecutive = consecutive && ids[i] == ids[i - 1] + 1;
  std::ostringstream out;
  if (consecutive && ids.size() > 1) {
    out << ids.front() << "-" << ids.back();
  } else {
    for (std::size_t i = 0; i < ids.size(); ++i) out << (i ? "," : "") << ids[i];
  }
  return out.str();
}

void PrintSummary(const std::string& config, const TargetModel& target) {
  std::cout << std::fixed;
  std::cout << "target  " << config << "\n"
            << "family  " << target.family() << "\n"
            << "panels  " << target.panels().size()
            << "  (centre in robot frame, m; facing = azimuth of the face normal, 0 = +x "
               "forward, 90 = +y left; elevation above horizontal)\n";
  for (const TargetPanel& panel : target.panels()) {
    const Eigen::Vector3d c = panel.T_robot_panel.translation();
    const Eigen::Vector3d n = panel.T_robot_panel.linear().col(2);
    std::cout << "  " << std::setw(2) << panel.index << "  " << std::left << std::setw(14)
              << panel.name << std::right << std::setprecision(4) << panel.width << " x "
              << panel.height << " m  centre (" << std::setprecision(3) << std::setw(6) << c.x()
              << ", " << std::setw(6) << c.y() << ", " << std::setw(6) << c.z() << ")  facing "
              << std::setprecision(1) << std::setw(6) << std::atan2(n.y(), n.x()) * kRadToDeg
              << " deg  elevation " << std::setw(5)
              << std::asin(std::clamp(n.z(), -1.0, 1.0)) * kRadToDeg << " deg  ids "
              << IdRange(panel.tag_ids) << "\n";
  }
  const auto [lo, hi] = target.ExtentInRobot();
  std::cout << "tags    " << target.NumTags() << "\n"
            << "corners " << target.NumCorners() << "\n"
            << std::setprecision(3) << "extent  x [" << lo.x() << ", " << hi.x() << "]  y ["
            << lo.y() << ", " << hi.y() << "]  z [" << lo.z() << ", " << hi.z()
            << "] m (robot frame, tag corners)\n";
}

int Run(const TargetOptions& options) {
  std::optional<TargetModel> loaded;
  try {
    loaded.emplace(LoadTarget(options.config));
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  const TargetModel& target = *loaded;
  if (options.render_panel < 0) {
    PrintSummary(options.config, target);
    return 0;
  }

  const int num_panels = static_cast<int>(target.panels().size());
  if (options.render_panel >= num_panels) {
    std::cerr << "error: --render-panel " << options.render_panel
              << " out of range: " << options.config << " has panels 0.." << num_panels - 1 << "\n";
    return 1;
  }
  if (options.out.empty()) {
    std::cerr << "error: --render-panel needs --out <file.png>\n";
    return 1;
  }
  try {
    CheckOutputPath(options.out, "--out", {{options.config, "--config"}});
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  const std::filesystem::path out_dir = std::filesystem::path(options.out).parent_path();
  if (!out_dir.empty() && !std::filesystem::is_directory(out_dir)) {
    std::cerr << "error: cannot write " << options.out << ": folder " << out_dir.string()
              << " does not exist\n";
    return 1;
  }
  PanelRenderOptions render_options;
  render_options.caption = !options.no_caption;
  const GrayImage image = RenderPanel(target, options.render_panel, options.dpi, render_options);
  try {
    WritePng(options.out, image);
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  const TargetPanel& panel = target.panels()[options.render_panel];
  const double mm_per_px = 25.4 / options.dpi;
  std::cout << std::fixed << "wrote " << options.out << ": panel " << panel.index << " '"
            << panel.name << "', ids " << IdRange(panel.tag_ids) << ", " << image.width << " x "
            << image.height << " px at " << std::setprecision(0) << options.dpi
            << " dpi = " << std::setprecision(1) << image.width * mm_per_px << " x "
            << image.height * mm_per_px << " mm\n"
            << "print at 100% (actual size, no fit-to-page), then check that a tag's black "
               "square measures "
            << target.FindTag(panel.tag_ids.front())->size * 1e3 << " mm\n";
  return 0;
}

}  // namespace

void AddTargetCommand(CLI::App& app) {
  auto options = std::make_shared<TargetOptions>();
  auto* cmd = app.add_subcommand(
      "target", "Summarize a target config, or render one of its panels as a printable PNG");
  cmd->add_option("-c,--config", options->config, "Target YAML (e.g. config/target_paper.yaml)")
      ->required();
  auto* render = cmd->add_option("--render-panel", options->render_panel,
                                 "Render this panel (0-based index) instead of the summary")
                     ->check(CLI::NonNegativeNumber);
  cmd->add_option("--dpi", options->dpi, "Print resolution of the PNG")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 2400.0))
      ->needs(render);
  cmd->add_option("-o,--out", options->out, "Output PNG for --render-panel")->needs(render);
  cmd->add_flag("--no-caption", options->no_caption, "Leave out the caption line under the tags")
      ->needs(render);
  cmd->callback([options] { SetExitCode(Run(*options)); });
}

}  // namespace camnet::cli
