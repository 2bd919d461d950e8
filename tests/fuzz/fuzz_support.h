#pragma once
// What the fuzz targets share (docs/reliability.md, Fuzzing): a scratch folder per process for
// parsers that read files, a copy of the seed dataset to replace one file of, and the rule for
// what a parser may do with bad bytes.
//
// The rule: a parser given any bytes returns or throws a std::exception with a message (the
// CLI prints it and exits 1). A crash, a sanitizer report, a hang (libFuzzer's -timeout), a
// run past -rss_limit_mb, std::bad_alloc / std::length_error (an allocation sized by the
// input), an exception that is not a std::exception, or one with an empty message is a
// finding: the target aborts so libFuzzer saves the input.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>

namespace camnet::fuzz {

// A fresh folder under $TMPDIR (default /tmp) for this process, removed at exit.
const std::filesystem::path& ScratchDir();

// Writes `bytes` to `path` (plain stream: test code).
void WriteBytes(const std::filesystem::path& path, std::string_view bytes);

// A copy of tests/fuzz/data/<name> (a seed dataset or results folder) in the scratch folder,
// made on the first call.
const std::filesystem::path& TemplateFolder(const std::string& name);
// Replaces one file (relative to the template's folder) with `bytes`, after putting back the
// file the previous call replaced. Returns the file's path.
std::filesystem::path ReplaceTemplateFile(const std::string& name, const std::string& relative,
                                          std::string_view bytes);

// The bytes as text.
inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `parse` under the rule above.
template <typename Parse>
void ExpectCleanResult(Parse&& parse);

[[noreturn]] void Finding(const std::string& what);
void CheckMessage(const char* what);

template <typename Parse>
void ExpectCleanResult(Parse&& parse) {
  try {
    parse();
  } catch (const std::bad_alloc&) {
    Finding("std::bad_alloc: an allocation sized by the input");
  } catch (const std::length_error& e) {
    Finding(std::string("std::length_error: ") + e.what());
  } catch (const std::exception& e) {
    CheckMessage(e.what());
  } catch (...) {
    Finding("an exception that is not a std::exception");
  }
}

}  // namespace camnet::fuzz
