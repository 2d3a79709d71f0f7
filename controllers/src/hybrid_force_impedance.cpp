#include "faultbench/controllers/hybrid_force_impedance.h"

#include <algorithm>
#include <cmath>

#include "controller_params.h"
#include "faultbench/controllers/controller_fault.h"

namespace faultbench {

namespace {
std::vector<detail::ParamField<HybridForceImpedanceParams>> Fields() {
  using P = HybridForceImpedanceParams;
  std::vector<detail::ParamField<P>> fields = detail::SpringFields<P>(0.0);
  fields.push_back({"force_p_gain", 0.0, 10.0, "1", "force-loop proportional gain k_p",
                    [](P& p) -> double& { return p.force_p_gain; }});
  fields.push_back({"force_i_gain_per_s", 0.0, 1000.0, "1/s", "force-loop integral gain k_i",
                    [](P& p) -> double& { return p.force_i_gain_per_s; }});
  fields.push_back({"force_integral_limit_n", 0.0, 1000.0, "N",
                    "anti-windup bound of the integral term",
                    [](P& p) -> double& { return p.force_integral_limit_n; }});
  fields.push_back({"force_filter_time_constant_s", 0.0, 1.0, "s",
                    "first-order low-pass on the measured force (0 = off)",
                    [](P& p) -> double& { return p.force_filter_time_constant_s; }});
  for (detail::ParamField<P>& f : detail::TankFields<P>()) fields.push_back(f);
  return fields;
}
}  // namespace

ParamSchema HybridForceImpedanceParams::Schema() { return detail::SchemaOf(Fields()); }

HybridForceImpedanceParams HybridForceImpedanceParams::FromJson(const nlohmann::json& params,
                                                                const std::string& source) {
  const ParamValues v = Schema().Parse(params, source);
  detail::CheckStiffness(v, source);
  detail::CheckTank(v, source);
  return detail::FromValues(Fields(), v);
}

double AppliedToolZForce(const Eigen::Isometry3d& O_T_EE, const Vector6& O_F_ext) {
  return -O_T_EE.linear().col(2).dot(O_F_ext.head<3>());
}

HybridForceImpedance::HybridForceImpedance(const HybridForceImpedanceParams& params)
    : params_(params), spring_(detail::IsotropicSpring(params)),
      rate_limit_(params.torque_rate_limit_n_m_per_s), tank_(params.tank) {}

std::vector<std::string> HybridForceImpedance::TelemetryNames() const {
  return {"u_spring_j",    "t_kinetic_j",      "e_total_j",        "e_tank_j",
          "p_task_w",      "tank_flow_w",      "power_scaling",    "tank_draw_switch",
          "tank_fill_switch", "f_desired_n",   "f_measured_n",     "f_error_n",
          "f_integral_n",  "f_command_n", "torque_rate_saturated"};
}

void HybridForceImpedance::Reset(const RobotState& state, const RobotModel& /*model*/) {
  rate_limit_.Reset();
  tank_.Reset();
  force_filtered_n_ = AppliedToolZForce(state.O_T_EE, state.O_F_ext);
  force_integral_n_ = 0.0;
  previous_power_scaling_ = 1.0;
}

Command HybridForceImpedance::Update(const RobotState& state, const RobotModel& model,
                                     const Reference& reference, double dt_s) {
  CheckFiniteInputs(kName, state, model, reference, dt_s, /*reads_coriolis=*/false);
  const Vector7& dq = state.dq;

  // Impedance part, eq. (2)-(3): constant stiffness, not tank-powered.
  const SpringEvaluation spring = spring_.Evaluate(state.O_T_EE, reference.O_T_d);

  // Force loop along the tool z axis.
  const Eigen::Vector3d z_EE = state.O_T_EE.linear().col(2);
  const double alpha = dt_s / (params_.force_filter_time_constant_s + dt_s);
  force_filtered_n_ += alpha * (AppliedToolZForce(state.O_T_EE, state.O_F_ext) - force_filtered_n_);
  double f_desired_n = 0.0;
  double f_error_n = 0.0;
  double f_command_n = 0.0;
  if (reference.force_control) {
    f_desired_n = z_EE.dot(reference.O_F_d.head<3>());
    f_error_n = f_desired_n - force_filtered_n_;
    const double limit = params_.force_integral_limit_n;
    const double next = std::clamp(
        force_integral_n_ + params_.force_i_gain_per_s * f_error_n * dt_s, -limit, limit);
    // Anti-windup: while the tank limits the loop, only let |I| shrink.
    if (previous_power_scaling_ >= 1.0 || std::abs(next) < std::abs(force_integral_n_)) {
      force_integral_n_ = next;
    }
    f_command_n = f_desired_n + params_.force_p_gain * f_error_n + force_integral_n_;
  } else {
    force_integral_n_ = 0.0;
  }
  Vector6 w_F = Vector6::Zero();
  w_F.head<3>() = f_command_n * z_EE;

  // Tank, eq. (10)-(13): P_task = −w_F·ẋ; γ scales the force-loop torque.
  const Vector6 dx = model.O_J_EE * dq;
  const double p_task_w = -w_F.dot(dx);
  CheckFiniteValue(kName, "p_task_w", p_task_w, state.time_s);
  const TankStep tank = tank_.Step(p_task_w, dt_s);
  previous_power_scaling_ = tank.power_scaling;

  Command command;
  command.tau_nm = model.O_J_EE.transpose() * (spring.O_w_K + tank.power_scaling * w_F) -
                   params_.joint_damping_n_m_s_per_rad * dq;
  CheckFiniteTorque(kName, command.tau_nm, state.time_s);
  // Last stage: the command's rate stays under the robot's reflex.
  command.tau_nm = rate_limit_.Apply(command.tau_nm, dt_s);

  const double kinetic_j = detail::KineticEnergy(model.mass, dq);
  command.telemetry.reserve(15);
  command.telemetry.push_back(spring.potential_j);
  command.telemetry.push_back(kinetic_j);
  command.telemetry.push_back(kinetic_j + spring.potential_j);
  command.telemetry.push_back(tank.energy_j);
  command.telemetry.push_back(tank.p_task_w);
  command.telemetry.push_back(tank.flow_w);
  command.telemetry.push_back(tank.power_scaling);
  command.telemetry.push_back(tank.draw_switch);
  command.telemetry.push_back(tank.fill_switch);
  command.telemetry.push_back(f_desired_n);
  command.telemetry.push_back(force_filtered_n_);
  command.telemetry.push_back(f_error_n);
  command.telemetry.push_back(force_integral_n_);
  command.telemetry.push_back(f_command_n);
  command.telemetry.push_back(rate_limit_.saturated() ? 1.0 : 0.0);
  CheckFiniteTelemetry(*this, command.telemetry, state.time_s);
  return command;
}

}  // namespace faultbench
