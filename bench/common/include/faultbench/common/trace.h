// A run's trace: fixed, named columns sampled at the control rate, kept in
// memory and written as CSV. Its SHA-256 identifies the run bit for bit.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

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
  /// (std::to_chars), so the text, and its hash, is a bit-exact image.
  std::string ToCsv() const;
  /// SHA-256 of ToCsv(), lower-case hex.
  std::string Sha256() const;
  /// Writes ToCsv() to `path` and returns its SHA-256. Throws InputError if
  /// the file cannot be written.
  std::string WriteCsv(const std::filesystem::path& path) const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> values_;
};

}  // namespace faultbench
