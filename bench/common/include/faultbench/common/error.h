// The two error types of faultbench and the always-on invariant check.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace faultbench {

/// Bad input from a user: a case file, URDF, golden file, CLI argument or
/// controller parameter. The message names the file, the element or JSON
/// pointer, the offending value and what is allowed. CLI exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// A broken internal invariant of the bench itself (a bug). CLI exit code 3.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& message) : std::logic_error(message) {}
};

namespace detail {
[[noreturn]] void ThrowInternal(const char* condition, const char* file, int line,
                                const std::string& message);
}  // namespace detail

}  // namespace faultbench

/// Always-on internal invariant (not compiled out in release builds). Use for
/// conditions a user cannot trigger; user input is validated with InputError.
#define FB_CHECK(condition, message)                                             \
  do {                                                                           \
    if (!(condition)) {                                                          \
      std::ostringstream fb_check_stream_;                                       \
      fb_check_stream_ << message;                                               \
      ::faultbench::detail::ThrowInternal(#condition, __FILE__, __LINE__,        \
                                          fb_check_stream_.str());               \
    }                                                                            \
  } while (false)
