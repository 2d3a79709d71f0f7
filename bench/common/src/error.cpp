#include "faultbench/common/error.h"

namespace faultbench::detail {

void ThrowInternal(const char* condition, const char* file, int line,
                   const std::string& message) {
  std::ostringstream out;
  out << file << ":" << line << ": internal check failed: " << condition;
  if (!message.empty()) out << ": " << message;
  throw InternalError(out.str());
}

}  // namespace faultbench::detail
