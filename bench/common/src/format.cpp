#include "faultbench/common/format.h"

#include <sstream>

namespace faultbench {

std::string FormatNumber(double value) {
  std::ostringstream out;
  out.precision(15);
  out << value;
  return out.str();
}

}  // namespace faultbench
