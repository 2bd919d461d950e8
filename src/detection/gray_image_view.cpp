#include "camnet/detection/gray_image_view.h"

#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

namespace camnet {

GrayImageView ViewOf(const GrayImage& image) {
  if (image.pixels.size() != static_cast<std::size_t>(image.width) * image.height) {
    throw std::invalid_argument("ViewOf: GrayImage of " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " holds " +
                                std::to_string(image.pixels.size()) + " pixels");
  }
  return GrayImageView{image.width, image.height, image.width, image.pixels.data()};
}

void CheckGrayImageView(const GrayImageView& view) {
  if (view.data == nullptr || view.width <= 0 || view.height <= 0 || view.stride < view.width) {
    throw std::invalid_argument(
        "GrayImageView: need data != nullptr, width > 0, height > 0 and stride >= width (got " +
        std::to_string(view.width) + "x" + std::to_string(view.height) + ", stride " +
        std::to_string(view.stride) + (view.data == nullptr ? ", no data)" : ")"));
  }
}

GrayImage LoadGrayImage(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) {
    throw std::runtime_error("cannot read image '" + file.string() + "': no such file");
  }
  const cv::Mat mat = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (mat.empty() || mat.type() != CV_8UC1) {
    throw std::runtime_error("cannot decode image '" + file.string() + "'");
  }
  GrayImage image;
  image.width = mat.cols;
  image.height = mat.rows;
  image.pixels.resize(static_cast<std::size_t>(mat.cols) * mat.rows);
  for (int row = 0; row < mat.rows; ++row) {
    std::memcpy(image.pixels.data() + static_cast<std::size_t>(row) * mat.cols, mat.ptr(row),
                static_cast<std::size_t>(mat.cols));
  }
  return image;
}

}  // namespace camnet
