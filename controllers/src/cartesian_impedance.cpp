#include "faultbench/controllers/cartesian_impedance.h"

#include "controller_params.h"
#include "faultbench/controllers/controller_fault.h"

namespace faultbench {

namespace {
std::vector<detail::ParamField<CartesianImpedanceParams>> Fields() {
  return detail::SpringFields<CartesianImpedanceParams>(0.0);
}
}  // namespace

ParamSchema CartesianImpedanceParams::Schema() { return detail::SchemaOf(Fields()); }

CartesianImpedanceParams CartesianImpedanceParams::FromJson(const nlohmann::json& params,
                                                            const std::string& source) {
  const ParamValues v = Schema().Parse(params, source);
  detail::CheckStiffness(v, source);
  return detail::FromValues(Fields(), v);
}

CartesianImpedance::CartesianImpedance(const CartesianImpedanceParams& params)
    : params_(params), spring_(detail::IsotropicSpring(params)),
      rate_limit_(params.torque_rate_limit_n_m_per_s) {}

std::vector<std::string> CartesianImpedance::TelemetryNames() const {
  return {"u_spring_j", "t_kinetic_j", "e_total_j", "torque_rate_saturated"};
}

void CartesianImpedance::Reset(const RobotState& /*state*/, const RobotModel& /*model*/) {
  rate_limit_.Reset();}

Command CartesianImpedance::Update(const RobotState& state, const RobotModel& model,
                                   const Reference& reference, double dt_s) {
  CheckFiniteInputs(kName, state, model, reference, dt_s, /*reads_coriolis=*/false);
  const SpringEvaluation spring = spring_.Evaluate(state.O_T_EE, reference.O_T_d);
  Command command;
  command.tau_nm = model.O_J_EE.transpose() * spring.O_w_K -
                   params_.joint_damping_n_m_s_per_rad * state.dq;
  CheckFiniteTorque(kName, command.tau_nm, state.time_s);
  // Last stage: the command's rate stays under the robot's reflex.
  command.tau_nm = rate_limit_.Apply(command.tau_nm, dt_s);
  const double kinetic_j = detail::KineticEnergy(model.mass, state.dq);
  command.telemetry = {spring.potential_j, kinetic_j, kinetic_j + spring.potential_j,
                       rate_limit_.saturated() ? 1.0 : 0.0};
  CheckFiniteTelemetry(*this, command.telemetry, state.time_s);
  return command;
}

}  // namespace faultbench
