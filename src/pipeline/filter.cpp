// Stage 2 of the mapping pipeline, batch: a whole preparation replayed through the estimator
// feed (camnet/pipeline/mapping_pipeline.h).

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "camnet/odometry/odometry_model.h"
#include "camnet/pipeline/mapping_pipeline.h"
#include "camnet/target/target_config.h"
#include "pipeline/estimator_feed.h"

namespace camnet {

std::int64_t InitialTimeNs(const Dataset& dataset) {
  if (dataset.odometry.empty()) {
    throw std::invalid_argument("dataset '" + dataset.name + "' has no odometry");
  }
  return dataset.odometry.front().t_ns;
}

MappingRun MappingPipeline::Filter(const Dataset& dataset, const PreparedRun& prepared,
                                   Estimator& estimator, const std::string& source,
                                   const PipelineProgress& progress) const {
  if (prepared.measurements.size() != prepared.measurement_detection.size() ||
      prepared.measurements.size() != prepared.measurement_shared_covariance.size()) {
    throw std::invalid_argument("MappingPipeline::Filter: inconsistent preparation");
  }
  pipeline_internal::EstimatorFeed feed(
      estimator, source, dataset.initial_pose, InitialTimeNs(dataset),
      OdometryModel(dataset.odometry_noise), options_, /*dead_reckoning=*/true);
  // The cameras whose first sighting's robot pose a back-end may hold, by that sighting's time.
  std::vector<std::pair<std::int64_t, int>> placement_times;
  for (const auto& [cam, placement] : prepared.delayed_placements) {
    placement_times.emplace_back(placement.measurement.t_ns, cam);
  }
  std::sort(placement_times.begin(), placement_times.end());
  std::size_t next_placement = 0;
  std::size_t next = 0;
  const auto& z_all = prepared.measurements;
  const std::size_t num_records = dataset.odometry.size();
  for (std::size_t k = 0; k < num_records; ++k) {
    feed.Propagate(dataset.odometry[k]);
    const std::int64_t t_next = k + 1 < num_records ? dataset.odometry[k + 1].t_ns
                                                    : std::numeric_limits<std::int64_t>::max();
    for (;
         next_placement < placement_times.size() && placement_times[next_placement].first < t_next;
         ++next_placement) {
      feed.Hold(placement_times[next_placement].second, placement_times[next_placement].first);
    }
    for (; next < z_all.size() && z_all[next].t_ns < t_next; ++next) {
      const RelativePoseMeasurement& z = z_all[next];
      const Observation observation{z, &prepared.detections[prepared.measurement_detection[next]],
                                    prepared.measurement_shared_covariance[next]};
      std::optional<Observation> placement;
      if (const auto it = prepared.delayed_placements.find(z.cam);
          it != prepared.delayed_placements.end()) {
        placement = Observation{it->second.measurement, &prepared.detections[it->second.detection],
                                it->second.shared_covariance};
      }
      feed.Measure(observation, &prepared.calibrations.at(z.cam).result.camera,
                   placement ? &*placement : nullptr);
    }
    if (progress && (k + 1 == num_records || k % 1024 == 0)) progress("filter", k + 1, num_records);
  }
  MappingRun run = feed.Result(dataset.name, prepared.calibrations);
  run.results.dataset_id = dataset.id;
  return run;
}

MappingRun MappingPipeline::Run(const Dataset& dataset, const std::filesystem::path& dataset_dir,
                                Estimator& estimator, const std::string& source,
                                const PipelineProgress& progress) const {
  const TargetModel target = LoadTarget(dataset.target_config);
  const PreparedRun prepared = Prepare(dataset, dataset_dir, target, progress);
  return Filter(dataset, prepared, estimator, source, progress);
}

MappingPipeline::MappingPipeline(MappingPipelineOptions options) : options_(std::move(options)) {
  options_.Validate();
}

}  // namespace camnet
