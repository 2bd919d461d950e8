// The camera's fixed background scene. Real scenes behind a target have smooth illumination
// gradients, surface grain and objects with sharp edges (doors, shelves, posters); the last
// give the detector quads to reject. Everything is drawn from one seeded std::mt19937_64
// with its raw 64-bit output turned into numbers by hand, so the bytes do not depend on the
// standard library's distributions.

#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "render_camera_view.h"

namespace camnet::internal {
namespace {

class SceneRandom {
 public:
  explicit SceneRandom(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }

 private:
  std::mt19937_64 engine_;
};

struct Octave {
  double cell_px;    // spacing of the random lattice, canvas pixels
  double amplitude;  // grey levels, before background_texture
};
// Coarse octaves shade the scene; the finest one is surface grain, added over the shapes.
constexpr std::array<Octave, 3> kShadingOctaves = {{{160.0, 32.0}, {48.0, 16.0}, {14.0, 6.0}}};
constexpr Octave kGrainOctave = {3.0, 3.0};
// Clutter shapes per 640x480 of canvas, their size range (pixels) and grey offset range.
constexpr double kShapesPer640x480 = 28.0;
constexpr double kShapeMinPx = 8.0, kShapeMaxPx = 170.0;
constexpr double kShapeMaxOffset = 70.0;
// Sub-pixel bits for the shape vertices.
constexpr int kShift = 4;

// Smooth value noise: a random lattice upsampled bicubically, added to `accumulator`.
void AddValueNoise(const Octave& octave, SceneRandom& random, cv::Mat& accumulator) {
  const cv::Size size = accumulator.size();
  const int grid_cols = static_cast<int>(std::ceil(size.width / octave.cell_px)) + 2;
  const int grid_rows = static_cast<int>(std::ceil(size.height / octave.cell_px)) + 2;
  cv::Mat grid(grid_rows, grid_cols, CV_32FC1);
  for (int r = 0; r < grid_rows; ++r) {
    for (int c = 0; c < grid_cols; ++c) {
      grid.at<float>(r, c) =
          static_cast<float>(random.Uniform(-octave.amplitude, octave.amplitude));
    }
  }
  cv::Mat smooth;
  cv::resize(grid, smooth,
             cv::Size(static_cast<int>(std::lround(grid_cols * octave.cell_px)),
                      static_cast<int>(std::lround(grid_rows * octave.cell_px))),
             0, 0, cv::INTER_CUBIC);
  accumulator += smooth(cv::Rect(cv::Point(0, 0), size));
}

// Pastes one flat-grey shape over `accumulator` with its antialiased coverage as alpha.
void AddShape(SceneRandom& random, cv::Mat& accumulator, cv::Mat& coverage) {
  const cv::Size size = accumulator.size();
  const double cx = random.Uniform(0.0, size.width);
  const double cy = random.Uniform(0.0, size.height);
  const double half_w = 0.5 * random.Uniform(kShapeMinPx, kShapeMaxPx);
  const double half_h = 0.5 * random.Uniform(kShapeMinPx, kShapeMaxPx);
  // Mostly near-upright, like furniture and doors, sometimes at any angle.
  const double angle =
      random.Uniform(0.0, 1.0) < 0.7 ? random.Uniform(-0.08, 0.08) : random.Uniform(0.0, CV_PI);
  const bool ellipse = random.Uniform(0.0, 1.0) < 0.3;
  const float offset = static_cast<float>(random.Uniform(-kShapeMaxOffset, kShapeMaxOffset));

  const double reach = std::hypot(half_w, half_h) + 2.0;
  const cv::Rect box =
      cv::Rect(static_cast<int>(std::floor(cx - reach)), static_cast<int>(std::floor(cy - reach)),
               static_cast<int>(std::ceil(2 * reach)) + 1,
               static_cast<int>(std::ceil(2 * reach)) + 1) &
      cv::Rect(cv::Point(0, 0), size);
  if (box.empty()) return;
  cv::Mat mask = coverage(box);
  mask.setTo(0);
  const double scale = 1 << kShift;
  const cv::Point2d centre(cx - box.x, cy - box.y);
  if (ellipse) {
    cv::ellipse(mask, cv::Point(cvRound(centre.x * scale), cvRound(centre.y * scale)),
                cv::Size(cvRound(half_w * scale), cvRound(half_h * scale)), angle * 180.0 / CV_PI,
                0.0, 360.0, cv::Scalar(255), cv::FILLED, cv::LINE_AA, kShift);
  } else {
    const double c = std::cos(angle), s = std::sin(angle);
    std::array<cv::Point, 4> corners;
    const double signs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int k = 0; k < 4; ++k) {
      const double dx = signs[k][0] * half_w, dy = signs[k][1] * half_h;
      corners[k] = cv::Point(cvRound((centre.x + c * dx - s * dy) * scale),
                             cvRound((centre.y + s * dx + c * dy) * scale));
    }
    cv::fillConvexPoly(mask, corners.data(), 4, cv::Scalar(255), cv::LINE_AA, kShift);
  }
  cv::Mat alpha;
  mask.convertTo(alpha, CV_32FC1, 1.0 / 255.0);
  cv::Mat region = accumulator(box);
  // region = region * (1 - alpha) + offset * alpha
  cv::Mat keep = 1.0f - alpha;
  cv::multiply(region, keep, region);
  cv::scaleAdd(alpha, offset, region, region);
}

}  // namespace

cv::Mat RenderBackground(cv::Size size, const RenderOptions& options, std::uint64_t seed) {
  cv::Mat accumulator(size, CV_32FC1, cv::Scalar(0));
  if (options.background_texture > 0.0) {
    SceneRandom random(seed);
    for (const Octave& octave : kShadingOctaves) AddValueNoise(octave, random, accumulator);
    const int num_shapes =
        static_cast<int>(std::lround(kShapesPer640x480 * size.area() / (640.0 * 480.0)));
    cv::Mat coverage(size, CV_8UC1);
    for (int i = 0; i < num_shapes; ++i) AddShape(random, accumulator, coverage);
    AddValueNoise(kGrainOctave, random, accumulator);
  }
  cv::Mat background;
  accumulator.convertTo(background, CV_8UC1, options.background_texture, options.background_level);
  return background;
}

}  // namespace camnet::internal
