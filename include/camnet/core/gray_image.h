#pragma once
// An 8-bit grey image that owns its pixels: what the renderer draws, what a camera frame is
// decoded into, what the detector reads (through camnet/detection/gray_image_view.h).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace camnet {

// Row-major, pixels.size() == width * height, 0 = black.
struct GrayImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
  std::uint8_t at(int row, int col) const {
    return pixels[static_cast<std::size_t>(row) * width + col];
  }
};

}  // namespace camnet
