// Parameter-schema pieces shared by the three built-in controllers
// (stiffness, damping, torque rate, tank), so each key has one name, range
// and unit. A controller lists its parameters once, as ParamFields of its
// params struct: the key, range, unit and meaning, and the member the value
// goes to. The schema's default of every key is the struct's initialiser of
// that member, so a default is written only in the header.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "faultbench/common/types.h"
#include "faultbench/controllers/energy_tank.h"
#include "faultbench/controllers/param_schema.h"
#include "faultbench/controllers/spatial_spring.h"

namespace faultbench::detail {

/// One numeric parameter of the params struct P.
template <class P>
struct ParamField {
  const char* key;
  double min_value;  ///< inclusive
  double max_value;  ///< inclusive
  const char* unit;
  const char* description;
  /// The member of P that holds the value.
  double& (*member)(P&);
};

/// The schema of `fields`, defaults taken from a default-constructed P.
template <class P>
ParamSchema SchemaOf(const std::vector<ParamField<P>>& fields) {
  P defaults;
  std::vector<ParamSpec> specs;
  specs.reserve(fields.size());
  for (const ParamField<P>& f : fields) {
    specs.push_back({f.key, f.member(defaults), f.min_value, f.max_value, f.unit, f.description});
  }
  return ParamSchema(std::move(specs));
}

/// A P with every field of `fields` set from the validated `values`.
template <class P>
P FromValues(const std::vector<ParamField<P>>& fields, const ParamValues& values) {
  P p;
  for (const ParamField<P>& f : fields) f.member(p) = values.Get(f.key);
  return p;
}

/// stiffness_translational_n_per_m, stiffness_rotational_n_m_per_rad,
/// stiffness_coupling_n_per_rad (isotropic blocks K_x = k_x·I of eq. 2).
template <class P>
std::vector<ParamField<P>> StiffnessFields() {
  return {
      {"stiffness_translational_n_per_m", 0.0, 10000.0, "N/m",
       "translational stiffness K_t = k·I (eq. 2)",
       [](P& p) -> double& { return p.stiffness_translational_n_per_m; }},
      {"stiffness_rotational_n_m_per_rad", 0.0, 1000.0, "N·m/rad",
       "rotational stiffness K_r = k·I (eq. 2)",
       [](P& p) -> double& { return p.stiffness_rotational_n_m_per_rad; }},
      {"stiffness_coupling_n_per_rad", -1000.0, 1000.0, "N/rad",
       "coupling stiffness K_c = k·I (eq. 2)",
       [](P& p) -> double& { return p.stiffness_coupling_n_per_rad; }},
  };
}

/// joint_damping_n_m_s_per_rad (B_init = b·I₇) with the given lower bound.
template <class P>
ParamField<P> DampingField(double min_value) {
  return {"joint_damping_n_m_s_per_rad", min_value, 100.0, "N·m·s/rad",
          "joint damping B_init = b·I_7 (eq. 7)",
          [](P& p) -> double& { return p.joint_damping_n_m_s_per_rad; }};
}

/// torque_rate_limit_n_m_per_s: the rate the last stage saturates the
/// command to (TorqueRateSaturation); default 999 N·m/s, 0.1 % under the
/// Panda's 1000 N·m/s reflex so that rounding cannot reach it.
template <class P>
ParamField<P> TorqueRateField() {
  return {"torque_rate_limit_n_m_per_s", 1.0, 1e9, "N·m/s",
          "rate to which the command is saturated (franka_ros saturateTorqueRate)",
          [](P& p) -> double& { return p.torque_rate_limit_n_m_per_s; }};
}

/// What every built-in controller has: StiffnessFields, DampingField with
/// the given lower bound, TorqueRateField.
template <class P>
std::vector<ParamField<P>> SpringFields(double damping_min_value) {
  std::vector<ParamField<P>> fields = StiffnessFields<P>();
  fields.push_back(DampingField<P>(damping_min_value));
  fields.push_back(TorqueRateField<P>());
  return fields;
}

/// tank_energy_max_j, tank_energy_min_j, tank_energy_initial_j,
/// tank_power_min_w, into P::tank (EnergyTankParams).
template <class P>
std::vector<ParamField<P>> TankFields() {
  return {
      {"tank_energy_max_j", 0.0, 1000.0, "J", "upper tank bound Ē_tank (eq. 12)",
       [](P& p) -> double& { return p.tank.energy_max_j; }},
      {"tank_energy_min_j", 0.0, 1000.0, "J", "lower tank bound E̲_tank (eq. 12)",
       [](P& p) -> double& { return p.tank.energy_min_j; }},
      {"tank_energy_initial_j", 0.0, 1000.0, "J", "initial tank level E_tank(0)",
       [](P& p) -> double& { return p.tank.energy_initial_j; }},
      {"tank_power_min_w", -1000.0, 0.0, "W", "most negative allowed tank power P̲_tank (eq. 13)",
       [](P& p) -> double& { return p.tank.power_min_w; }},
  };
}

/// The spatial spring of eq. (2) with isotropic blocks K_x = k_x·I₃ from
/// P's stiffness_translational_n_per_m, stiffness_rotational_n_m_per_rad and
/// stiffness_coupling_n_per_rad.
template <class P>
SpatialSpring IsotropicSpring(const P& p) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  return SpatialSpring(p.stiffness_translational_n_per_m * I, p.stiffness_rotational_n_m_per_rad * I,
                       p.stiffness_coupling_n_per_rad * I);
}

/// Cross-check: K of eq. (2) positive semidefinite (k_c² <= k_t·k_r).
void CheckStiffness(const ParamValues& values, const std::string& source);
/// Cross-check of the tank keys: E̲ <= E(0) <= Ē.
void CheckTank(const ParamValues& values, const std::string& source);

/// Kinetic co-energy T = ½ q̇ᵀ M q̇ (J).
double KineticEnergy(const Matrix7& mass, const Vector7& dq);

}  // namespace faultbench::detail
