#include "faultbench/common/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "faultbench/common/error.h"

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
  AtomicFileWriter out(path);
  out.Write(text);
  out.Commit();
}

AtomicFileWriter::AtomicFileWriter(std::filesystem::path path)
    : path_(std::move(path)), tmp_(path_.string() + ".tmp") {
  ::unlink(tmp_.c_str());
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(Errno(tmp_ + ": cannot create"));
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFileWriter::Write(const char* data, std::size_t size) {
  FB_CHECK(fd_ >= 0, tmp_ << ": written after Commit()");
  WriteAll(fd_, data, size, tmp_);
}

void AtomicFileWriter::Commit() {
  FB_CHECK(fd_ >= 0, tmp_ << ": committed twice");
  if (::fsync(fd_) != 0) throw IoError(Errno(tmp_ + ": cannot write (fsync)"));
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const std::string reason = Errno(tmp_ + ": cannot write (close)");
    ::unlink(tmp_.c_str());
    throw IoError(reason);
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string reason = Errno(tmp_ + ": cannot rename to " + path_.string());
    ::unlink(tmp_.c_str());
    throw IoError(reason);
  }
}

}  // namespace faultbench
