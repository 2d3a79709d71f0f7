// Standard Cartesian impedance controller (baseline [Ott 2008]): the spatial
// spring of eq. (2)-(3) plus constant joint damping, eq. (1) and (7) with β = 1:
//   τ = Jᵀ w_K − B_init q̇.
// Same spring and damping as the energy-aware controller, so the two differ
// only by λ, β, γ and the tank. No null-space term (none of the three has one).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "faultbench/controllers/param_schema.h"
#include "faultbench/controllers/spatial_spring.h"
#include "faultbench/controllers/torque_rate_saturation.h"
#include "faultbench/model/controller.h"

namespace faultbench {

/// Parameters; defaults are Table I ("Cartesian Impedance controller").
struct CartesianImpedanceParams {
  double stiffness_translational_n_per_m = 900.0;   ///< K_t = k·I₃, N/m
  double stiffness_rotational_n_m_per_rad = 40.0;   ///< K_r = k·I₃, N·m/rad
  double stiffness_coupling_n_per_rad = 0.0;        ///< K_c = k·I₃, N/rad
  double joint_damping_n_m_s_per_rad = 5.0;         ///< B = b·I₇
  double torque_rate_limit_n_m_per_s = 999.0;      ///< last-stage rate saturation, N·m/s

  static ParamSchema Schema();
  /// Strict validation; throws InputError (see ParamSchema).
  static CartesianImpedanceParams FromJson(const nlohmann::json& params,
                                           const std::string& source);
};

class CartesianImpedance final : public Controller {
 public:
  static constexpr const char* kName = "cartesian_impedance";

  explicit CartesianImpedance(const CartesianImpedanceParams& params = {});

  std::string Name() const override { return kName; }
  /// u_spring_j, t_kinetic_j, e_total_j.
  std::vector<std::string> TelemetryNames() const override;
  void Reset(const RobotState& state, const RobotModel& model) override;
  /// Throws ControllerFault for a non-finite input, dt_s <= 0, or a non-finite
  /// torque or telemetry value (e.g. from overflow).
  Command Update(const RobotState& state, const RobotModel& model,
                 const Reference& reference, double dt_s) override;
  /// The law never reads C·q̇ (the bench then skips computing it).
  bool ReadsCoriolis() const override { return false; }

 private:
  CartesianImpedanceParams params_;
  SpatialSpring spring_;
  TorqueRateSaturation rate_limit_;
};

}  // namespace faultbench
