#pragma once
// Where a dataset folder keeps its cameras' images (the layout of camnet/io/dataset.h), so every
// reader, writer and the live session find them the same way.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "camnet/io/dataset.h"
#include "camnet/io/png.h"

namespace camnet {

// "cam<i>": a camera's folder in the dataset, and its name in results files.
std::string CameraFolderName(int cam);

// <dataset_dir>/cam<i>/data: where camera cam's image files are.
std::filesystem::path CameraImageFolder(const std::filesystem::path& dataset_dir, int cam);

// <dataset_dir>/cam<i>/data/<record.file>.
std::filesystem::path ImagePath(const std::filesystem::path& dataset_dir, int cam,
                                const ImageRecord& record);

// A camera's image size: from the header of its first image (a PNG) when `dataset_dir` is
// given and the dataset lists images for the camera, else from the ground truth's camera.
// Throws std::runtime_error naming the camera when neither tells.
ImageSize CameraImageSize(const Dataset& dataset, const std::filesystem::path& dataset_dir,
                          int cam);

// A camera's image size and the file that tells it (named in messages).
struct KnownImageSize {
  ImageSize size;
  std::string source;
};

// ReadDetectionsCsv (camnet/io/dataset.h), and for a camera in `image_sizes` a corner outside its
// image is an error naming the line, the corner and the size (OpenCV convention: u in [-0.5,
// width - 0.5], v in [-0.5, height - 0.5]; no detector reports a corner it did not see).
std::vector<ImageObservation> ReadDetectionsCsv(const std::filesystem::path& file,
                                                const std::map<int, KnownImageSize>& image_sizes);

// The image size of every camera for which the dataset tells one (the rule of CameraImageSize),
// with its source. Throws ConfigError when a camera's first image and its ground truth disagree
// on the size: the images and the ground truth do not belong together.
std::map<int, KnownImageSize> KnownImageSizes(const Dataset& dataset,
                                              const std::filesystem::path& dataset_dir);

// Checks `dataset_dir`'s detections.csv against `sizes` (ReadDetectionsCsv's rule): for an image
// size given from elsewhere (`calibrate --image-size`). Throws ConfigError naming the line.
void CheckDetectionsInsideImages(const std::filesystem::path& dataset_dir,
                                 const std::map<int, KnownImageSize>& sizes);

}  // namespace camnet
