#include "camnet/io/csv_format.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <system_error>

namespace camnet {

std::string FormatDouble(double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("FormatDouble: cannot write a non-finite number");
  }
  std::array<char, 32> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string FormatInt(std::int64_t value) {
  std::array<char, 24> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string FormatSecondsFromNs(std::int64_t t_ns) {
  // Split with the remainder's sign handled explicitly: -1 ns is "-0.000000001".
  const bool negative = t_ns < 0;
  const std::uint64_t magnitude =
      negative ? static_cast<std::uint64_t>(-(t_ns + 1)) + 1 : static_cast<std::uint64_t>(t_ns);
  std::array<char, 32> buffer;
  std::snprintf(buffer.data(), buffer.size(), "%s%llu.%09llu", negative ? "-" : "",
                static_cast<unsigned long long>(magnitude / 1000000000u),
                static_cast<unsigned long long>(magnitude % 1000000000u));
  return std::string(buffer.data());
}

bool ParseDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  const char* begin = text.data();
  // from_chars rejects a leading '+', which some writers emit.
  if (*begin == '+') ++begin;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(begin, end, *value);
  return result.ec == std::errc() && result.ptr == end && std::isfinite(*value);
}

bool ParseInt64(const std::string& text, std::int64_t* value) {
  if (text.empty()) return false;
  const char* begin = text.data();
  if (*begin == '+') ++begin;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(begin, end, *value);
  return result.ec == std::errc() && result.ptr == end;
}

bool ParseSecondsToNs(const std::string& text, std::int64_t* t_ns) {
  std::string s = text;
  bool negative = false;
  if (!s.empty() && s[0] == '-') {
    negative = true;
    s.erase(0, 1);
  }
  const std::size_t dot = s.find('.');
  const std::string whole = s.substr(0, dot);
  std::string fraction = dot == std::string::npos ? "" : s.substr(dot + 1);
  if (whole.empty() && fraction.empty()) return false;
  if (fraction.size() > 9) return false;
  for (char c : whole + fraction) {
    if (c < '0' || c > '9') return false;
  }
  fraction.append(9 - fraction.size(), '0');
  std::int64_t seconds = 0;
  std::int64_t nanos = 0;
  if (!whole.empty() && !ParseInt64(whole, &seconds)) return false;
  if (!ParseInt64(fraction, &nanos)) return false;
  constexpr std::int64_t kMaxSeconds = std::numeric_limits<std::int64_t>::max() / 1000000000 - 1;
  if (seconds > kMaxSeconds) return false;
  const std::int64_t magnitude = seconds * 1000000000 + nanos;
  *t_ns = negative ? -magnitude : magnitude;
  return true;
}

}  // namespace camnet
