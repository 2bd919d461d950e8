#pragma once
// 8-bit grey PNG files: written atomically (camnet/io/atomic_file.h), and their size read from
// the header alone.

#include <filesystem>
#include <optional>

#include "camnet/core/gray_image.h"

namespace camnet {

struct ImageSize {
  int width = 0;
  int height = 0;
};

// Encodes `image` as an 8-bit grey PNG and writes it atomically. Throws std::invalid_argument
// for an empty image or one whose pixel count is not width * height, std::runtime_error naming
// the file when it cannot be encoded or written.
void WritePng(const std::filesystem::path& file, const GrayImage& image);

// Width and height from the PNG's IHDR chunk (bytes 16-23, which every PNG starts with);
// nothing else of the file is read. nullopt when the file cannot be read or is not a PNG.
std::optional<ImageSize> ReadPngSize(const std::filesystem::path& file);

}  // namespace camnet
