#include "camnet/io/csv_reader.h"

#include <algorithm>
#include <limits>

#include "camnet/config/config_node.h"
#include "camnet/io/csv_format.h"

namespace camnet {
namespace {

std::string Trim(std::string_view text) {
  std::size_t begin = 0;
  std::size_t end = text.size();
  while (begin < end && (text[begin] == ' ' || text[begin] == '\t')) ++begin;
  while (end > begin && (text[end - 1] == ' ' || text[end - 1] == '\t' || text[end - 1] == '\r')) {
    --end;
  }
  return std::string(text.substr(begin, end - begin));
}

std::string WithoutSpaces(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c != ' ' && c != '\t' && c != '\r') out.push_back(c);
  }
  return out;
}

}  // namespace

void ThrowFileError(const std::filesystem::path& file, std::size_t line,
                    const std::string& message) {
  std::string where = file.string();
  if (line > 0) where += ":" + std::to_string(line);
  throw ConfigError(where + ": " + message);
}

CsvReader::CsvReader(const std::filesystem::path& file, const std::string& expected_header,
                     char delimiter)
    : file_(file), in_(file, std::ios::binary), delimiter_(delimiter) {
  if (!in_) ThrowFileError(file_, 0, "cannot open file");
  std::string header;
  if (!std::getline(in_, header))
    ThrowFileError(file_, 1, "empty file (expected the header '" + expected_header + "')");
  line_ = 1;
  if (in_.eof()) Fail("truncated: the header line has no newline");
  if (WithoutSpaces(header) != WithoutSpaces(expected_header)) {
    Fail("expected the header '" + expected_header + "', got '" + Trim(header) + "'");
  }
}

bool CsvReader::Next() {
  std::string text;
  if (!std::getline(in_, text)) return false;
  ++line_;
  // getline stops at EOF without a newline only on the last, cut-off line.
  if (in_.eof()) Fail("truncated: last line has no newline");
  if (Trim(text).empty()) Fail("empty line");
  Split(text);
  ++rows_;
  return true;
}

void CsvReader::Split(std::string_view text) {
  fields_.clear();
  if (delimiter_ == ' ') {
    std::size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
      const std::size_t begin = i;
      while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '\r') ++i;
      if (i > begin) fields_.emplace_back(text.substr(begin, i - begin));
    }
    return;
  }
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = text.find(delimiter_, begin);
    fields_.push_back(Trim(
        text.substr(begin, end == std::string_view::npos ? text.size() - begin : end - begin)));
    if (end == std::string_view::npos) break;
    begin = end + 1;
  }
}

void CsvReader::ExpectFields(std::size_t n) const {
  if (fields_.size() != n) {
    Fail("expected " + std::to_string(n) + " fields, got " + std::to_string(fields_.size()));
  }
}

void CsvReader::CheckIndex(std::size_t i, const char* name) const {
  if (i >= fields_.size()) {
    Fail("missing field " + std::to_string(i + 1) + " (" + name + ")");
  }
}

std::int64_t CsvReader::Int64(std::size_t i, const char* name) const {
  CheckIndex(i, name);
  std::int64_t value = 0;
  if (!ParseInt64(fields_[i], &value)) {
    Fail(std::string("field ") + std::to_string(i + 1) + " (" + name +
         "): expected an integer, got '" + fields_[i] + "'");
  }
  return value;
}

int CsvReader::Int(std::size_t i, const char* name) const {
  const std::int64_t value = Int64(i, name);
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    Fail(std::string("field ") + std::to_string(i + 1) + " (" + name + "): " + fields_[i] +
         " is out of range");
  }
  return static_cast<int>(value);
}

double CsvReader::Double(std::size_t i, const char* name) const {
  CheckIndex(i, name);
  double value = 0.0;
  if (!ParseDouble(fields_[i], &value)) {
    Fail(std::string("field ") + std::to_string(i + 1) + " (" + name +
         "): expected a finite number, got '" + fields_[i] + "'");
  }
  return value;
}

const std::string& CsvReader::String(std::size_t i, const char* name) const {
  CheckIndex(i, name);
  if (fields_[i].empty()) {
    Fail(std::string("field ") + std::to_string(i + 1) + " (" + name + ") is empty");
  }
  return fields_[i];
}

void CsvReader::Fail(const std::string& message) const { ThrowFileError(file_, line_, message); }

}  // namespace camnet
