#pragma once
// The one way camnet writes a file: the bytes go to "<path>.tmp" in the same folder, are
// flushed to the disk (fsync), and the temporary is renamed over `path`; then the folder itself
// is synced so the rename survives a power cut. A reader, or a crash at any moment, sees the
// old file or the new one, never a mix or a cut. Every writer of the project goes through here.

#include <filesystem>
#include <string>
#include <string_view>

namespace camnet {

// Writes `contents` to `path` atomically as above. The folder must exist. Throws
// std::runtime_error naming the file and the system's reason (e.g. "No space left on
// device") when any step fails; the temporary is removed and `path` is left as it was.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

// The suffix of the temporary next to the file being written (".tmp").
inline constexpr const char* kAtomicTemporarySuffix = ".tmp";

}  // namespace camnet
