#include "faultbench/gate/determinism.h"

#include <cstring>

#include "faultbench/common/error.h"
#include "faultbench/common/format.h"

namespace faultbench {

std::optional<std::string> FirstTraceDifference(const Trace& a, const Trace& b, size_t rows) {
  FB_CHECK(a.columns() == b.columns(), "determinism: the two traces have different columns");
  for (const Trace* t : {&a, &b}) {
    if (t->num_rows() < rows) {
      return "only " + std::to_string(t->num_rows()) + " of " + std::to_string(rows) + " rows";
    }
  }
  const size_t time = a.HasColumn("t_s") ? a.ColumnIndex("t_s") : 0;
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < a.num_columns(); ++c) {
      const double x = a.at(r, c), y = b.at(r, c);
      if (std::memcmp(&x, &y, sizeof x) != 0) {
        return "t = " + FormatNumber(a.at(r, time)) + " s (row " + std::to_string(r) +
               "), column " + a.columns()[c] + ": " + FormatNumber(x) + " != " + FormatNumber(y);
      }
    }
  }
  return std::nullopt;
}

}  // namespace faultbench
