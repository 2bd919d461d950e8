#include "camnet/sim/observation_source.h"

namespace camnet {
namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

std::vector<ImageObservation> ObservationSource::ObserveAll(
    const std::vector<ObservationRequest>& requests) const {
  std::vector<ImageObservation> out;
  out.reserve(requests.size());
  for (const ObservationRequest& r : requests) out.push_back(Observe(r));
  return out;
}

std::uint64_t ImageSeed(std::uint64_t run_seed, int cam, std::int64_t t_ns) {
  std::uint64_t h = SplitMix64(run_seed);
  h = SplitMix64(h ^ static_cast<std::uint64_t>(cam));
  return SplitMix64(h ^ static_cast<std::uint64_t>(t_ns));
}

}  // namespace camnet
