#include "camnet/io/png.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "camnet/io/atomic_file.h"

namespace camnet {

void WritePng(const std::filesystem::path& file, const GrayImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height) {
    throw std::invalid_argument("WritePng(" + file.string() + "): a " +
                                std::to_string(image.width) + "x" + std::to_string(image.height) +
                                " image with " + std::to_string(image.pixels.size()) + " pixels");
  }
  // GrayImage rows are packed, so the buffer wraps without a copy.
  const cv::Mat mat(image.height, image.width, CV_8U,
                    const_cast<std::uint8_t*>(image.pixels.data()));
  std::vector<unsigned char> png;
  bool encoded = false;
  std::string why;
  try {
    encoded = cv::imencode(".png", mat, png);
  } catch (const cv::Exception& e) {
    why = ": " + e.err;
  }
  if (!encoded) throw std::runtime_error("cannot encode '" + file.string() + "' as PNG" + why);
  WriteFileAtomically(file,
                      std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

std::optional<ImageSize> ReadPngSize(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::array<unsigned char, 24> h{};
  if (!in.read(reinterpret_cast<char*>(h.data()), h.size())) return std::nullopt;
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!std::equal(std::begin(kSignature), std::end(kSignature), h.begin())) return std::nullopt;
  if (h[12] != 'I' || h[13] != 'H' || h[14] != 'D' || h[15] != 'R') return std::nullopt;
  auto be32 = [&](int at) {
    return (static_cast<int>(h[at]) << 24) | (h[at + 1] << 16) | (h[at + 2] << 8) | h[at + 3];
  };
  const ImageSize size{be32(16), be32(20)};
  if (size.width <= 0 || size.height <= 0) return std::nullopt;
  return size;
}

}  // namespace camnet
