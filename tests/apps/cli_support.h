#pragma once
// Runs the installed-by-build `camnet` executable the way a user would and
// captures what it prints, for end-to-end tests of the subcommands.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace camnet::testing {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

inline std::string CamnetBinary() {
  if (const char* env = std::getenv("CAMNET_BIN"); env != nullptr && *env != '\0') return env;
  return std::string(CAMNET_BINARY_DIR) + "/bin/camnet";
}

// Runs a shell command from the source directory (so config/ paths resolve).
inline CliResult RunInSourceDir(const std::string& command) {
  const std::string cmd = "cd '" + std::string(CAMNET_SOURCE_DIR) + "' && " + command + " 2>&1";
  CliResult result;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) result.output += buffer.data();
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// Runs `camnet <args>` from the source directory.
inline CliResult RunCamnet(const std::string& args) {
  std::string command = "'";  // += throughout: GCC 12 warns falsely on "..." + std::string&&
  command += CamnetBinary();
  command += "' ";
  command += args;
  return RunInSourceDir(command);
}

// A file's bytes ("" when it cannot be read).
inline std::string ReadBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace camnet::testing
