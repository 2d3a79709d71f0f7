#include "controller_params.h"

#include "faultbench/common/error.h"

namespace faultbench::detail {

std::vector<ParamSpec> StiffnessSpecs(double translational_default,
                                      double rotational_default) {
  return {
      {"stiffness_translational_n_per_m", translational_default, 0.0, 10000.0, "N/m",
       "translational stiffness K_t = k·I (eq. 2)"},
      {"stiffness_rotational_n_m_per_rad", rotational_default, 0.0, 1000.0, "N·m/rad",
       "rotational stiffness K_r = k·I (eq. 2)"},
      {"stiffness_coupling_n_per_rad", 0.0, -1000.0, 1000.0, "N/rad",
       "coupling stiffness K_c = k·I (eq. 2)"},
  };
}

ParamSpec DampingSpec(double min_value) {
  return {"joint_damping_n_m_s_per_rad", 5.0, min_value, 100.0, "N·m·s/rad",
          "joint damping B_init = b·I_7 (eq. 7)"};
}

ParamSpec TorqueRateSpec() {
  return {"torque_rate_limit_n_m_per_s", 999.0, 1.0, 1e9, "N·m/s",
          "rate to which the command is saturated (franka_ros saturateTorqueRate)"};
}

std::vector<ParamSpec> TankSpecs() {
  return {
      {"tank_energy_max_j", 5.0, 0.0, 1000.0, "J", "upper tank bound Ē_tank (eq. 12)"},
      {"tank_energy_min_j", 0.5, 0.0, 1000.0, "J", "lower tank bound E̲_tank (eq. 12)"},
      {"tank_energy_initial_j", 3.0, 0.0, 1000.0, "J", "initial tank level E_tank(0)"},
      {"tank_power_min_w", -0.175, -1000.0, 0.0, "W",
       "most negative allowed tank power P̲_tank (eq. 13)"},
  };
}

void CheckStiffness(const ParamValues& values, const std::string& source) {
  const double kt = values.Get("stiffness_translational_n_per_m");
  const double kr = values.Get("stiffness_rotational_n_m_per_rad");
  const double kc = values.Get("stiffness_coupling_n_per_rad");
  if (kc * kc > kt * kr) {
    throw InputError(source + ": /stiffness_coupling_n_per_rad = " + FormatNumber(kc) +
                     ": must satisfy k_c^2 <= stiffness_translational_n_per_m * "
                     "stiffness_rotational_n_m_per_rad = " +
                     FormatNumber(kt * kr) + " so that K is positive semidefinite (N/rad)");
  }
}

EnergyTankParams TankFromValues(const ParamValues& values, const std::string& source) {
  RequireBetweenParams(values, source, "tank_energy_min_j", "tank_energy_initial_j",
                       "tank_energy_max_j", "J");
  EnergyTankParams tank;
  tank.energy_max_j = values.Get("tank_energy_max_j");
  tank.energy_min_j = values.Get("tank_energy_min_j");
  tank.energy_initial_j = values.Get("tank_energy_initial_j");
  tank.power_min_w = values.Get("tank_power_min_w");
  return tank;
}

double KineticEnergy(const Matrix7& mass, const Vector7& dq) {
  return 0.5 * dq.dot(mass * dq);
}

}  // namespace faultbench::detail
