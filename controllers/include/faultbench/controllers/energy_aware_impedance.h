// Energy-aware Cartesian impedance controller with energy scaling, damping
// injection and a power-limited energy tank: the paper's contribution
// (section III-A and III-B).
//
// Symbols (paper, section III; equations numbered in order of appearance):
//   λ       → energy_scaling   eq. (4), with the tank: eq. (14)
//   β       → damping_scaling  eq. (6), with γ: eq. (17)
//   γ       → power_scaling    eq. (13), applied to the spring torque: eq. (15)
//   k, j    → tank draw_switch / fill_switch, eq. (12)
//   P_task  → p_task_w  = −w_K · ẋ, eq. (8)-(11)
//   P_motion→ p_motion_w, eq. (16)
//   E_total → e_total_j = T + U, T = ½ q̇ᵀ M q̇, U the spring potential
//   Ē_total → energy_limit_j, P̄_motion → motion_power_limit_w,
//   B_init  → joint_damping_n_m_s_per_rad · I₇
// Control law, eq. (18):  τ = γ Jᵀ w_K − β B_init q̇,  w_K = λ·w_K(K).
//
// Interpretations (also in controllers/README.md):
//  * U_total in eq. (4)/(14) is the potential of the UNSCALED spring, so λ is
//    explicit (not a fixed point) and T + λU = Ē_total exactly after scaling.
//  * The first case of eq. (14) compares the unscaled E_total = T + U with Ē.
//  * λ is kept in [0, 1]: when T alone exceeds Ē the spring is switched off
//    (λ = 0) rather than reversed (a negative stiffness would inject energy).
//  * While the tank is empty (k = 0, P_task <= 0) λ may not rise but may still
//    fall: λ = min(λ(t−1), λ_energy), as the text under eq. (14) says.
//  * P_task = −w_K·ẋ is the power of the whole (scaled) spring, so the tank
//    accounts every joule the spring injects; see EnergyTank for the
//    integration scheme and why γ includes k.
//  * p_motion_w reports eq. (16) before damping injection.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "faultbench/common/controller_promises.h"
#include "faultbench/controllers/energy_tank.h"
#include "faultbench/controllers/param_schema.h"
#include "faultbench/controllers/spatial_spring.h"
#include "faultbench/controllers/torque_rate_saturation.h"
#include "faultbench/model/controller.h"

namespace faultbench {

/// Parameters; defaults are Table I of the paper.
struct EnergyAwareImpedanceParams {
  double stiffness_translational_n_per_m = 900.0;   ///< K_t = k·I₃, N/m
  double stiffness_rotational_n_m_per_rad = 40.0;   ///< K_r = k·I₃, N·m/rad
  double stiffness_coupling_n_per_rad = 0.0;        ///< K_c = k·I₃, N/rad
  double joint_damping_n_m_s_per_rad = 5.0;         ///< B_init = b·I₇
  double torque_rate_limit_n_m_per_s = 999.0;      ///< last-stage rate saturation, N·m/s
  double energy_limit_j = 0.7;                      ///< Ē_total, J
  double motion_power_limit_w = 0.5;                ///< P̄_motion, W
  EnergyTankParams tank;                            ///< Ē, E̲, E(0), P̲_tank

  /// Keys, defaults, ranges and units (see README).
  static ParamSchema Schema();
  /// Validates `params` (object or null) strictly; throws InputError naming
  /// `source`, the JSON pointer, the value and the allowed range.
  static EnergyAwareImpedanceParams FromJson(const nlohmann::json& params,
                                             const std::string& source);
};

/// λ of eq. (14) with the interpretations above. `draw_switch` is k of
/// eq. (12) for the demand at the candidate λ; `previous` is λ(t−1).
double EnergyScaling(double kinetic_j, double potential_unscaled_j, double energy_limit_j,
                     double draw_switch, double previous);

/// β of eq. (17): 1 if spring_power_w − damping_power_w <= limit_w, else
/// (spring_power_w − limit_w) / damping_power_w. spring_power_w is
/// (γ Jᵀ w_K)ᵀ q̇ and damping_power_w is q̇ᵀ B_init q̇ (>= 0).
double DampingScaling(double spring_power_w, double damping_power_w, double limit_w);

class EnergyAwareImpedance final : public Controller {
 public:
  static constexpr const char* kName = "energy_aware_impedance";

  explicit EnergyAwareImpedance(const EnergyAwareImpedanceParams& params = {});

  std::string Name() const override { return kName; }
  /// u_spring_j, t_kinetic_j, e_total_j, e_tank_j, p_task_w, tank_flow_w,
  /// energy_scaling, damping_scaling, power_scaling, p_motion_w,
  /// p_motion_scaled_w, tank_draw_switch, tank_fill_switch.
  std::vector<std::string> TelemetryNames() const override;
  void Reset(const RobotState& state, const RobotModel& model) override;
  /// Throws ControllerFault for a non-finite input, dt_s <= 0, or a non-finite
  /// torque or telemetry value (e.g. from overflow).
  Command Update(const RobotState& state, const RobotModel& model,
                 const Reference& reference, double dt_s) override;
  /// The law never reads C·q̇ (the bench then skips computing it).
  bool ReadsCoriolis() const override { return false; }

  const EnergyAwareImpedanceParams& params() const { return params_; }
  double energy_j() const { return tank_.energy_j(); }

 private:
  EnergyAwareImpedanceParams params_;
  SpatialSpring spring_;
  TorqueRateSaturation rate_limit_;
  EnergyTank tank_;
  double previous_energy_scaling_ = 1.0;
};

/// What an energy-aware impedance controller with `params` promises: E_total
/// ≤ energy_limit_j, motion power ≤ motion_power_limit_w, the tank's bounds
/// and initial energy (passivity), and its spring's stiffness (when the
/// coupling stiffness is 0, so the spring is isotropic per part). The same
/// for the built-in (its registry entry) and the example plugin.
ControllerPromises EnergyAwareImpedancePromises(const EnergyAwareImpedanceParams& params);

}  // namespace faultbench
