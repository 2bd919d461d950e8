#include "camnet/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace camnet {
namespace {

std::runtime_error Failure(const std::string& what, const std::filesystem::path& file, int error) {
  return std::runtime_error("cannot write '" + file.string() + "': " + what + ": " +
                            std::strerror(error));
}

// Closes the descriptor on every path out of WriteFileAtomically.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }
  // Closes now and reports close()'s error (a deferred write error shows up here).
  int Close() {
    const int result = ::close(fd_);
    fd_ = -1;
    return result;
  }

 private:
  int fd_;
};

void SyncFolder(const std::filesystem::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;  // some file systems do not open folders; the rename is done anyway
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents) {
  std::filesystem::path tmp = path;
  tmp += kAtomicTemporarySuffix;
  auto fail = [&](const std::string& what) {
    const int error = errno;
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    return Failure(what, path, error);
  };
  {
    Descriptor fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (fd.get() < 0) throw fail("cannot create '" + tmp.string() + "'");
    const char* data = contents.data();
    std::size_t left = contents.size();
    while (left > 0) {
      const ssize_t written = ::write(fd.get(), data, left);
      if (written < 0) {
        if (errno == EINTR) continue;
        throw fail("write failed");
      }
      data += written;
      left -= static_cast<std::size_t>(written);
    }
    if (::fsync(fd.get()) != 0) throw fail("fsync failed");
    if (fd.Close() != 0) throw fail("close failed");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) throw fail("cannot rename the temporary");
  SyncFolder(path.parent_path());
}

}  // namespace camnet
