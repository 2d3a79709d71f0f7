#include "faultbench/common/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace faultbench {

namespace {

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

void WriteAll(int fd, const char* data, std::size_t size, const std::string& file) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(Errno(file + ": cannot write"));
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::string tmp = path.string() + ".tmp";
  ::unlink(tmp.c_str());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(Errno(tmp + ": cannot create"));
  try {
    WriteAll(fd, text.data(), text.size(), tmp);
    if (::fsync(fd) != 0) throw IoError(Errno(tmp + ": cannot write (fsync)"));
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    const std::string reason = Errno(tmp + ": cannot write (close)");
    ::unlink(tmp.c_str());
    throw IoError(reason);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = Errno(tmp + ": cannot rename to " + path.string());
    ::unlink(tmp.c_str());
    throw IoError(reason);
  }
}

}  // namespace faultbench
