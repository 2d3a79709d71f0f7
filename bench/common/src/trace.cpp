#include "faultbench/common/trace.h"

#include <charconv>
#include <fstream>
#include <set>

#include "faultbench/common/error.h"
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

std::string Trace::ToCsv() const {
  std::string out;
  out.reserve(values_.size() * 12 + 64 * columns_.size());
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i > 0) out.push_back(',');
    out += columns_[i];
  }
  out.push_back('\n');
  char buffer[32];
  const size_t cols = num_columns();
  for (size_t i = 0; i < values_.size(); ++i) {
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), values_[i]);
    FB_CHECK(result.ec == std::errc(), "to_chars failed");
    out.append(buffer, result.ptr);
    out.push_back((i + 1) % cols == 0 ? '\n' : ',');
  }
  return out;
}

std::string Trace::Sha256() const { return Sha256Hex(ToCsv()); }

std::string Trace::WriteCsv(const std::filesystem::path& path) const {
  const std::string csv = ToCsv();
  std::ofstream out(path, std::ios::binary);
  out << csv;
  out.close();
  if (!out) throw InputError(path.string() + ": cannot write trace file");
  return Sha256Hex(csv);
}

}  // namespace faultbench
