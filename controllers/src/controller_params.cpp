#include "controller_params.h"

#include "faultbench/common/error.h"

namespace faultbench::detail {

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

void CheckTank(const ParamValues& values, const std::string& source) {
  RequireBetweenParams(values, source, "tank_energy_min_j", "tank_energy_initial_j",
                       "tank_energy_max_j", "J");
}

double KineticEnergy(const Matrix7& mass, const Vector7& dq) {
  return 0.5 * dq.dot(mass * dq);
}

}  // namespace faultbench::detail
