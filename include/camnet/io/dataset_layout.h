#pragma once
// Where a dataset folder keeps its cameras' images (the layout of camnet/io/dataset.h), so every
// reader, writer and the live session find them the same way.

#include <filesystem>
#include <string>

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

}  // namespace camnet
