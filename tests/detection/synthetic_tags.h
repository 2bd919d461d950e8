#pragma once
// Test images with tag36h11 tags at exactly known places, and small targets,
// for the detection tests. A tag is drawn from libapriltag's own bitmap
// (apriltag_to_image) blown up by an integer factor, optionally with a
// sub-pixel offset made by area-averaging a finer rendering, so the true
// corner positions follow from pixel geometry alone.

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "camnet/detection/gray_image_view.h"
#include "camnet/target/target_model.h"

namespace camnet::testing {

inline GrayImageView ViewOfMat(const cv::Mat& mat) {
  return GrayImageView{mat.cols, mat.rows, static_cast<int>(mat.step[0]), mat.ptr<std::uint8_t>()};
}

// A tag placed upright in an image: the top-left corner of its white border's
// first pixel at (left, top) in pixel-edge units (OpenCV pixel (i, j) covers
// [i - 0.5, i + 0.5] x [j - 0.5, j + 0.5], so edge unit e is OpenCV coordinate
// e - 0.5), each module `module_px` pixels wide.
struct PlacedTag {
  int id = 0;
  double left = 0.0;
  double top = 0.0;
  int module_px = 4;
};

// The black square's corners in OpenCV pixels, in AprilTag order (p0
// bottom-left, p1 bottom-right, p2 top-right, p3 top-left for an upright tag).
// tag36h11: 10 modules across with the white border, the black one 8.
inline std::array<Eigen::Vector2d, 4> TrueCorners(const PlacedTag& tag) {
  const double x0 = tag.left + tag.module_px - 0.5;
  const double x1 = tag.left + 9.0 * tag.module_px - 0.5;
  const double y0 = tag.top + tag.module_px - 0.5;
  const double y1 = tag.top + 9.0 * tag.module_px - 0.5;
  return {Eigen::Vector2d(x0, y1), Eigen::Vector2d(x1, y1), Eigen::Vector2d(x1, y0),
          Eigen::Vector2d(x0, y0)};
}

// A `width` x `height` image of grey `background` with the tags drawn in. Tag
// offsets must be multiples of 1/`supersample`: the image is drawn that many
// times finer and area-averaged down, which puts edges at sub-pixel places.
// `blur_sigma` > 0 then applies a Gaussian blur (pixels) like a lens would;
// being symmetric, it moves no edge.
inline cv::Mat RenderTags(int width, int height, const std::vector<PlacedTag>& tags,
                          int supersample = 4, double blur_sigma = 0.0,
                          std::uint8_t background = 200) {
  const int s = supersample;
  cv::Mat fine(height * s, width * s, CV_8UC1, cv::Scalar(background));
  apriltag_family_t* family = tag36h11_create();
  for (const PlacedTag& tag : tags) {
    image_u8_t* bitmap = apriltag_to_image(family, tag.id);
    const int module = tag.module_px * s;
    const int left = static_cast<int>(std::lround(tag.left * s));
    const int top = static_cast<int>(std::lround(tag.top * s));
    for (int r = 0; r < bitmap->height; ++r) {
      for (int c = 0; c < bitmap->width; ++c) {
        const std::uint8_t value = bitmap->buf[r * bitmap->stride + c];
        fine(cv::Rect(left + c * module, top + r * module, module, module)).setTo(value);
      }
    }
    image_u8_destroy(bitmap);
  }
  tag36h11_destroy(family);
  cv::Mat image;
  cv::resize(fine, image, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  if (blur_sigma > 0.0) cv::GaussianBlur(image, image, cv::Size(0, 0), blur_sigma);
  return image;
}

// A one-panel target holding `ids` (tag36h11, 5 cm tags 10 cm apart).
inline TargetModel MakeTarget(const std::vector<int>& ids) {
  TargetPanel panel;
  panel.index = 0;
  panel.name = "test";
  panel.width = 0.1 * static_cast<double>(ids.size()) + 0.1;
  panel.height = 0.2;
  panel.tag_ids = ids;
  std::vector<TargetTag> tags;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const double x = -panel.width / 2 + 0.1 + 0.1 * static_cast<double>(k);
    tags.push_back(MakeTargetTag(ids[k], 0, Eigen::Vector2d(x, 0.0), 0.05));
  }
  return TargetModel("tag36h11", {panel}, tags);
}

}  // namespace camnet::testing
