#include "fuzz/fuzz_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>

namespace camnet::fuzz {
namespace {

namespace fs = std::filesystem;

void RemoveScratch() {
  std::error_code ignored;
  fs::remove_all(ScratchDir(), ignored);
}

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Files of a template replaced by the last input (full paths), with their original bytes.
std::map<std::string, std::string>& Replaced() {
  static std::map<std::string, std::string> replaced;
  return replaced;
}

}  // namespace

const fs::path& ScratchDir() {
  static const fs::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern =
        std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/camnet_fuzz_XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) {
      std::perror("mkdtemp");
      std::abort();
    }
    std::atexit(RemoveScratch);
    return fs::path(pattern);
  }();
  return dir;
}

void WriteBytes(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) Finding("cannot write the scratch file " + path.string());
}

const fs::path& TemplateFolder(const std::string& name) {
  static std::map<std::string, fs::path> copies;
  auto it = copies.find(name);
  if (it == copies.end()) {
    const fs::path copy = ScratchDir() / name;
    fs::copy(fs::path(CAMNET_SOURCE_DIR) / "tests/fuzz/data" / name, copy,
             fs::copy_options::recursive);
    it = copies.emplace(name, copy).first;
  }
  return it->second;
}

fs::path ReplaceTemplateFile(const std::string& name, const std::string& relative,
                             std::string_view bytes) {
  // Put back what the previous input replaced, so each input changes exactly one file.
  for (const auto& [path, original] : Replaced()) WriteBytes(path, original);
  Replaced().clear();
  const fs::path file = TemplateFolder(name) / relative;
  Replaced()[file.string()] = ReadAll(file);
  WriteBytes(file, bytes);
  return file;
}

void Finding(const std::string& what) {
  std::fprintf(stderr, "camnet fuzz finding: %s\n", what.c_str());
  std::abort();
}

void CheckMessage(const char* what) {
  if (what == nullptr || std::strlen(what) == 0) Finding("an exception with an empty message");
  // CAMNET_FUZZ_VERBOSE=1 prints each message (to see what a seed or a saved input runs into).
  static const bool verbose = std::getenv("CAMNET_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "camnet fuzz: error: %s\n", what);
}

}  // namespace camnet::fuzz
