#include "io/dataset_files.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "camnet/io/csv_reader.h"

namespace camnet::dataset_files {

std::string ReadFileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowFileError(path, 0, "cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace camnet::dataset_files
