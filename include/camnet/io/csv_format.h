#pragma once
// Number formatting for camnet's text files. Doubles are written as the
// shortest decimal that reads back to the same bits (std::to_chars), which is
// lossless like "%.17g" but keeps 0.1 as "0.1". The result never depends on
// the locale, so the same data always gives the same bytes.

#include <cstdint>
#include <string>

namespace camnet {

// Shortest round-trip representation; throws std::invalid_argument for NaN or
// infinity (no camnet file stores them).
std::string FormatDouble(double value);
std::string FormatInt(std::int64_t value);

// Nanoseconds as exact decimal seconds: 1500000000 -> "1.500000000".
std::string FormatSecondsFromNs(std::int64_t t_ns);

// Parses a whole string as a number (std::from_chars, no locale); false if
// anything is left over, it is empty, or (double) it is not finite.
bool ParseDouble(const std::string& text, double* value);
bool ParseInt64(const std::string& text, std::int64_t* value);
// Exact decimal seconds ("12.5", "3", "1.000000001") to nanoseconds; false
// for more than 9 decimals, a sign other than a leading '-', or overflow.
bool ParseSecondsToNs(const std::string& text, std::int64_t* t_ns);

}  // namespace camnet
