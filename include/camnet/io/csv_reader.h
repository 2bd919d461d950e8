#pragma once
// Strict reading of the small comma-separated files of a dataset
// (odometry.csv, detections.csv, EuRoC's data.csv, ...). Every problem throws
// ConfigError "file:line: what is wrong", so a malformed or truncated file
// says where it broke instead of yielding zeros.
//
// Rules: the first line must be the expected '#' header; blank lines are not
// allowed; every line, the last included, ends with '\n' (a missing final
// newline means the file was cut short); fields are trimmed of spaces and a
// trailing '\r' (files edited on Windows stay readable).

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace camnet {

class CsvReader {
 public:
  // Opens `file` and checks its header equals `expected_header` (compared
  // without spaces). Throws ConfigError if the file is missing or the header
  // differs. `delimiter` is ',' for CSV, ' ' for TUM-style whitespace tables
  // (runs of spaces/tabs then count as one separator).
  CsvReader(const std::filesystem::path& file, const std::string& expected_header,
            char delimiter = ',');

  // Moves to the next row; false at the end of the file.
  bool Next();

  // Throws unless the current row has exactly n fields.
  void ExpectFields(std::size_t n) const;
  std::size_t NumFields() const { return fields_.size(); }

  // Field i converted; throws "file:line: field i (<name>): expected ..."
  // for anything that is not entirely a number of that type (or not finite).
  std::int64_t Int64(std::size_t i, const char* name) const;
  int Int(std::size_t i, const char* name) const;
  double Double(std::size_t i, const char* name) const;
  const std::string& String(std::size_t i, const char* name) const;

  // The 1-based line number of the current row.
  std::size_t line() const { return line_; }
  // Number of rows read so far.
  std::size_t rows() const { return rows_; }
  const std::filesystem::path& file() const { return file_; }

  // Throws ConfigError "file:line: message" at the current row.
  [[noreturn]] void Fail(const std::string& message) const;

 private:
  void CheckIndex(std::size_t i, const char* name) const;
  void Split(std::string_view text);

  std::filesystem::path file_;
  std::ifstream in_;
  char delimiter_;
  std::size_t line_ = 0;
  std::size_t rows_ = 0;
  std::vector<std::string> fields_;
};

// Throws ConfigError "file:line: message" (line 0 omits the line).
[[noreturn]] void ThrowFileError(const std::filesystem::path& file, std::size_t line,
                                 const std::string& message);

}  // namespace camnet
