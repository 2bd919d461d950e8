#pragma once
// The JSON form of a pooled NEES (PooledNees) that the NEES studies write: the sample count, the
// dof, the average, its chi-square band and whether the average lies inside it.

#include <nlohmann/json.hpp>

#include "camnet/experiment/study_statistics.h"

namespace camnet {

inline nlohmann::ordered_json PooledNeesJson(const PooledNees& p) {
  nlohmann::ordered_json o;
  o["runs"] = p.samples;
  o["dof"] = p.dof;
  o["average_nees"] = p.average;
  o["band"] = {p.band.lower, p.band.upper};
  o["inside"] = p.inside;
  return o;
}

}  // namespace camnet
