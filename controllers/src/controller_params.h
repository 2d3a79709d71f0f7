// Parameter-schema pieces shared by the three built-in controllers
// (stiffness, damping, tank), so each key has one name, range and unit.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "faultbench/common/types.h"
#include "faultbench/controllers/energy_tank.h"
#include "faultbench/controllers/param_schema.h"

namespace faultbench::detail {

/// stiffness_translational_n_per_m, stiffness_rotational_n_m_per_rad,
/// stiffness_coupling_n_per_rad (isotropic blocks K_x = k_x·I of eq. 2).
std::vector<ParamSpec> StiffnessSpecs(double translational_default,
                                      double rotational_default);
/// joint_damping_n_m_s_per_rad (B_init = b·I₇) with the given lower bound.
ParamSpec DampingSpec(double min_value);
/// torque_rate_limit_n_m_per_s: the rate the last stage saturates the
/// command to (TorqueRateSaturation); default 999 N·m/s, 0.1 % under the
/// Panda's 1000 N·m/s reflex so that rounding cannot reach it.
ParamSpec TorqueRateSpec();
/// tank_energy_max_j, tank_energy_min_j, tank_energy_initial_j, tank_power_min_w.
std::vector<ParamSpec> TankSpecs();

/// Cross-check: K of eq. (2) positive semidefinite (k_c² <= k_t·k_r).
void CheckStiffness(const ParamValues& values, const std::string& source);
/// Cross-check E̲ <= E(0) <= Ē and returns the tank parameters.
EnergyTankParams TankFromValues(const ParamValues& values, const std::string& source);

/// Kinetic co-energy T = ½ q̇ᵀ M q̇ (J).
double KineticEnergy(const Matrix7& mass, const Vector7& dq);

}  // namespace faultbench::detail
