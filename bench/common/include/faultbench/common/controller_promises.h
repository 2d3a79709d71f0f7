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
  /// Motion power bound, W (energy-aware impedance: P̄_motion).
  std::optional<double> max_power_w;
  /// The virtual spring's isotropic stiffness (N/m, N·m/rad).
  std::optional<double> stiffness_translational_n_per_m, stiffness_rotational_nm_per_rad;
  /// P̲_tank <= 0, W: the tank's outflow never below this (it never gives
  /// more than −P̲_tank W to the torque it powers). Promises v2.
  std::optional<double> tank_power_min_w;
  /// The tank powers all of the controller's torque except a dissipative
  /// part (−D q̇ with D >= 0 or scaled up from it): every joule the torque
  /// injects into the arm came out of the tank. Then, from the physics alone,
  /// the controller's work W(k) <= E_tank(0) − E̲_tank and its power
  /// τᵀq̇ <= −P̲_tank (gate: passivity_measured, tank_power). False for a
  /// controller whose tank powers only part of its non-dissipative torque
  /// (hybrid_force_impedance: only the force loop). Promises v2.
  bool tank_powers_all = false;
  /// False when the controller declared nothing at all (a plugin without
  /// fb_controller_promises): reported as "no promises declared", never
  /// silently. A built-in's registry entry always declares (maybe nothing).
  bool declared = false;
  /// How they were declared: "registry entry <name>", "<path>:
  /// fb_controller_promises v1", or why none were.
  std::string declared_by;
};

}  // namespace faultbench
