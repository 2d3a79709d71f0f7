// Nondeterminism detection: the suite re-runs a short prefix of every run
// (same case, controller, parameters and settings, a fresh world and a fresh
// controller in the same child process) and compares it with the first rows
// of the full run, bit for bit. A controller whose output depends on
// anything but its inputs (time, a random seed, global state) shows up as a
// difference; the run's verdict is then `fail` with a reason starting
// "nondeterministic:".
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "faultbench/common/trace.h"

namespace faultbench {

/// Simulated length of the re-run prefix, s (bench convention: 0.2 s = 200
/// ticks; the case's duration if shorter).
inline constexpr double kDeterminismPrefix_s = 0.2;

/// The first difference between the first `rows` rows of `a` and `b`
/// (columns must be equal; values compared bit for bit, so -0 != +0 and
/// NaN == NaN of the same bits): "t = T s (row R), column C: A != B"; empty
/// when they agree. A trace with fewer than `rows` rows differs ("only N of
/// R rows"). Throws InternalError if the columns differ.
std::optional<std::string> FirstTraceDifference(const Trace& a, const Trace& b, size_t rows);

}  // namespace faultbench
