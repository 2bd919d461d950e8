#include "camnet/io/dataset_layout.h"

#include <stdexcept>

#include "camnet/config/config_error.h"
#include "io/dataset_files.h"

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

std::map<int, KnownImageSize> KnownImageSizes(const Dataset& dataset,
                                              const std::filesystem::path& dataset_dir) {
  std::map<int, KnownImageSize> sizes;
  const std::filesystem::path cameras_yaml =
      dataset_dir / dataset_files::kGroundTruthDir / dataset_files::kCamerasYaml;
  for (const int cam : dataset.cameras) {
    const CameraTruth* truth = dataset.groundtruth ? dataset.groundtruth->FindCamera(cam) : nullptr;
    const auto images = dataset.images.find(cam);
    if (images != dataset.images.end() && !images->second.empty()) {
      const std::filesystem::path first = ImagePath(dataset_dir, cam, images->second.front());
      if (const auto size = ReadPngSize(first)) {
        if (truth != nullptr &&
            (truth->camera.width != size->width || truth->camera.height != size->height)) {
          throw ConfigError(first.string() + ": the image is " + std::to_string(size->width) + "x" +
                            std::to_string(size->height) + " px, but " + cameras_yaml.string() +
                            " gives camera " + std::to_string(cam) + " a resolution of " +
                            std::to_string(truth->camera.width) + "x" +
                            std::to_string(truth->camera.height) +
                            ": the images and the ground truth do not belong together");
        }
        sizes[cam] = KnownImageSize{*size, first.string()};
        continue;
      }
    }
    if (truth != nullptr) {
      sizes[cam] = KnownImageSize{
          ImageSize{truth->camera.width, truth->camera.height},
          cameras_yaml.string() + " (resolution of camera " + std::to_string(cam) + ")"};
    }
  }
  return sizes;
}

void CheckDetectionsInsideImages(const std::filesystem::path& dataset_dir,
                                 const std::map<int, KnownImageSize>& sizes) {
  ReadDetectionsCsv(dataset_dir / dataset_files::kDetectionsCsv, sizes);
}

}  // namespace camnet
