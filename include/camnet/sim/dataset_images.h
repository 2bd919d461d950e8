#pragma once
// Rendering the images of a simulated run into a dataset folder
// (cam<i>/data/<t_ns>.png, EuRoC layout), on several threads. Each image
// depends only on its request (its seed included), so the files are the same
// whatever the thread count or scheduling.

#include <filesystem>
#include <functional>
#include <map>
#include <vector>

#include "camnet/io/dataset.h"
#include "camnet/sim/observation_source.h"
#include "camnet/sim/renderer.h"
#include "camnet/world/world_camera.h"

namespace camnet {

// Renders every request with `renderer` and writes it as 8-bit grey PNG.
// Returns the image records per camera (time-ordered, file names relative to
// cam<i>/data/). `threads` < 1 means one per hardware thread. `progress` (may
// be empty) gets the fraction done, called from the calling thread only.
// Throws std::runtime_error if a file cannot be written, std::out_of_range for
// a request of an unknown camera.
std::map<int, std::vector<ImageRecord>> RenderDatasetImages(
    const std::filesystem::path& dataset_dir, const Renderer& renderer,
    const std::vector<WorldCamera>& cameras, const std::vector<ObservationRequest>& requests,
    int threads, const std::function<void(double)>& progress = {});

// The file name of an image taken at t_ns: "<t_ns>.png".
std::string ImageFileName(std::int64_t t_ns);

}  // namespace camnet
