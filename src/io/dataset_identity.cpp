#include "camnet/io/dataset_identity.h"

#include <cstdint>
#include <cstdio>

#include "camnet/io/dataset_layout.h"
#include "io/dataset_files.h"

namespace camnet {
namespace {

constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;
constexpr std::uint64_t kFnvPrime = 1099511628211ull;

void Hash(std::uint64_t* h, const std::string& bytes) {
  for (const char c : bytes) {
    *h ^= static_cast<unsigned char>(c);
    *h *= kFnvPrime;
  }
}

// The file's name and size go in before its bytes, so moving bytes from one file to the next
// changes the identity.
void HashFile(std::uint64_t* h, const std::filesystem::path& dir, const std::string& name) {
  const std::string bytes = dataset_files::ReadFileBytes(dir / name);
  Hash(h, name + '\n' + std::to_string(bytes.size()) + '\n');
  Hash(h, bytes);
}

}  // namespace

std::string DatasetIdentity(const std::filesystem::path& dataset_dir,
                            const std::vector<int>& cameras) {
  std::uint64_t h = kFnvOffset;
  HashFile(&h, dataset_dir, dataset_files::kDatasetYaml);
  HashFile(&h, dataset_dir, dataset_files::kTargetYaml);
  HashFile(&h, dataset_dir, dataset_files::kOdometryCsv);
  if (std::filesystem::exists(dataset_dir / dataset_files::kDetectionsCsv)) {
    HashFile(&h, dataset_dir, dataset_files::kDetectionsCsv);
  }
  for (const int cam : cameras) {
    const std::string list = CameraFolderName(cam) + "/data.csv";
    if (std::filesystem::exists(dataset_dir / list)) HashFile(&h, dataset_dir, list);
  }
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return text;
}

}  // namespace camnet
