#pragma once
// Helpers shared by the unit tests: where the external reference data and the
// project's own files are.

#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

namespace camnet::testing {

// The external reference data (../shared/data next to the checkout, or
// $CAMNET_SHARED_DATA). Empty when absent: a user's clone has no such folder,
// so tests that need it must GTEST_SKIP.
inline std::filesystem::path SharedDataDir() {
  if (const char* env = std::getenv("CAMNET_SHARED_DATA"); env != nullptr && *env != '\0') {
    std::filesystem::path p(env);
    return std::filesystem::is_directory(p) ? p : std::filesystem::path();
  }
  std::filesystem::path p = std::filesystem::path(CAMNET_SOURCE_DIR) / ".." / "shared" / "data";
  return std::filesystem::is_directory(p) ? std::filesystem::canonical(p) : std::filesystem::path();
}

inline std::filesystem::path SourceDir() { return CAMNET_SOURCE_DIR; }

// A uniform draw in [lo, hi). One definition for every test folder's helpers: a unity build
// puts several test files, and the helper headers they include, in one translation unit.
inline double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace camnet::testing

// Skips the current test when ../shared/data (or the named sub-folder) is missing.
#define CAMNET_REQUIRE_SHARED_DATA(sub)                                             \
  const std::filesystem::path shared_data_dir = ::camnet::testing::SharedDataDir(); \
  if (shared_data_dir.empty() || !std::filesystem::exists(shared_data_dir / (sub))) \
  GTEST_SKIP() << "external data '" << (sub)                                        \
               << "' not found (set CAMNET_SHARED_DATA or place ../shared/data)"
