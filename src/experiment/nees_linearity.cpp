#include "camnet/experiment/nees_linearity.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "experiment/pooled_nees_json.h"

namespace camnet {
namespace {

using Json = nlohmann::ordered_json;

struct SplitValues {
  std::vector<double> nees, shadow, nonlinear, propagation, placement, update, placement_update;
  void Add(const EkfNeesSplit& s) {
    nees.push_back(s.nees);
    shadow.push_back(s.shadow_nees);
    nonlinear.push_back(s.nonlinear_nees);
    propagation.push_back(s.propagation_nees);
    placement.push_back(s.placement_nees);
    update.push_back(s.update_nees);
    placement_update.push_back(s.placement_and_update_nees);
  }
  NeesSplitSummary Pool(int dof) const {
    return {PoolNees(nees, dof),
            PoolNees(shadow, dof),
            PoolNees(nonlinear, dof),
            PoolNees(propagation, dof),
            PoolNees(placement, dof),
            PoolNees(update, dof),
            PoolNees(placement_update, dof)};
  }
};

struct UpdateValues {
  std::vector<double> innovation, linear, nonlinear, shadow, measurement, nonlinear_measurement,
      posterior, heading2;
  int accepted = 0;
  void Add(const EkfUpdateLinearity& u) {
    innovation.push_back(u.innovation_chi2);
    linear.push_back(u.linear_chi2);
    nonlinear.push_back(u.nonlinear_chi2);
    shadow.push_back(u.shadow_chi2);
    measurement.push_back(u.measurement_chi2);
    nonlinear_measurement.push_back(u.nonlinear_measurement_chi2);
    heading2.push_back(u.heading_error_rad * u.heading_error_rad);
    if (u.accepted) {
      ++accepted;
      posterior.push_back(u.posterior_nonlinear);
    }
  }
  UpdateLinearitySummary Summary() const {
    UpdateLinearitySummary s;
    s.updates = static_cast<int>(innovation.size());
    s.accepted = accepted;
    s.innovation_chi2 = FiniteMean(innovation);
    s.linear_chi2 = FiniteMean(linear);
    s.nonlinear_chi2 = FiniteMean(nonlinear);
    s.nonlinear_chi2_median = FiniteMedian(nonlinear);
    s.shadow_chi2 = FiniteMean(shadow);
    s.measurement_chi2 = FiniteMean(measurement);
    s.nonlinear_measurement_chi2 = FiniteMean(nonlinear_measurement);
    s.nonlinear_measurement_chi2_median = FiniteMedian(nonlinear_measurement);
    s.posterior_nonlinear = FiniteMean(posterior);
    s.heading_error_rms_rad = std::sqrt(FiniteMean(heading2));
    return s;
  }
};

Json SplitJson(const NeesSplitSummary& s) {
  Json o;
  o["nees"] = PooledNeesJson(s.nees);
  o["shadow"] = PooledNeesJson(s.shadow);
  o["nonlinear"] = PooledNeesJson(s.nonlinear);
  o["nonlinear_from_propagation"] = PooledNeesJson(s.propagation);
  o["nonlinear_from_placement"] = PooledNeesJson(s.placement);
  o["nonlinear_from_update"] = PooledNeesJson(s.update);
  o["nonlinear_from_placement_and_update"] = PooledNeesJson(s.placement_and_update);
  return o;
}

Json UpdatesJson(const UpdateLinearitySummary& s) {
  Json o;
  o["updates"] = s.updates;
  o["accepted"] = s.accepted;
  o["innovation_chi2"] = s.innovation_chi2;
  o["linear_chi2"] = s.linear_chi2;
  o["nonlinear_chi2"] = s.nonlinear_chi2;
  o["nonlinear_chi2_median"] = s.nonlinear_chi2_median;
  o["shadow_chi2"] = s.shadow_chi2;
  o["measurement_chi2"] = s.measurement_chi2;
  o["nonlinear_measurement_chi2"] = s.nonlinear_measurement_chi2;
  o["nonlinear_measurement_chi2_median"] = s.nonlinear_measurement_chi2_median;
  o["posterior_nonlinear"] = s.posterior_nonlinear;
  o["heading_error_rms_rad"] = s.heading_error_rms_rad;
  return o;
}

}  // namespace

LinearityStudySummary SummarizeLinearity(const std::vector<EkfLinearityReport>& reports) {
  std::map<int, SplitValues> cameras;
  SplitValues pooled, robot;
  std::map<std::pair<int, int>, UpdateValues> groups;
  UpdateValues revisit_first, all;
  for (const EkfLinearityReport& report : reports) {
    for (const EkfNeesSplit& c : report.cameras) {
      cameras[c.cam].Add(c);
      pooled.Add(c);
    }
    robot.Add(report.robot);
    for (const EkfUpdateLinearity& u : report.updates) {
      groups[{u.cam, std::min(u.pass, 3)}].Add(u);
      all.Add(u);
      if (u.first_of_pass && u.pass >= 1) revisit_first.Add(u);
    }
  }
  LinearityStudySummary s;
  for (const auto& [cam, v] : cameras) s.cameras[cam] = v.Pool(6);
  s.cameras_pooled = pooled.Pool(6);
  s.robot_final = robot.Pool(3);
  for (const auto& [key, v] : groups) s.by_camera_pass[key] = v.Summary();
  s.revisit_first = revisit_first.Summary();
  s.all = all.Summary();
  return s;
}

std::string LinearitySummaryJson(const LinearityStudySummary& s) {
  Json j;
  for (const auto& [cam, split] : s.cameras) j["cameras"][std::to_string(cam)] = SplitJson(split);
  j["cameras_pooled"] = SplitJson(s.cameras_pooled);
  j["robot_final"] = SplitJson(s.robot_final);
  for (const auto& [key, u] : s.by_camera_pass) {
    Json g = UpdatesJson(u);
    g["cam"] = key.first;
    g["pass"] = key.second;
    j["updates_by_camera_pass"].push_back(g);
  }
  j["revisit_first_updates"] = UpdatesJson(s.revisit_first);
  j["all_updates"] = UpdatesJson(s.all);
  return j.dump(2);
}

std::string LinearityUpdatesCsv(const std::vector<int>& seeds,
                                const std::vector<EkfLinearityReport>& reports) {
  if (seeds.size() != reports.size()) {
    throw std::invalid_argument("LinearityUpdatesCsv: " + std::to_string(seeds.size()) +
                                " seeds for " + std::to_string(reports.size()) + " reports");
  }
  std::string out =
      "seed,cam,t_ns,accepted,first_of_pass,pass,innovation_chi2,linear_chi2,nonlinear_chi2,"
      "measurement_chi2,nonlinear_measurement_chi2,shadow_chi2,posterior_nonlinear,heading_error_"
      "rad,distance_m\n";
  char line[512];
  for (std::size_t i = 0; i < reports.size(); ++i) {
    for (const EkfUpdateLinearity& u : reports[i].updates) {
      std::snprintf(line, sizeof line,
                    "%d,%d,%lld,%d,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", seeds[i],
                    u.cam, static_cast<long long>(u.t_ns), u.accepted ? 1 : 0,
                    u.first_of_pass ? 1 : 0, u.pass, u.innovation_chi2, u.linear_chi2,
                    u.nonlinear_chi2, u.measurement_chi2, u.nonlinear_measurement_chi2,
                    u.shadow_chi2, u.posterior_nonlinear, u.heading_error_rad, u.distance_m);
      out += line;
    }
  }
  return out;
}

}  // namespace camnet
