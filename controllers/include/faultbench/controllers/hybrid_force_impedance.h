// Hybrid force-impedance controller with an energy tank (baseline
// [Shahriari 2019], as compared in the paper, section IV-B): a soft spatial
// spring (eq. 2-3, Table I: K_t = 100·I, K_r = 10·I) plus joint damping, in
// parallel with an explicit force loop along the TOOL z axis whose energy is
// drawn from the energy tank of section III-B (eq. 10-13).
//
//   τ = Jᵀ w_K + γ Jᵀ w_F − B q̇,     w_F = [f_cmd · z_EE; 0]
//
// Force loop (our choice; the paper gives no law), every tick while
// Reference::force_control is true:
//   z_EE   = R^0_EE e_z                      tool z axis in the base frame
//   f_d    = z_EEᵀ f_d(Reference::O_F_d)     desired force the robot applies
//   f_m    = low-pass(−z_EEᵀ f(O_F_ext))     measured force the robot applies
//   e      = f_d − f_m
//   I      ← clamp(I + k_i e dt, ±force_integral_limit_n), frozen while the
//            tank limits the loop (γ(t−1) < 1): anti-windup
//   f_cmd  = f_d + k_p e + I                  feed-forward + PI
// While force_control is false: w_F = 0 and I = 0.
// P_task = −w_F·ẋ (only the force loop is powered by the tank; the spring
// with constant stiffness is passive on its own), γ → power_scaling.
//
// Why these gains (defaults):
//  * feed-forward f_d does the bulk: in quasi-static contact the arm passes the
//    commanded force to the environment, so no high feedback gain is needed.
//  * k_p = 0.2 (< 1): at the bit the contact is ~1e5 N/m; with a feedback gain
//    below one the proportional loop cannot amplify contact oscillations or
//    the estimator's impact spikes (small-gain argument), whatever the
//    contact stiffness or the filter's phase lag.
//  * k_i = 5 1/s: the error decays at k_i/(1+k_p) ≈ 4 1/s (τ ≈ 0.24 s),
//    slow against the ~35 Hz contact mode (1e5 N/m against an apparent mass
//    of ~2 kg at the TCP), fast against the seconds-long
//    engage phase of the paper.
//  * integral limit 10 N: it only corrects model error; after a contact loss
//    the loop can push at most f_d + k_p f_d + 10 N ≈ 28 N (the paper saw
//    ≈ 26 N), and the tank limits its power to |P̲_tank|.
//  * force filter τ = 5 ms (32 Hz): removes the estimator's tick-to-tick
//    noise around impacts without slowing the 0.24 s force loop.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "faultbench/controllers/energy_tank.h"
#include "faultbench/controllers/param_schema.h"
#include "faultbench/controllers/spatial_spring.h"
#include "faultbench/controllers/torque_rate_saturation.h"
#include "faultbench/model/controller.h"

namespace faultbench {

/// Parameters; stiffness and tank defaults are Table I, force-loop gains ours.
struct HybridForceImpedanceParams {
  double stiffness_translational_n_per_m = 100.0;   ///< K_t = k·I₃, N/m
  double stiffness_rotational_n_m_per_rad = 10.0;   ///< K_r = k·I₃, N·m/rad
  double stiffness_coupling_n_per_rad = 0.0;        ///< K_c = k·I₃, N/rad
  double joint_damping_n_m_s_per_rad = 5.0;         ///< B = b·I₇
  double torque_rate_limit_n_m_per_s = 999.0;      ///< last-stage rate saturation, N·m/s
  double force_p_gain = 0.2;                        ///< k_p, 1
  double force_i_gain_per_s = 5.0;                  ///< k_i, 1/s
  double force_integral_limit_n = 10.0;             ///< |I| bound, N
  double force_filter_time_constant_s = 0.005;      ///< measured-force low-pass, s
  EnergyTankParams tank;                            ///< Ē, E̲, E(0), P̲_tank

  static ParamSchema Schema();
  /// Strict validation; throws InputError (see ParamSchema).
  static HybridForceImpedanceParams FromJson(const nlohmann::json& params,
                                             const std::string& source);
};

class HybridForceImpedance final : public Controller {
 public:
  static constexpr const char* kName = "hybrid_force_impedance";

  explicit HybridForceImpedance(const HybridForceImpedanceParams& params = {});

  std::string Name() const override { return kName; }
  /// u_spring_j, t_kinetic_j, e_total_j, e_tank_j, p_task_w, tank_flow_w,
  /// power_scaling, tank_draw_switch, tank_fill_switch, f_desired_n,
  /// f_measured_n, f_error_n, f_integral_n, f_command_n (forces along tool z,
  /// applied BY the robot).
  std::vector<std::string> TelemetryNames() const override;
  /// Resets the tank, the integrator and the force filter (to the force
  /// measured in `state`).
  void Reset(const RobotState& state, const RobotModel& model) override;
  /// Throws ControllerFault for a non-finite input, dt_s <= 0, or a non-finite
  /// torque or telemetry value (e.g. from overflow).
  Command Update(const RobotState& state, const RobotModel& model,
                 const Reference& reference, double dt_s) override;
  /// The law never reads C·q̇ (the bench then skips computing it).
  bool ReadsCoriolis() const override { return false; }

  double energy_j() const { return tank_.energy_j(); }

 private:
  HybridForceImpedanceParams params_;
  SpatialSpring spring_;
  TorqueRateSaturation rate_limit_;
  EnergyTank tank_;
  double force_filtered_n_ = 0.0;
  double force_integral_n_ = 0.0;
  double previous_power_scaling_ = 1.0;
};

/// Force the robot applies along its tool z axis, from the wrench the
/// environment applies on it: −(R^0_EE e_z)ᵀ f(O_F_ext), N.
double AppliedToolZForce(const Eigen::Isometry3d& O_T_EE, const Vector6& O_F_ext);

}  // namespace faultbench
