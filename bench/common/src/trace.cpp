#include "faultbench/common/trace.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <limits>
#include <set>

#include "faultbench/common/error.h"
#include "faultbench/common/file_io.h"
#include "faultbench/common/sha256.h"

namespace faultbench {

Trace::Trace(std::vector<std::string> columns) : columns_(std::move(columns)) {
  std::set<std::string> seen;
  for (const std::string& c : columns_) {
    FB_CHECK(!c.empty(), "empty trace column name");
    FB_CHECK(seen.insert(c).second, "duplicate trace column '" << c << "'");
  }
}

std::span<double> Trace::AppendRow() {
  const size_t start = values_.size();
  values_.resize(start + num_columns(), 0.0);
  return std::span<double>(values_.data() + start, num_columns());
}

size_t Trace::ColumnIndex(std::string_view name) const {
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] == name) return i;
  }
  FB_CHECK(false, "trace has no column '" << name << "'");
  return 0;
}

bool Trace::HasColumn(std::string_view name) const {
  for (const std::string& c : columns_) {
    if (c == name) return true;
  }
  return false;
}

std::vector<double> Trace::Column(std::string_view name) const {
  const size_t c = ColumnIndex(name);
  std::vector<double> out(num_rows());
  for (size_t r = 0; r < out.size(); ++r) out[r] = at(r, c);
  return out;
}

namespace {

std::string HeaderLine(const std::vector<std::string>& columns) {
  std::string out;
  for (size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) out.push_back(',');
    out += columns[i];
  }
  out.push_back('\n');
  return out;
}

// Appends the CSV text of rows [begin, end) to `out`.
void AppendRows(std::span<const double> values, size_t cols, size_t begin, size_t end,
                std::string* out) {
  char buffer[32];
  for (size_t i = begin * cols; i < end * cols; ++i) {
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), values[i]);
    FB_CHECK(result.ec == std::errc(), "to_chars failed");
    out->append(buffer, result.ptr);
    out->push_back((i + 1) % cols == 0 ? '\n' : ',');
  }
}

}  // namespace

std::string Trace::ToCsv() const {
  std::string out = HeaderLine(columns_);
  if (num_columns() == 0) return out;
  out.reserve(values_.size() * 12 + out.size());
  AppendRows(values_, num_columns(), 0, num_rows(), &out);
  return out;
}

void Trace::WriteCsv(const std::filesystem::path& path) const {
  // Streamed in pieces of 1000 rows (a 40 s trace is ~55 MB of text), every
  // write checked; the file appears complete or not at all.
  AtomicFileWriter out(path);
  std::string chunk = HeaderLine(columns_);
  constexpr size_t kRowsPerChunk = 1000;
  for (size_t row = 0; num_columns() > 0 && row < num_rows(); row += kRowsPerChunk) {
    AppendRows(values_, num_columns(), row, std::min(num_rows(), row + kRowsPerChunk), &chunk);
    out.Write(chunk);
    chunk.clear();
  }
  if (!chunk.empty()) out.Write(chunk);
  out.Commit();
}

std::string Trace::Fingerprint() const {
  static_assert(std::numeric_limits<double>::is_iec559, "the fingerprint layout is IEEE 754 binary64");
  Sha256 hash;
  hash.Update(std::string_view("faultbench samples v1\n"));
  hash.Update(HeaderLine(columns_));
  if constexpr (std::endian::native == std::endian::little) {
    hash.Update(values_.data(), values_.size() * sizeof(double));
  } else {
    std::array<unsigned char, 8 * 512> buffer;
    for (size_t i = 0; i < values_.size();) {
      const size_t n = std::min<size_t>(512, values_.size() - i);
      for (size_t k = 0; k < n; ++k) {
        const uint64_t bits = std::bit_cast<uint64_t>(values_[i + k]);
        for (int b = 0; b < 8; ++b) buffer[8 * k + b] = static_cast<unsigned char>(bits >> (8 * b));
      }
      hash.Update(buffer.data(), 8 * n);
      i += n;
    }
  }
  return hash.HexDigest();
}

}  // namespace faultbench
