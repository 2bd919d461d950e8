#include "camnet/target/panel_render.h"

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "target/tag_family.h"

namespace camnet {
namespace {

constexpr double kMetresPerInch = 0.0254;
constexpr double kMaxDpi = 2400.0;

struct FamilyDeleter {
  void operator()(apriltag_family_t* family) const { tag36h11_destroy(family); }
};
struct ImageDeleter {
  void operator()(image_u8_t* image) const { image_u8_destroy(image); }
};

std::unique_ptr<apriltag_family_t, FamilyDeleter> CreateFamily(const std::string& name) {
  if (name == "tag36h11")
    return std::unique_ptr<apriltag_family_t, FamilyDeleter>(tag36h11_create());
  throw std::invalid_argument("RenderPanel: unsupported tag family '" + name + "'");
}

// Draws one tag's module pattern (white border included) with its top-left
// corner at (x0, y0) in pixel-edge coordinates (pixel (r, c) covers
// [c, c+1) x [r, r+1)) and modules `module_px` pixels wide.
void DrawTag(const image_u8_t& pattern, double x0, double y0, double module_px, bool exact_edges,
             cv::Mat& page) {
  const int n = pattern.width;
  const double side_px = n * module_px;
  const int u_begin = std::max(0, static_cast<int>(std::floor(x0)));
  const int u_end = std::min(page.cols, static_cast<int>(std::ceil(x0 + side_px)));
  const int v_begin = std::max(0, static_cast<int>(std::floor(y0)));
  const int v_end = std::min(page.rows, static_cast<int>(std::ceil(y0 + side_px)));
  const auto module_value = [&](int row, int col) {
    return static_cast<double>(pattern.buf[row * pattern.stride + col]);
  };
  for (int v = v_begin; v < v_end; ++v) {
    auto* out = page.ptr<std::uint8_t>(v);
    for (int u = u_begin; u < u_end; ++u) {
      if (!exact_edges) {
        const int col = static_cast<int>(std::floor((u + 0.5 - x0) / module_px));
        const int row = static_cast<int>(std::floor((v + 0.5 - y0) / module_px));
        if (col >= 0 && col < n && row >= 0 && row < n) {
          out[u] = static_cast<std::uint8_t>(module_value(row, col));
        }
        continue;
      }
      // Exact area coverage of the pixel by each module it touches; the part
      // outside the tag keeps the page's white.
      const int col_begin = std::max(0, static_cast<int>(std::floor((u - x0) / module_px)));
      const int col_end = std::min(n - 1, static_cast<int>(std::floor((u + 1 - x0) / module_px)));
      const int row_begin = std::max(0, static_cast<int>(std::floor((v - y0) / module_px)));
      const int row_end = std::min(n - 1, static_cast<int>(std::floor((v + 1 - y0) / module_px)));
      double covered = 0.0;
      double value = 0.0;
      for (int row = row_begin; row <= row_end; ++row) {
        const double top = y0 + row * module_px;
        const double dy = std::min(v + 1.0, top + module_px) - std::max<double>(v, top);
        if (dy <= 0) continue;
        for (int col = col_begin; col <= col_end; ++col) {
          const double left = x0 + col * module_px;
          const double dx = std::min(u + 1.0, left + module_px) - std::max<double>(u, left);
          if (dx <= 0) continue;
          covered += dx * dy;
          value += dx * dy * module_value(row, col);
        }
      }
      value += (1.0 - covered) * 255.0;
      out[u] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
    }
  }
}

std::string IdList(std::vector<int> ids) {
  std::sort(ids.begin(), ids.end());
  std::ostringstream out;
  if (ids.size() > 1 && ids.back() - ids.front() + 1 == static_cast<int>(ids.size())) {
    out << ids.front() << "-" << ids.back();
    return out.str();
  }
  for (std::size_t i = 0; i < ids.size(); ++i) out << (i ? "," : "") << ids[i];
  return out.str();
}

// The caption goes in the band between the lowest tag's white border and the
// bottom edge, only if it fits there at a legible size.
void DrawCaption(const TargetModel& target, const TargetPanel& panel, double px_per_m,
                 cv::Mat& page) {
  const auto info = internal::FindTagFamily(target.family());
  double lowest = panel.height / 2;
  double tag_size = 0.0;
  for (int id : panel.tag_ids) {
    const TargetTag& tag = *target.FindTag(id);
    lowest =
        std::min(lowest, tag.center_panel.y() - internal::BorderedTagSize(*info, tag.size) / 2);
    tag_size = tag.size;
  }
  const double band_top = (panel.height / 2 - lowest) * px_per_m;
  const double band_height = page.rows - band_top;
  std::ostringstream text;
  text << "camnet panel " << panel.index << " '" << panel.name << "'  " << target.family();
  if (!panel.tag_ids.empty()) {
    text << " ids " << IdList(panel.tag_ids) << "  black square " << std::fixed
         << std::setprecision(1) << tag_size * 1e3 << " mm";
  }
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  int baseline = 0;
  const cv::Size unit = cv::getTextSize(text.str(), font, 1.0, 1, &baseline);
  constexpr double kTextHeightM = 0.003;  // cap height on paper
  double scale = std::min(kTextHeightM * px_per_m, 0.4 * band_height) / unit.height;
  scale = std::min(scale, 0.9 * page.cols / unit.width);
  const double text_height = scale * unit.height;
  if (text_height < 8.0) return;
  const int thickness = std::max(1, static_cast<int>(std::lround(text_height / 12)));
  const cv::Point origin(static_cast<int>((page.cols - scale * unit.width) / 2),
                         static_cast<int>(band_top + (band_height + text_height) / 2));
  cv::putText(page, text.str(), origin, font, scale, cv::Scalar(0), thickness, cv::LINE_AA);
}

}  // namespace

GrayImage RenderPanel(const TargetModel& target, int panel_index, double dpi,
                      const PanelRenderOptions& options) {
  if (panel_index < 0 || panel_index >= static_cast<int>(target.panels().size())) {
    throw std::invalid_argument("RenderPanel: panel index " + std::to_string(panel_index) +
                                " out of range (the target has " +
                                std::to_string(target.panels().size()) + " panels)");
  }
  if (!(dpi > 0 && dpi <= kMaxDpi)) {
    throw std::invalid_argument("RenderPanel: dpi " + std::to_string(dpi) + " outside (0, " +
                                std::to_string(kMaxDpi) + "]");
  }
  const TargetPanel& panel = target.panels()[panel_index];
  const double px_per_m = dpi / kMetresPerInch;
  const int cols = static_cast<int>(std::lround(panel.width * px_per_m));
  const int rows = static_cast<int>(std::lround(panel.height * px_per_m));
  if (cols < 1 || rows < 1) {
    throw std::invalid_argument("RenderPanel: panel '" + panel.name + "' is under a pixel at " +
                                std::to_string(dpi) + " dpi");
  }
  cv::Mat page(rows, cols, CV_8UC1, cv::Scalar(255));

  const auto family = CreateFamily(target.family());
  for (int id : panel.tag_ids) {
    const TargetTag& tag = *target.FindTag(id);
    const std::unique_ptr<image_u8_t, ImageDeleter> pattern(apriltag_to_image(family.get(), id));
    const double module_px = tag.size / family->width_at_border * px_per_m;
    const double half_side_m = tag.size * family->total_width / family->width_at_border / 2;
    const double x0 = (tag.center_panel.x() - half_side_m + panel.width / 2) * px_per_m;
    const double y0 = (panel.height / 2 - (tag.center_panel.y() + half_side_m)) * px_per_m;
    DrawTag(*pattern, x0, y0, module_px, options.exact_edges, page);
  }
  if (options.caption) DrawCaption(target, panel, px_per_m, page);

  GrayImage image;
  image.width = cols;
  image.height = rows;
  image.pixels.assign(page.data, page.data + static_cast<std::size_t>(rows) * cols);
  return image;
}

}  // namespace camnet
