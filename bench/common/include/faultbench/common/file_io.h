// Checked file output shared by every layer that writes results: a failure
// of the system (disk full, permission denied, read-only file system) is an
// IoError naming the file and the system's reason, never a bad-input error
// and never a short file left behind as if it were complete.
#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace faultbench {

/// A failure of the system the bench writes to or runs on (disk full,
/// permission denied, fork failed): the message names the file or call and
/// the system's reason (strerror). CLI exit code 3, never 2: the input is fine.
class IoError : public std::runtime_error {
 public:
  explicit IoError(const std::string& message) : std::runtime_error(message) {}
};

/// Writes all `size` bytes to `fd` (retrying short writes and EINTR).
/// Throws IoError "<file>: cannot write: <strerror>".
void WriteAll(int fd, const char* data, std::size_t size, const std::string& file);

/// Writes `text` to `path` atomically (`<path>.tmp` + fsync + rename), every
/// write, fsync, close and rename checked; on failure the temporary file is
/// removed and an existing `path` is left as it was. Throws IoError naming
/// the file and the system's reason.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

/// The streaming form of WriteFileAtomically, for files too large to hold as
/// one string (trace.csv): Write() appends to `<path>.tmp`, every write
/// checked; Commit() fsyncs, closes and renames it onto `path`. Destroyed
/// without Commit() (an exception on the way), the temporary file is
/// removed and `path` is left as it was. Throws IoError.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::filesystem::path path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void Write(const char* data, std::size_t size);
  void Write(const std::string& text) { Write(text.data(), text.size()); }
  void Commit();

 private:
  std::filesystem::path path_;
  std::string tmp_;
  int fd_ = -1;
};

}  // namespace faultbench
