// A run's trace: fixed, named columns sampled at the control rate, kept in
// memory and written as CSV when asked. Its fingerprint (SHA-256 over the
// samples, Fingerprint()) identifies the run bit for bit.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "faultbench/common/large_buffer.h"

namespace faultbench {

/// Row-major table of doubles with named columns.
class Trace {
 public:
  Trace() = default;
  /// Column names must be unique and non-empty (checked).
  explicit Trace(std::vector<std::string> columns);

  const std::vector<std::string>& columns() const { return columns_; }
  size_t num_columns() const { return columns_.size(); }
  size_t num_rows() const { return num_columns() == 0 ? 0 : values_.size() / num_columns(); }

  void Reserve(size_t rows) { values_.reserve(rows * num_columns()); }
  /// Appends a zero row and returns it for filling.
  std::span<double> AppendRow();

  double at(size_t row, size_t column) const { return values_[row * num_columns() + column]; }
  /// Index of a column; throws InternalError if absent.
  size_t ColumnIndex(std::string_view name) const;
  bool HasColumn(std::string_view name) const;
  /// All values of one column.
  std::vector<double> Column(std::string_view name) const;

  /// CSV text: a header line of column names, then one line per row. Numbers
  /// are written in the shortest form that reads back to the same double
  /// (std::to_chars), so the text is a bit-exact image of the samples
  /// (except NaN payloads and signs, which no text keeps).
  std::string ToCsv() const;
  /// Writes ToCsv() to `path`, in pieces (the whole text is never held in
  /// memory), atomically (AtomicFileWriter: every write checked, no partial
  /// file left). Throws IoError naming the file and the system's reason.
  void WriteCsv(const std::filesystem::path& path) const;
  /// The determinism fingerprint: lower-case hex SHA-256 of the bytes
  ///   "faultbench samples v1\n" + the column names joined by ',' + "\n"
  /// followed by every sample in row order (row 0 column 0, row 0 column 1,
  /// ...) as IEEE 754 binary64, little-endian, 8 bytes each. Independent of
  /// whether or how the trace is written.
  std::string Fingerprint() const;

 private:
  std::vector<std::string> columns_;
  // Reserved once for the whole run (Reserve): a large block of its own.
  std::vector<double, LargeBufferAllocator<double>> values_;
};

}  // namespace faultbench
