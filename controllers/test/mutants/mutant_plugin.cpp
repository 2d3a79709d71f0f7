// Mutants of the example plugin (controllers/examples/energy_aware_plugin)
// for mutation-testing the gate: each build defines one FB_MUTANT_* switch.
// Every mutant declares the promises of the UNMUTATED controller with the
// same parameters (what a buggy controller would claim).
//   FB_MUTANT_STIFFNESS_X110 / _X200  translational stiffness x1.1 / x2
//   FB_MUTANT_LAMBDA_ONE, FB_MUTANT_TANK_BYPASS, FB_MUTANT_DAMPING_FLIP,
//   FB_MUTANT_DAMPING_ZERO            switches inside energy_aware_impedance.cpp
//   FB_MUTANT_INERT                   commands zero torque
//   FB_MUTANT_NOISE                   adds 1e-6 N·m of time-seeded noise
//   FB_MUTANT_FORCE_WINDUP            integral action along the tool axis
//                                     with no anti-windup, after the task's work
//
// force_windup, the bug: someone adds integral action to the hold after the
// task's work (phases release and interaction, from the Reference) to remove
// the steady-state sag an impedance leaves (friction, a heavier tool). Along
// the tool axis a (O_T_EE's z column) the integral grows with the pose error,
//   I(k) = I(k-1) + K_i · aᵀ(p_d − p) · dt,   K_i = K_t / T_i, T_i = 0.35 s,
// from I = 0, and the controller adds the force I·a at the TCP as
// τ += J_vᵀ (I·a) through the model it is given (after the inner controller's
// torque-rate stage). There is no anti-windup (no clamp, no freeze while in
// contact, no bleed): when something blocks the tool short of its reference
// the integral grows without bound. With the example's K_t = 900 N/m, K_i =
// 2571 N/(m·s). In falling_tool_on_hand the pose-offset task leaves the
// reference ~10 mm below the finger the bit lands on, so the force on the
// finger ramps at ~24 N/s after the contact loss (15.623 s) instead of resting
// at 9.9 N: 140 N at 21.093 s, 159.2 N at the end (22 s); |tau_J6| <= 10.6
// N·m (limit 12), the windup's torque rate <= 27 N·m/s. T_i is the brief's
// "rate under the reflex": measured, T_i = 0.30 s reaches 140 N at 20.306 s
// and trips the joint-6 torque reflex at 21.751 s (~172 N); 0.40 s reaches
// 142 N at 21.881 s; 0.50 s stays under 140 N (118 N) in the 22 s case.
// Measured: bench/README.md, "Mutation test". The integral is telemetry
// `windup_force_n` (I, N, along a).
#include <chrono>
#include <memory>
#include <random>
#include <string>

#include "faultbench/controllers/energy_aware_impedance.h"
#include "faultbench/controllers/plugin_export.h"

namespace {

using faultbench::Command;
using faultbench::Controller;

// Wraps the controller and changes its torque.
class Mutated final : public Controller {
 public:
  Mutated(std::unique_ptr<Controller> inner, double integral_gain_n_per_m_s)
      : inner_(std::move(inner)),
        integral_gain_n_per_m_s_(integral_gain_n_per_m_s),
        rng_(static_cast<uint64_t>(
            std::chrono::steady_clock::now().time_since_epoch().count())) {}
  std::string Name() const override { return inner_->Name(); }
  std::vector<std::string> TelemetryNames() const override {
    std::vector<std::string> names = inner_->TelemetryNames();
#if defined(FB_MUTANT_FORCE_WINDUP)
    names.push_back("windup_force_n");
#endif
    return names;
  }
  void Reset(const faultbench::RobotState& s, const faultbench::RobotModel& m) override {
    inner_->Reset(s, m);
    windup_force_n_ = 0.0;
  }
  Command Update(const faultbench::RobotState& s, const faultbench::RobotModel& m,
                 const faultbench::Reference& r, double dt_s) override {
    Command c = inner_->Update(s, m, r, dt_s);
#if defined(FB_MUTANT_INERT)
    c.tau_nm.setZero();
#elif defined(FB_MUTANT_NOISE)
    std::uniform_real_distribution<double> noise(-1e-6, 1e-6);
    for (int j = 0; j < 7; ++j) c.tau_nm(j) += noise(rng_);
#elif defined(FB_MUTANT_FORCE_WINDUP)
    if (r.phase == faultbench::TaskPhase::kRelease ||
        r.phase == faultbench::TaskPhase::kInteraction) {
      const Eigen::Vector3d axis = s.O_T_EE.linear().col(2);
      const double error_m = axis.dot(r.O_T_d.translation() - s.O_T_EE.translation());
      windup_force_n_ += integral_gain_n_per_m_s_ * error_m * dt_s;  // no anti-windup
      c.tau_nm += m.O_J_EE.topRows<3>().transpose() * (windup_force_n_ * axis);
    }
    c.telemetry.push_back(windup_force_n_);
#endif
    return c;
  }

 private:
  std::unique_ptr<Controller> inner_;
  double integral_gain_n_per_m_s_;  // K_i of force_windup
  double windup_force_n_ = 0.0;     // its integral I
  std::mt19937_64 rng_;
};

std::unique_ptr<Controller> Create(const nlohmann::json& params, const std::string& source) {
  faultbench::EnergyAwareImpedanceParams p =
      faultbench::EnergyAwareImpedanceParams::FromJson(params, source);
#if defined(FB_MUTANT_STIFFNESS_X110)
  p.stiffness_translational_n_per_m *= 1.1;
#elif defined(FB_MUTANT_STIFFNESS_X200)
  p.stiffness_translational_n_per_m *= 2.0;
#endif
  // force_windup's K_i = K_t / T_i with T_i = 0.3 s (unused by the others).
  const double integral_gain_n_per_m_s = p.stiffness_translational_n_per_m / 0.35;
  return std::make_unique<Mutated>(std::make_unique<faultbench::EnergyAwareImpedance>(p),
                                   integral_gain_n_per_m_s);
}

faultbench::ControllerPromises Promises(const nlohmann::json& params, const std::string& source) {
  return faultbench::EnergyAwareImpedancePromises(
      faultbench::EnergyAwareImpedanceParams::FromJson(params, source));
}

}  // namespace

FAULTBENCH_DEFINE_CONTROLLER_PLUGIN(Create)
FAULTBENCH_DEFINE_CONTROLLER_PROMISES(Promises)
