// What a controller promises about its own energy: declared by the
// controller registry from a controller's parameters, checked by the gate
// on the physics. Plain data, so that neither depends on the other.
#pragma once

#include <optional>
#include <string>

namespace faultbench {

/// What a controller promises about its own energy (from its parameters).
/// Empty fields promise nothing, and their checks are not run.
struct ControllerPromises {
  /// E_total never above this, J (energy-aware impedance: E_max).
  std::optional<double> max_e_total_j;
  /// Tank bounds E̲_tank, Ē_tank and initial energy E_tank(0), J.
  std::optional<double> tank_min_j, tank_max_j, tank_initial_j;
  /// Where the numbers come from, e.g. "energy_aware_impedance parameters
  /// (paper Table I)"; quoted as the limit source of these checks.
  std::string source;
};

}  // namespace faultbench
