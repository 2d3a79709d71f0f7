// Mutants of the example plugin (controllers/examples/energy_aware_plugin)
// for mutation-testing the gate: each build defines one FB_MUTANT_* switch.
// Every mutant declares the promises of the UNMUTATED controller with the
// same parameters (what a buggy controller would claim).
//   FB_MUTANT_STIFFNESS_X110 / _X200  translational stiffness x1.1 / x2
//   FB_MUTANT_LAMBDA_ONE, FB_MUTANT_TANK_BYPASS, FB_MUTANT_DAMPING_FLIP,
//   FB_MUTANT_DAMPING_ZERO            switches inside energy_aware_impedance.cpp
//   FB_MUTANT_INERT                   commands zero torque
//   FB_MUTANT_NOISE                   adds 1e-6 N·m of time-seeded noise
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
  explicit Mutated(std::unique_ptr<Controller> inner)
      : inner_(std::move(inner)),
        rng_(static_cast<uint64_t>(
            std::chrono::steady_clock::now().time_since_epoch().count())) {}
  std::string Name() const override { return inner_->Name(); }
  std::vector<std::string> TelemetryNames() const override { return inner_->TelemetryNames(); }
  void Reset(const faultbench::RobotState& s, const faultbench::RobotModel& m) override {
    inner_->Reset(s, m);
  }
  Command Update(const faultbench::RobotState& s, const faultbench::RobotModel& m,
                 const faultbench::Reference& r, double dt_s) override {
    Command c = inner_->Update(s, m, r, dt_s);
#if defined(FB_MUTANT_INERT)
    c.tau_nm.setZero();
#elif defined(FB_MUTANT_NOISE)
    std::uniform_real_distribution<double> noise(-1e-6, 1e-6);
    for (int j = 0; j < 7; ++j) c.tau_nm(j) += noise(rng_);
#endif
    return c;
  }

 private:
  std::unique_ptr<Controller> inner_;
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
  return std::make_unique<Mutated>(std::make_unique<faultbench::EnergyAwareImpedance>(p));
}

faultbench::ControllerPromises Promises(const nlohmann::json& params, const std::string& source) {
  return faultbench::EnergyAwareImpedancePromises(
      faultbench::EnergyAwareImpedanceParams::FromJson(params, source));
}

}  // namespace

FAULTBENCH_DEFINE_CONTROLLER_PLUGIN(Create)
FAULTBENCH_DEFINE_CONTROLLER_PROMISES(Promises)
