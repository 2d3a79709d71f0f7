// Number formatting for user-facing messages.
#pragma once

#include <string>

namespace faultbench {

/// A number as messages show it: up to 15 significant digits, no trailing
/// zeros ("25", "0.175", "-3").
std::string FormatNumber(double value);

}  // namespace faultbench
