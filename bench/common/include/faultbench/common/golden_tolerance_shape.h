// The shape of a case's "golden_tolerances" object, checked in one place for
// the case-file loader (faults) and the golden comparison (gate).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace faultbench {

/// Throws InputError unless `value` is an object: signal name -> an object
/// with any of abs, rel, shift_s, each a finite number >= 0. `location` is
/// "<file>: /golden_tolerances". Messages:
///   "<location> = []: must be an object: signal name -> {abs, rel, shift_s}"
///   "<location>/f_ext_z/abs = -0.5: must be >= 0 (the signal's unit)".
/// Signal names are checked by the golden module (it knows the signals).
void CheckGoldenToleranceShape(const nlohmann::json& value, const std::string& location);

}  // namespace faultbench
