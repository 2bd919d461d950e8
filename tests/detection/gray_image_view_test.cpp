// LoadGrayImage against OpenCV's own reading, ViewOf and the view checks.

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

#include "camnet/detection/gray_image_view.h"

namespace camnet {
namespace {

std::filesystem::path TempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("camnet_gray_image_view_" + name);
}

TEST(LoadGrayImage, GreyPngRoundTripsExactly) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> level(0, 255);
  cv::Mat written(37, 53, CV_8UC1);
  for (int r = 0; r < written.rows; ++r)
    for (int c = 0; c < written.cols; ++c) written.at<std::uint8_t>(r, c) = level(rng);
  const auto file = TempFile("grey.png");
  ASSERT_TRUE(cv::imwrite(file.string(), written));
  const GrayImage image = LoadGrayImage(file);
  ASSERT_EQ(image.width, 53);
  ASSERT_EQ(image.height, 37);
  for (int r = 0; r < written.rows; ++r)
    for (int c = 0; c < written.cols; ++c)
      ASSERT_EQ(image.at(r, c), written.at<std::uint8_t>(r, c)) << r << "," << c;
  std::filesystem::remove(file);
}

TEST(LoadGrayImage, ColourPngUsesLumaWeights) {
  cv::Mat bgr(4, 3, CV_8UC3);
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> level(0, 255);
  for (int r = 0; r < bgr.rows; ++r)
    for (int c = 0; c < bgr.cols; ++c)
      bgr.at<cv::Vec3b>(r, c) = cv::Vec3b(level(rng), level(rng), level(rng));
  const auto file = TempFile("colour.png");
  ASSERT_TRUE(cv::imwrite(file.string(), bgr));
  const GrayImage image = LoadGrayImage(file);
  for (int r = 0; r < bgr.rows; ++r) {
    for (int c = 0; c < bgr.cols; ++c) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
      const double luma = 0.299 * p[2] + 0.587 * p[1] + 0.114 * p[0];
      // libpng's fixed-point conversion truncates: within one grey level.
      EXPECT_NEAR(image.at(r, c), luma, 1.0) << r << "," << c;
    }
  }
  std::filesystem::remove(file);
}

TEST(LoadGrayImage, MissingAndCorruptFilesNameTheFile) {
  const auto missing = TempFile("missing.png");
  try {
    LoadGrayImage(missing);
    ADD_FAILURE() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  const auto corrupt = TempFile("corrupt.png");
  {
    std::FILE* f = std::fopen(corrupt.c_str(), "wb");
    std::fputs("not a png at all", f);
    std::fclose(f);
  }
  EXPECT_THROW(LoadGrayImage(corrupt), std::runtime_error);
  std::filesystem::remove(corrupt);
}

TEST(GrayImageView, ViewOfSharesPixelsAndChecksSize) {
  GrayImage image;
  image.width = 4;
  image.height = 2;
  image.pixels.assign(8, 9);
  const GrayImageView view = ViewOf(image);
  EXPECT_EQ(view.width, 4);
  EXPECT_EQ(view.height, 2);
  EXPECT_EQ(view.stride, 4);
  EXPECT_EQ(view.data, image.pixels.data());
  EXPECT_NO_THROW(CheckGrayImageView(view));
  image.pixels.pop_back();
  EXPECT_THROW(ViewOf(image), std::invalid_argument);
}

}  // namespace
}  // namespace camnet
