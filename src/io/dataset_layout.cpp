#include "camnet/io/dataset_layout.h"

#include <stdexcept>

namespace camnet {

std::string CameraFolderName(int cam) { return "cam" + std::to_string(cam); }

std::filesystem::path CameraImageFolder(const std::filesystem::path& dataset_dir, int cam) {
  return dataset_dir / CameraFolderName(cam) / "data";
}

std::filesystem::path ImagePath(const std::filesystem::path& dataset_dir, int cam,
                                const ImageRecord& record) {
  return CameraImageFolder(dataset_dir, cam) / record.file;
}

ImageSize CameraImageSize(const Dataset& dataset, const std::filesystem::path& dataset_dir,
                          int cam) {
  const auto images = dataset.images.find(cam);
  if (!dataset_dir.empty() && images != dataset.images.end() && !images->second.empty()) {
    if (const auto size = ReadPngSize(ImagePath(dataset_dir, cam, images->second.front()))) {
      return *size;
    }
  }
  if (dataset.groundtruth) {
    if (const CameraTruth* truth = dataset.groundtruth->FindCamera(cam)) {
      return ImageSize{truth->camera.width, truth->camera.height};
    }
  }
  throw std::runtime_error("camera " + std::to_string(cam) +
                           ": image size unknown (no readable PNG and no ground truth)");
}

}  // namespace camnet
