#pragma once
// Chessboard corners from a photo, the way OpenCV's calibration samples find them:
// cv::findChessboardCorners, then cv::cornerSubPix with a (5, 5) window and EPS+COUNT criteria
// (30 iterations, 0.1 px), on the grayscale image.

#include <Eigen/Core>
#include <filesystem>
#include <vector>

namespace camnet {

struct ChessboardDetection {
  bool found = false;
  int width = 0;  // image size, pixels
  int height = 0;
  std::vector<Eigen::Vector2d> corners;  // cols * rows, row by row (OpenCV order), if found
};

// `cols` x `rows` inner corners (OpenCV's patternSize). Throws std::runtime_error when the image
// cannot be read, std::invalid_argument for a pattern smaller than 2 x 2.
ChessboardDetection DetectChessboard(const std::filesystem::path& image_file, int cols, int rows);

}  // namespace camnet
