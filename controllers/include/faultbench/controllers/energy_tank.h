// The augmented energy tank with power-flow regulation of the paper,
// section III-B, eq. (10)-(13) [Shahriari 2019]. Shared by the hybrid
// force-impedance and the energy-aware impedance controllers.
#pragma once

namespace faultbench {

/// Tank bounds and power limit (Table I, "Energy Tank & Others").
struct EnergyTankParams {
  double energy_max_j = 5.0;       ///< Ē_tank, J
  double energy_min_j = 0.5;       ///< E̲_tank, J
  double energy_initial_j = 3.0;   ///< E_tank(0), J
  double power_min_w = -0.175;     ///< P̲_tank <= 0, W: most negative allowed flow
};

/// Eq. (12), k: 0 if p_task_w <= 0 and the tank is at or below E̲_tank.
double TankDrawSwitch(double p_task_w, double energy_j, const EnergyTankParams& params);
/// Eq. (12), j: 0 if p_task_w >= 0 and the tank is at or above Ē_tank.
double TankFillSwitch(double p_task_w, double energy_j, const EnergyTankParams& params);
/// Eq. (13), γ: P̲_tank / P_task if P_task < P̲_tank <= 0, else 1.
double TankPowerScaling(double p_task_w, const EnergyTankParams& params);

/// Outcome of one tank step.
struct TankStep {
  /// Raw power demand P_task = −w·ẋ (W) of the tank-powered wrench w; < 0
  /// means the controller wants to inject energy into the robot (tank drains).
  double p_task_w = 0.0;
  /// k and j of eq. (12), extended to fractions in [0, 1] on the one tick in
  /// which the bound is reached (see EnergyTank).
  double draw_switch = 1.0;
  double fill_switch = 1.0;
  /// γ of eq. (13) times k (and the bound-reaching fraction): the factor the
  /// controller MUST apply to the tank-powered wrench (eq. 15). In [0, 1].
  double power_scaling = 1.0;
  /// Regulated flow dE_tank/dt over the tick (W), eq. (10)-(11).
  double flow_w = 0.0;
  /// Tank energy after the step, J.
  double energy_j = 0.0;
};

/// Energy tank E_tank in [E̲_tank, Ē_tank].
///
/// Integration (interpretation of eq. 10-12, chosen for passivity): the power
/// of the tick is held constant over the tick (zero-order hold, like the
/// torque), so E_tank(t+dt) = E_tank(t) + dt · flow with
///   flow = γ k P_task   if P_task <= 0 (draw; γ also scales the torque),
///   flow = j P_task     otherwise      (fill; surplus above Ē is dissipated).
/// k and j are the paper's switches evaluated at E_tank(t); on the tick that
/// would cross a bound they become the fraction that lands exactly on it, so
/// the tank never leaves [E̲, Ē] (the paper's 0/1 switches would overshoot
/// by up to |P_task|·dt). Because the same factor scales the torque, the
/// energy the controller injects equals the energy drawn: passive by
/// construction, storage E_tank − E̲_tank >= 0. Consequence: with an empty
/// tank (k = 0) a wrench that would inject energy (P_task < 0) is scaled to
/// zero (power_scaling = 0); a wrench that absorbs energy or does no work
/// (P_task >= 0) is applied in full.
class EnergyTank {
 public:
  /// Precondition (validated by the controllers' parameter layer, FB_CHECK
  /// here): 0 <= E̲ <= E(0) <= Ē, P̲ <= 0.
  explicit EnergyTank(const EnergyTankParams& params);

  /// Back to energy_initial_j.
  void Reset();
  /// Regulates the demand p_task_w (W) over dt_s (s) and integrates.
  TankStep Step(double p_task_w, double dt_s);
  /// Same regulation without changing the tank (for inspection and tests).
  TankStep Regulate(double p_task_w, double dt_s) const;

  double energy_j() const { return energy_j_; }
  const EnergyTankParams& params() const { return params_; }

 private:
  EnergyTankParams params_;
  double energy_j_;
};

}  // namespace faultbench
