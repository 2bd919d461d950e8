// Strategies by name (camnet/explore/adaptive_strategy.h, MakeStrategy).

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "camnet/explore/adaptive_strategy.h"

namespace camnet {
namespace {

struct Spec {
  std::string name;
  bool has_lambda = false;
  double lambda = 0.0;
};

Spec ParseSpec(const std::string& spec) {
  Spec s;
  const std::size_t at = spec.find('@');
  s.name = spec.substr(0, at);
  const bool adaptive = s.name == "adaptive" || s.name == "bound";
  const bool heuristic = s.name == "depth" || s.name == "nearest" || s.name == "origin";
  if (!adaptive && !heuristic) {
    throw std::invalid_argument("unknown strategy '" + spec +
                                "' (known: depth, nearest, origin, adaptive[@lambda], "
                                "bound[@lambda])");
  }
  if (at == std::string::npos) return s;
  if (!adaptive) {
    throw std::invalid_argument("strategy '" + spec + "': only adaptive and bound take @lambda");
  }
  const std::string value = spec.substr(at + 1);
  char* end = nullptr;
  s.lambda = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(s.lambda) ||
      s.lambda < 0.0) {
    throw std::invalid_argument("strategy '" + spec + "': lambda '" + value +
                                "' is not a number >= 0");
  }
  s.has_lambda = true;
  return s;
}

}  // namespace

void CheckStrategySpec(const std::string& spec) { ParseSpec(spec); }

std::unique_ptr<Strategy> MakeStrategy(const std::string& spec,
                                       std::shared_ptr<const TargetModel> target,
                                       AdaptiveOptions options) {
  const Spec s = ParseSpec(spec);
  if (s.name != "adaptive" && s.name != "bound") return MakeHeuristicStrategy(s.name);
  if (s.has_lambda) options.lambda_start = options.lambda_end = s.lambda;
  if (s.name == "bound" && options.bound_sigma3_m <= 0.0) options.bound_sigma3_m = 0.10;
  if (s.name == "adaptive") options.bound_sigma3_m = 0.0;
  return MakeAdaptiveStrategy(std::move(target), options);
}

}  // namespace camnet
