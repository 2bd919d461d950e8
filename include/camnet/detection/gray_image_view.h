#pragma once
// A non-owning view of an 8-bit grey image, the detector's input. Any row-major
// buffer (a cv::Mat, a camnet::GrayImage, a camera driver's frame) can be
// wrapped without copying; rows may be padded (stride >= width).

#include <cstdint>
#include <filesystem>

#include "camnet/core/gray_image.h"

namespace camnet {

struct GrayImageView {
  int width = 0;                       // pixels
  int height = 0;                      // pixels
  int stride = 0;                      // bytes from one row to the next, >= width
  const std::uint8_t* data = nullptr;  // row 0 first; 0 = black
};

// A view of `image`'s pixels (valid while `image` lives and is not resized).
GrayImageView ViewOf(const GrayImage& image);

// Throws std::invalid_argument (with the sizes) unless the view is usable:
// data set, width and height positive, stride >= width.
void CheckGrayImageView(const GrayImageView& view);

// Reads an image file (PNG, JPEG, ... whatever OpenCV's imgcodecs decodes) as
// 8-bit grey (cv::IMREAD_GRAYSCALE). Grey files are read exactly; colour ones
// are converted by the decoder: a JPEG gives its stored luma plane, a colour
// PNG libpng's fixed-point 0.299 R + 0.587 G + 0.114 B (within one grey level).
// Throws std::runtime_error naming the file if it is missing or undecodable.
GrayImage LoadGrayImage(const std::filesystem::path& file);

}  // namespace camnet
