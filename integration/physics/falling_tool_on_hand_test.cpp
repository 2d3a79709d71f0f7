// The shipped case falling_tool_on_hand (broken shaft + a forefinger resting
// on the plate, channel "hand_plate") with every built-in controller: the
// falling bit reaches the finger, and the first impact's peak force agrees
// with the closed form of a mass on a spring, computed from the robot model
// (not from the contact law's output):
//   m_z ẍ = F_0 − k x,  x(0) = 0, ẋ(0) = v   ⇒   F_peak = F_0 + √(F_0² + k m_z v²)
// with k the finger's spring constant (ISO/TS 15066 area 19), v the bit
// tip's downward speed at the start of the contact tick, m_z the arm's
// effective mass at the TCP along z, 1 / (e_zᵀ J M⁻¹ Jᵀ e_z), and F_0 the
// downward force the controller's torque produces at the tip then
// (m_z e_zᵀ J M⁻¹ τ_cmd). The finger is backed by the rigid plate, so its own
// effective mass does not move and does not enter (m_H → ∞ in ISO/TS 15066's
// reduced mass). Tissue damping (50 N·s/m), the controller's damping and
// the arm's compliance are left out of the closed form: tolerance 10 % (measured
// 2.8-5.4 % below it; a forearm's 40 N/mm instead of 75 would be 27 % off).
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "faultbench/controllers/controller_registry.h"
#include "faultbench/faults/builtin_faults.h"
#include "faultbench/faults/case_file.h"
#include "faultbench/model/kdl_model.h"
#include "faultbench/run/runner.h"
#include "faultbench/sim/world.h"

namespace faultbench {
namespace {

constexpr double kTolerance = 0.10;

RunRecord RunShipped(const std::string& controller) {
  const RunSettings settings;
  const Scenario scenario = LoadScenario(DefaultCasesDir() / "falling_tool_on_hand.json",
                                         BuiltinFaults(), settings.cell, settings.task);
  ControllerEntry entry;
  entry.name = controller;
  entry.strategy = FindBuiltinController(controller)->strategy;
  return RunCase(
      scenario, entry,
      [](const std::string& n, const nlohmann::json& p, const std::string& s) {
        return MakeController(n, p, s);
      },
      BuiltinFaults(), settings);
}

Vector7 Row7(const Trace& t, size_t row, const std::string& prefix) {
  Vector7 v;
  for (int j = 0; j < 7; ++j) v(j) = t.at(row, t.ColumnIndex(prefix + std::to_string(j + 1)));
  return v;
}

TEST(FallingToolOnHand, TheFallingBitHitsTheFingerAsAMassOnASpring) {
  const double k_n_per_m = IsoTable::Load(DefaultIsoTablePath()).Area(19).spring_constant_n_per_m;
  const RobotDescription robot = LoadRobotDescription(DefaultUrdfPath(), WorldConfig{}.base_link);
  KdlModel kdl(robot, WorldConfig{}.tcp_frame);
  for (const std::string& name : BuiltinControllerNames()) {
    SCOPED_TRACE(name);
    const RunRecord r = RunShipped(name);
    ASSERT_EQ(r.outcome.status, RunOutcome::Status::kCompleted) << r.outcome.message;
    ASSERT_TRUE(r.events.contact_loss_s.has_value());
    ASSERT_TRUE(r.fault_times_s.at(1).has_value());  // the finger was laid down
    const Trace& t = r.outcome.trace;
    const size_t peak = t.ColumnIndex("f_hand_plate_peak");
    size_t first = t.num_rows();
    for (size_t row = 0; row < t.num_rows() && first == t.num_rows(); ++row) {
      if (t.at(row, peak) > 0.0) first = row;
    }
    ASSERT_LT(first, t.num_rows()) << "the falling bit never touched the finger";
    // The contact comes after the screw came free (the finger lies below the
    // bit until then).
    EXPECT_GT(first, static_cast<size_t>(*r.fault_times_s.at(1) / 0.001));
    // Peak of the first contact: until the force is zero again (a rebound)
    // or 0.1 s.
    double measured_n = 0.0;
    for (size_t row = first; row < std::min(t.num_rows(), first + 100); ++row) {
      if (row > first + 2 && t.at(row, peak) == 0.0) break;
      measured_n = std::max(measured_n, t.at(row, peak));
    }
    // Closed form from the state at the start of the contact tick.
    RobotModel model;
    kdl.Compute(Row7(t, first, "q"), Row7(t, first, "dq"), &model);
    const Eigen::Matrix<double, 3, 7> jv = model.O_J_EE.topRows<3>();
    const Matrix7 m_inv = model.mass.inverse();
    const double inv_mz = (jv * m_inv * jv.transpose())(2, 2);
    const double m_z_kg = 1.0 / inv_mz;
    const double v_m_per_s = -(jv * Row7(t, first, "dq"))(2);
    const double f0_n = -m_z_kg * (jv * m_inv * Row7(t, first, "tau_cmd"))(2);
    const double expected_n =
        f0_n + std::sqrt(f0_n * f0_n + k_n_per_m * m_z_kg * v_m_per_s * v_m_per_s);
    RecordProperty("approach_speed_m_per_s", std::to_string(v_m_per_s));
    RecordProperty("effective_mass_kg", std::to_string(m_z_kg));
    std::printf("%s: v = %.4f m/s, m_z = %.3f kg, F_0 = %.2f N, expected %.2f N, measured %.2f N\n",
                name.c_str(), v_m_per_s, m_z_kg, f0_n, expected_n, measured_n);
    EXPECT_GT(v_m_per_s, 0.0);
    EXPECT_NEAR(measured_n, expected_n, kTolerance * expected_n);
  }
}

}  // namespace
}  // namespace faultbench
