#include "camnet/calib/chessboard.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <stdexcept>
#include <string>

namespace camnet {

ChessboardDetection DetectChessboard(const std::filesystem::path& image_file, int cols, int rows) {
  if (cols < 2 || rows < 2) {
    throw std::invalid_argument("DetectChessboard: pattern " + std::to_string(cols) + "x" +
                                std::to_string(rows) + " is smaller than 2x2 inner corners");
  }
  const cv::Mat gray = cv::imread(image_file.string(), cv::IMREAD_GRAYSCALE);
  if (gray.empty()) {
    throw std::runtime_error("DetectChessboard: cannot read image '" + image_file.string() + "'");
  }
  ChessboardDetection detection;
  detection.width = gray.cols;
  detection.height = gray.rows;
  std::vector<cv::Point2f> corners;
  // The flags of OpenCV's calibration samples.
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(gray, cv::Size(cols, rows), corners, flags)) return detection;
  cv::cornerSubPix(gray, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.1));
  detection.found = true;
  detection.corners.reserve(corners.size());
  for (const cv::Point2f& c : corners) detection.corners.emplace_back(c.x, c.y);
  return detection;
}

}  // namespace camnet
