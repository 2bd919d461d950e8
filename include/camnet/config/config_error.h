#pragma once
// The one exception type for configuration and input-file problems.

#include <stdexcept>

namespace camnet {

// Thrown for any configuration or input-file problem. what() is
// "file:line:column: message" (1-based line and column) when the place is known.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace camnet
