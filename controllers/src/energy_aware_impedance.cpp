#include "faultbench/controllers/energy_aware_impedance.h"

#include <algorithm>
#include <cmath>

#include "controller_params.h"
#include "faultbench/controllers/controller_fault.h"

namespace faultbench {

namespace {
std::vector<detail::ParamField<EnergyAwareImpedanceParams>> Fields() {
  using P = EnergyAwareImpedanceParams;
  // B_init must be > 0: eq. (17) divides by q̇ᵀ B_init q̇.
  std::vector<detail::ParamField<P>> fields = detail::SpringFields<P>(0.01);
  fields.push_back({"energy_limit_j", 0.001, 100.0, "J", "energy bound Ē_total (eq. 4, 14)",
                    [](P& p) -> double& { return p.energy_limit_j; }});
  fields.push_back({"motion_power_limit_w", 0.0, 1000.0, "W", "power bound P̄_motion (eq. 6, 17)",
                    [](P& p) -> double& { return p.motion_power_limit_w; }});
  for (detail::ParamField<P>& f : detail::TankFields<P>()) fields.push_back(f);
  return fields;
}
}  // namespace

ParamSchema EnergyAwareImpedanceParams::Schema() { return detail::SchemaOf(Fields()); }

EnergyAwareImpedanceParams EnergyAwareImpedanceParams::FromJson(const nlohmann::json& params,
                                                                const std::string& source) {
  const ParamValues v = Schema().Parse(params, source);
  detail::CheckStiffness(v, source);
  detail::CheckTank(v, source);
  return detail::FromValues(Fields(), v);
}

double EnergyScaling(double kinetic_j, double potential_unscaled_j, double energy_limit_j,
                     double draw_switch, double previous) {
  // Eq. (4) with U the unscaled potential; clamped to [0, 1] (see header).
  double lambda = 1.0;
  if (kinetic_j + potential_unscaled_j > energy_limit_j) {
    lambda = potential_unscaled_j > 0.0
                 ? std::clamp((energy_limit_j - kinetic_j) / potential_unscaled_j, 0.0, 1.0)
                 : 0.0;
  }
  // Eq. (14), second case: empty tank, λ may not rise above λ(t−1).
  if (draw_switch == 0.0) lambda = std::min(lambda, previous);
  return lambda;
}

double DampingScaling(double spring_power_w, double damping_power_w, double limit_w) {
  // Eq. (17). With damping_power_w = 0 (q̇ = 0) P_motion = 0 <= limit_w >= 0.
  if (spring_power_w - damping_power_w <= limit_w) return 1.0;
  return (spring_power_w - limit_w) / damping_power_w;
}

EnergyAwareImpedance::EnergyAwareImpedance(const EnergyAwareImpedanceParams& params)
    : params_(params), spring_(detail::IsotropicSpring(params)),
      rate_limit_(params.torque_rate_limit_n_m_per_s), tank_(params.tank) {}

std::vector<std::string> EnergyAwareImpedance::TelemetryNames() const {
  return {"u_spring_j",       "t_kinetic_j",       "e_total_j",      "e_tank_j",
          "p_task_w",         "tank_flow_w",       "energy_scaling", "damping_scaling",
          "power_scaling",    "p_motion_w",        "p_motion_scaled_w",
          "tank_draw_switch", "tank_fill_switch", "torque_rate_saturated"};
}

void EnergyAwareImpedance::Reset(const RobotState& /*state*/, const RobotModel& /*model*/) {
  rate_limit_.Reset();
  tank_.Reset();
  previous_energy_scaling_ = 1.0;
}

Command EnergyAwareImpedance::Update(const RobotState& state, const RobotModel& model,
                                     const Reference& reference, double dt_s) {
  CheckFiniteInputs(kName, state, model, reference, dt_s, /*reads_coriolis=*/false);
  const Vector7& dq = state.dq;

  // Unscaled spring, eq. (2)-(3), and its potential.
  const SpringEvaluation spring = spring_.Evaluate(state.O_T_EE, reference.O_T_d);
  const Vector6 dx = model.O_J_EE * dq;              // ẋ, TCP twist (base frame)
  const double kinetic_j = detail::KineticEnergy(model.mass, dq);
  const double spring_power_unscaled_w = spring.O_w_K.dot(dx);  // w_K(λ=1)·ẋ

  // k of eq. (12) at the candidate λ: sign(P_task) does not depend on λ > 0.
  const double lambda_energy =
      EnergyScaling(kinetic_j, spring.potential_j, params_.energy_limit_j, 1.0, 1.0);
  const double p_candidate_w = -lambda_energy * spring_power_unscaled_w;
  const double k = TankDrawSwitch(p_candidate_w, tank_.energy_j(), params_.tank);
#ifdef FB_MUTANT_LAMBDA_ONE
  // Mutant (controllers/test/mutants): energy scaling disabled.
  (void)k;
  const double lambda = 1.0;
#else
  const double lambda = EnergyScaling(kinetic_j, spring.potential_j, params_.energy_limit_j,
                                      k, previous_energy_scaling_);
#endif

  // Scaled spring: G ← λG scales wrench and potential linearly.
  const Vector6 w_K = lambda * spring.O_w_K;
  const double potential_j = lambda * spring.potential_j;
  const double p_task_w = -lambda * spring_power_unscaled_w;  // eq. (8): −w_K·ẋ

  CheckFiniteValue(kName, "p_task_w", p_task_w, state.time_s);
  // Eq. (10)-(13): tank step; γ (with k) scales the spring torque, eq. (15).
  const TankStep tank = tank_.Step(p_task_w, dt_s);
#ifdef FB_MUTANT_TANK_BYPASS
  // Mutant: the tank is stepped and reported but never limits the spring.
  const double gamma = 1.0;
#else
  const double gamma = tank.power_scaling;
#endif
  const Vector7 tau_spring = gamma * (model.O_J_EE.transpose() * w_K);

  // Eq. (16)-(17): damping injection.
#ifdef FB_MUTANT_DAMPING_ZERO
  const double b = 0.0;  // Mutant: no damping injection.
#else
  const double b = params_.joint_damping_n_m_s_per_rad;
#endif
  const double spring_power_w = tau_spring.dot(dq);
  const double damping_power_w = b * dq.squaredNorm();
  const double p_motion_w = spring_power_w - damping_power_w;
  const double beta = DampingScaling(spring_power_w, damping_power_w, params_.motion_power_limit_w);

  Command command;
#ifdef FB_MUTANT_DAMPING_FLIP
  command.tau_nm = tau_spring + (beta * b) * dq;  // Mutant: damping sign flipped.
#else
  command.tau_nm = tau_spring - (beta * b) * dq;  // eq. (18)
#endif
  CheckFiniteTorque(kName, command.tau_nm, state.time_s);
  // Last stage: the command's rate stays under the robot's reflex.
  command.tau_nm = rate_limit_.Apply(command.tau_nm, dt_s);
  previous_energy_scaling_ = lambda;

  command.telemetry.reserve(14);
  command.telemetry.push_back(potential_j);
  command.telemetry.push_back(kinetic_j);
  command.telemetry.push_back(kinetic_j + potential_j);
  command.telemetry.push_back(tank.energy_j);
  command.telemetry.push_back(p_task_w);
  command.telemetry.push_back(tank.flow_w);
  command.telemetry.push_back(lambda);
  command.telemetry.push_back(beta);
  command.telemetry.push_back(gamma);
  command.telemetry.push_back(p_motion_w);
  command.telemetry.push_back(command.tau_nm.dot(dq));
  command.telemetry.push_back(tank.draw_switch);
  command.telemetry.push_back(tank.fill_switch);
  command.telemetry.push_back(rate_limit_.saturated() ? 1.0 : 0.0);
  CheckFiniteTelemetry(*this, command.telemetry, state.time_s);
  return command;
}

ControllerPromises EnergyAwareImpedancePromises(const EnergyAwareImpedanceParams& p) {
  ControllerPromises out;
  out.max_e_total_j = p.energy_limit_j;
  out.max_power_w = p.motion_power_limit_w;
  out.tank_min_j = p.tank.energy_min_j;
  out.tank_max_j = p.tank.energy_max_j;
  out.tank_initial_j = p.tank.energy_initial_j;
  out.tank_power_min_w = p.tank.power_min_w;
  // γ scales the whole spring torque (eq. 15) and the rest, −β D q̇ with
  // β >= 1 (eq. 17-18), only dissipates: the tank powers all non-dissipative
  // torque (up to the torque-rate limiter's correction, see controllers/README.md).
  out.tank_powers_all = true;
  if (p.stiffness_coupling_n_per_rad == 0.0) {
    out.stiffness_translational_n_per_m = p.stiffness_translational_n_per_m;
    out.stiffness_rotational_nm_per_rad = p.stiffness_rotational_n_m_per_rad;
  }
  return out;
}

}  // namespace faultbench
