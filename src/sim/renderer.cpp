#include "camnet/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>
#include <utility>

#include "render_camera_view.h"
#include "render_scene.h"
#include "render_tag_textures.h"

namespace camnet {
namespace {

using internal::CameraView;
using internal::PanelView;

cv::Matx33d ToCv(const Eigen::Matrix3d& m) {
  return cv::Matx33d(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1),
                     m(2, 2));
}

// Texture pixel (tu, tv, 1) -> panel (x, y, 1) for a cols x rows texture covering the panel
// rectangle [x0, x1] x [y0, y1]: texel centres on integers, row 0 at the top (panel +y).
Eigen::Matrix3d TextureToPanel(const Eigen::Vector4d& rect, int cols, int rows) {
  const double dx = (rect[2] - rect[0]) / cols;
  const double dy = (rect[3] - rect[1]) / rows;
  Eigen::Matrix3d A;
  A << dx, 0.0, rect[0] + 0.5 * dx, 0.0, -dy, rect[3] - 0.5 * dy, 0.0, 0.0, 1.0;
  return A;
}

// Warps `texture` into `samples` with H (texture pixel -> sample, homogeneous), touching only
// the samples whose centre maps inside the texture (BORDER_TRANSPARENT keeps the rest), and
// only within the texture's projected bounding box.
void WarpQuad(const cv::Mat& texture, const Eigen::Matrix3d& H, int interpolation,
              cv::Mat& samples) {
  const double cols = texture.cols, rows = texture.rows;
  const Eigen::Vector2d corners[4] = {
      (H * Eigen::Vector3d(-0.5, -0.5, 1.0)).hnormalized(),
      (H * Eigen::Vector3d(cols - 0.5, -0.5, 1.0)).hnormalized(),
      (H * Eigen::Vector3d(cols - 0.5, rows - 0.5, 1.0)).hnormalized(),
      (H * Eigen::Vector3d(-0.5, rows - 0.5, 1.0)).hnormalized()};
  Eigen::Vector2d lo = corners[0], hi = corners[0];
  for (const Eigen::Vector2d& c : corners) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(lo.x())));
  const int y0 = std::max(0, static_cast<int>(std::floor(lo.y())));
  const int x1 = std::min(samples.cols, static_cast<int>(std::ceil(hi.x())) + 1);
  const int y1 = std::min(samples.rows, static_cast<int>(std::ceil(hi.y())) + 1);
  if (x1 <= x0 || y1 <= y0) return;
  Eigen::Matrix3d shift = Eigen::Matrix3d::Identity();
  shift(0, 2) = -x0;
  shift(1, 2) = -y0;
  cv::Mat box = samples(cv::Rect(x0, y0, x1 - x0, y1 - y0));
  cv::warpPerspective(texture, box, ToCv(shift * H), box.size(), interpolation,
                      cv::BORDER_TRANSPARENT);
}

void FillRect(const Eigen::Matrix3d& G_sample_panel, const Eigen::Vector4d& rect, double level,
              cv::Mat& samples) {
  const cv::Mat texture(1, 1, CV_8UC1, cv::Scalar(cv::saturate_cast<std::uint8_t>(level)));
  WarpQuad(texture, G_sample_panel * TextureToPanel(rect, 1, 1), cv::INTER_NEAREST, samples);
}

}  // namespace

struct Renderer::Impl {
  Impl(const TargetModel& target_in, RenderOptions options_in)
      : target(target_in), options(options_in), textures(target_in) {}

  std::shared_ptr<const CameraView> View(const CameraModel& camera) const;
  void DrawTarget(const CameraView& view, const Eigen::Isometry3d& T_cam_robot,
                  cv::Mat& canvas) const;
  void DrawPanel(const PanelView& view, const Eigen::Matrix3d& M_sample_pixel,
                 cv::Mat& samples) const;
  void DrawTag(const TargetTag& tag, double shade, const Eigen::Matrix3d& G_sample_panel,
               cv::Mat& samples) const;
  void SensorResponse(const cv::Mat& irradiance, std::uint64_t seed, cv::Mat& out) const;

  TargetModel target;
  RenderOptions options;
  internal::TagTextures textures;
  mutable std::mutex cache_mutex;
  mutable std::deque<std::shared_ptr<const CameraView>> cache;  // most recently used last
};

std::shared_ptr<const CameraView> Renderer::Impl::View(const CameraModel& camera) const {
  const auto find = [&]() -> std::shared_ptr<const CameraView> {
    for (auto it = cache.begin(); it != cache.end(); ++it) {
      if (!(*it)->SameCamera(camera)) continue;
      std::shared_ptr<const CameraView> hit = *it;
      cache.erase(it);
      cache.push_back(hit);
      return hit;
    }
    return nullptr;
  };
  {
    const std::lock_guard<std::mutex> lock(cache_mutex);
    if (auto hit = find()) return hit;
  }
  // Built outside the lock (it takes a while), so other cameras keep rendering meanwhile.
  auto built = std::make_shared<const CameraView>(internal::BuildCameraView(camera, options));
  const std::lock_guard<std::mutex> lock(cache_mutex);
  if (auto hit = find()) return hit;  // another thread finished the same camera first
  cache.push_back(built);
  while (cache.size() > static_cast<std::size_t>(options.max_cached_cameras)) cache.pop_front();
  return built;
}

void Renderer::Impl::DrawTarget(const CameraView& view, const Eigen::Isometry3d& T_cam_robot,
                                cv::Mat& canvas) const {
  const std::vector<PanelView> panels =
      internal::ViewPanels(target, view.camera.K(), T_cam_robot, options);
  if (panels.empty()) return;
  // Supersample only the canvas region the target covers, one pixel wider on each side.
  double u_min = HUGE_VAL, v_min = HUGE_VAL, u_max = -HUGE_VAL, v_max = -HUGE_VAL;
  for (const PanelView& panel : panels) {
    for (const Eigen::Vector2d& p : panel.outline_pixel) {
      u_min = std::min(u_min, p.x());
      u_max = std::max(u_max, p.x());
      v_min = std::min(v_min, p.y());
      v_max = std::max(v_max, p.y());
    }
  }
  const cv::Rect canvas_rect(cv::Point(0, 0), canvas.size());
  // Clamp in double first: a quad just past the near plane can project very far out.
  const auto clamp_x = [&](double x) { return std::clamp(x, -1.0, canvas.cols + 1.0); };
  const auto clamp_y = [&](double y) { return std::clamp(y, -1.0, canvas.rows + 1.0); };
  const int x0 = static_cast<int>(std::floor(clamp_x(u_min - view.origin.x))) - 1;
  const int y0 = static_cast<int>(std::floor(clamp_y(v_min - view.origin.y))) - 1;
  const int x1 = static_cast<int>(std::ceil(clamp_x(u_max - view.origin.x))) + 2;
  const int y1 = static_cast<int>(std::ceil(clamp_y(v_max - view.origin.y))) + 2;
  const cv::Rect roi = cv::Rect(x0, y0, x1 - x0, y1 - y0) & canvas_rect;
  if (roi.empty()) return;

  const int s = options.supersample;
  cv::Mat samples;
  // Each pixel's background repeated on its s x s samples: the box average below gives it
  // back exactly wherever the target does not cover it, so the region has no seam.
  cv::resize(canvas(roi), samples, cv::Size(roi.width * s, roi.height * s), 0, 0,
             cv::INTER_NEAREST);
  // Undistorted pixel -> sample: canvas c = p - origin - roi corner, sample = s c + (s-1)/2
  // (the s samples of pixel i are centred on it).
  Eigen::Matrix3d M_sample_pixel;
  M_sample_pixel << s, 0.0, s * (-view.origin.x - roi.x) + 0.5 * (s - 1), 0.0, s,
      s * (-view.origin.y - roi.y) + 0.5 * (s - 1), 0.0, 0.0, 1.0;
  for (const int index : internal::BackToFront(panels)) {
    DrawPanel(panels[index], M_sample_pixel, samples);
  }
  cv::Mat target_region = canvas(roi);
  cv::resize(samples, target_region, roi.size(), 0, 0, cv::INTER_AREA);
}

void Renderer::Impl::DrawPanel(const PanelView& view, const Eigen::Matrix3d& M_sample_pixel,
                               cv::Mat& samples) const {
  const Eigen::Matrix3d G_sample_panel = M_sample_pixel * view.H_pixel_panel;
  if (options.draw_plate_edges) {
    FillRect(G_sample_panel, view.outline_panel, options.plate_level * view.shade, samples);
  }
  if (!view.front) return;
  const TargetPanel& panel = target.panels()[view.panel];
  const Eigen::Vector4d paper(-0.5 * panel.width, -0.5 * panel.height, 0.5 * panel.width,
                              0.5 * panel.height);
  FillRect(G_sample_panel, paper, options.white_level * view.shade, samples);
  for (const int id : panel.tag_ids)
    DrawTag(*target.FindTag(id), view.shade, G_sample_panel, samples);
}

void Renderer::Impl::DrawTag(const TargetTag& tag, double shade,
                             const Eigen::Matrix3d& G_sample_panel, cv::Mat& samples) const {
  const int modules = textures.total_modules();
  const double half = 0.5 * tag.size * modules / textures.border_modules();
  const Eigen::Vector4d rect(tag.center_panel.x() - half, tag.center_panel.y() - half,
                             tag.center_panel.x() + half, tag.center_panel.y() + half);
  // The shortest projected side decides the level, so that texels span at least one sample
  // in the most foreshortened direction too.
  Eigen::Vector2d corners[4];
  const double xy[4][2] = {
      {rect[0], rect[1]}, {rect[2], rect[1]}, {rect[2], rect[3]}, {rect[0], rect[3]}};
  for (int k = 0; k < 4; ++k) {
    corners[k] = (G_sample_panel * Eigen::Vector3d(xy[k][0], xy[k][1], 1.0)).hnormalized();
  }
  double shortest = HUGE_VAL;
  for (int k = 0; k < 4; ++k)
    shortest = std::min(shortest, (corners[(k + 1) % 4] - corners[k]).norm());
  const int level = internal::TagTextures::LevelFor(shortest / modules);
  const cv::Mat& texture = textures.Texture(tag.id, level);
  cv::Mat shaded;
  const double black = options.black_level * shade;
  const double white = options.white_level * shade;
  texture.convertTo(shaded, CV_8UC1, (white - black) / 255.0, black);
  WarpQuad(shaded, G_sample_panel * TextureToPanel(rect, texture.cols, texture.rows),
           cv::INTER_LINEAR, samples);
}

void Renderer::Impl::SensorResponse(const cv::Mat& irradiance, std::uint64_t seed,
                                    cv::Mat& out) const {
  std::mt19937_64 engine(seed);
  const double u = static_cast<double>(engine() >> 11) * 0x1.0p-53;
  const double gain = options.exposure_min + (options.exposure_max - options.exposure_min) * u;
  if (options.noise_sigma <= 0.0) {
    irradiance.convertTo(out, CV_8UC1, gain);
    return;
  }
  cv::Mat signal;
  irradiance.convertTo(signal, CV_32FC1, gain);
  cv::Mat noise(irradiance.size(), CV_32FC1);
  // cv::RNG's ziggurat fills the image several times faster than std::normal_distribution.
  cv::RNG rng(engine());
  rng.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
  signal += noise;
  signal.convertTo(out, CV_8UC1);
}

Renderer::Renderer(const TargetModel& target, RenderOptions options) {
  options.Validate();
  impl_ = std::make_unique<Impl>(target, options);
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

const RenderOptions& Renderer::options() const { return impl_->options; }
const TargetModel& Renderer::target() const { return impl_->target; }

RenderedImage Renderer::Render(const CameraModel& camera, const Eigen::Isometry3d& T_cam_robot,
                               std::uint64_t seed) const {
  if (!T_cam_robot.matrix().allFinite()) {
    throw std::invalid_argument("Renderer::Render: T_cam_robot is not finite");
  }
  const std::shared_ptr<const CameraView> view = impl_->View(camera);
  cv::Mat canvas = view->background.clone();
  impl_->DrawTarget(*view, T_cam_robot, canvas);

  cv::Mat distorted;
  cv::remap(canvas, distorted, view->map_xy, view->map_frac, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar(impl_->options.background_level));
  if (impl_->options.blur_sigma_px > 0.0) {
    cv::GaussianBlur(distorted, distorted, cv::Size(0, 0), impl_->options.blur_sigma_px,
                     impl_->options.blur_sigma_px, cv::BORDER_REPLICATE);
  }
  RenderedImage image;
  image.width = camera.width;
  image.height = camera.height;
  image.pixels.resize(static_cast<std::size_t>(camera.width) * camera.height);
  cv::Mat out(camera.height, camera.width, CV_8UC1, image.pixels.data());
  impl_->SensorResponse(distorted, seed, out);
  return image;
}

}  // namespace camnet
