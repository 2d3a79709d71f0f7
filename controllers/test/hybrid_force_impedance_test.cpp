#include "faultbench/controllers/hybrid_force_impedance.h"

#include <cmath>

#include <gtest/gtest.h>

#include "test_fixtures.h"

namespace faultbench {
namespace {

enum Tm {
  kU = 0, kT, kETotal, kETank, kPTask, kFlow, kGamma, kK, kJ, kFd, kFm, kFe, kFi, kFcmd,
  kRateSaturated
};

// Parameters for checking the control law itself exactly: the last stage,
// torque-rate saturation, is made inactive (1e9 N·m/s, the top of its
// range). The stage has its own tests (torque_rate_saturation_test).
HybridForceImpedanceParams LawParams() {
  HybridForceImpedanceParams p;
  p.torque_rate_limit_n_m_per_s = 1e9;
  return p;
}

TEST(HybridForceImpedance, TelemetryNames) {
  const std::vector<std::string> expected = {
      "u_spring_j",    "t_kinetic_j",      "e_total_j",        "e_tank_j",
      "p_task_w",      "tank_flow_w",      "power_scaling",    "tank_draw_switch",
      "tank_fill_switch", "f_desired_n",   "f_measured_n",     "f_error_n",
      "f_integral_n",  "f_command_n",   "torque_rate_saturated"};
  EXPECT_EQ(HybridForceImpedance().TelemetryNames(), expected);
  EXPECT_EQ(expected.size(), static_cast<std::size_t>(kRateSaturated) + 1);
}

// Bit pointing down: tool z = −base z (rotation of π about base x).
struct Fixture {
  RobotState state;
  RobotModel model;
  Reference reference;
  Fixture() {
    reference.O_T_d.linear() = test::ExpRotation({M_PI, 0.0, 0.0});
    reference.O_T_d.translation() = Eigen::Vector3d(0.4, 0.0, 0.2);
    state.O_T_EE = reference.O_T_d;
    model.O_T_EE = state.O_T_EE;
    model.O_J_EE = test::SelectionJacobian();
    model.mass = 2.0 * Matrix7::Identity();
    reference.O_F_d << 0.0, 0.0, -15.0, 0.0, 0.0, 0.0;  // paper: w_desired,z = −f_engage
    reference.force_control = true;
  }
};

TEST(HybridForceImpedance, AppliedForceSign) {
  Eigen::Isometry3d down = Eigen::Isometry3d::Identity();
  down.linear() = test::ExpRotation({M_PI, 0.0, 0.0});
  Vector6 f_ext;
  f_ext << 0.0, 0.0, 12.0, 0.0, 0.0, 0.0;  // the surface pushes the bit up
  EXPECT_NEAR(AppliedToolZForce(down, f_ext), 12.0, 1e-12);  // robot presses along tool z
}

TEST(HybridForceImpedance, ForceLoopHandComputed) {
  Fixture f;
  f.state.O_F_ext << 0.0, 0.0, 10.0, 0.0, 0.0, 0.0;  // robot applies 10 N
  HybridForceImpedance c(LawParams());
  c.Reset(f.state, f.model);  // filter starts at the measured 10 N
  const Command cmd = c.Update(f.state, f.model, f.reference, 0.001);
  // e = 15 − 10 = 5; I = 5·5·0.001; f_cmd = 15 + 0.2·5 + I.
  const double f_cmd = 15.0 + 1.0 + 0.025;
  EXPECT_NEAR(cmd.telemetry[kFd], 15.0, 1e-12);
  EXPECT_NEAR(cmd.telemetry[kFm], 10.0, 1e-12);
  EXPECT_NEAR(cmd.telemetry[kFe], 5.0, 1e-12);
  EXPECT_NEAR(cmd.telemetry[kFi], 0.025, 1e-12);
  EXPECT_NEAR(cmd.telemetry[kFcmd], f_cmd, 1e-12);
  Vector7 expected = Vector7::Zero();
  expected(2) = -f_cmd;  // pushes down (tool z) through ẋ_z = q̇_2
  EXPECT_LT((cmd.tau_nm - expected).norm(), 1e-12);
  EXPECT_EQ(cmd.telemetry[kGamma], 1.0);  // at rest: no power
  EXPECT_EQ(cmd.telemetry[kETank], 3.0);
}

TEST(HybridForceImpedance, TankLimitsForceLoopPowerAfterContactLoss) {
  Fixture f;  // free space, falling at 0.1 m/s
  HybridForceImpedance c(LawParams());
  c.Reset(f.state, f.model);
  f.state.dq(2) = -0.1;
  const Command cmd = c.Update(f.state, f.model, f.reference, 0.001);
  const double f_cmd = 15.0 + 0.2 * 15.0 + 5.0 * 15.0 * 0.001;
  EXPECT_NEAR(cmd.telemetry[kPTask], -0.1 * f_cmd, 1e-12);
  const double gamma = 0.175 / (0.1 * f_cmd);  // eq. (13)
  EXPECT_NEAR(cmd.telemetry[kGamma], gamma, 1e-12);
  // τ_2 = γ·(−f_cmd) − 5·(−0.1) = −1.75 + 0.5; injected power = 0.175 W.
  EXPECT_NEAR(cmd.tau_nm(2), -1.25, 1e-12);
  EXPECT_NEAR(cmd.telemetry[kETank], 3.0 - 0.175e-3, 1e-15);
  // Anti-windup: while γ < 1 the integral does not grow.
  const double integral = cmd.telemetry[kFi];
  const Command next = c.Update(f.state, f.model, f.reference, 0.001);
  EXPECT_EQ(next.telemetry[kFi], integral);
}

TEST(HybridForceImpedance, IntegralIsBoundedAndResetWhenForceControlEnds) {
  Fixture f;  // at rest in free space: γ = 1, persistent error 15 N
  HybridForceImpedance c(LawParams());
  c.Reset(f.state, f.model);
  Command cmd;
  for (int i = 0; i < 1000; ++i) cmd = c.Update(f.state, f.model, f.reference, 0.001);
  EXPECT_EQ(cmd.telemetry[kFi], 10.0);
  EXPECT_NEAR(cmd.telemetry[kFcmd], 15.0 + 3.0 + 10.0, 1e-12);  // ≈ the paper's 26 N
  f.reference.force_control = false;
  cmd = c.Update(f.state, f.model, f.reference, 0.001);
  EXPECT_EQ(cmd.telemetry[kFi], 0.0);
  EXPECT_EQ(cmd.telemetry[kFcmd], 0.0);
  EXPECT_LT(cmd.tau_nm.norm(), 1e-12);  // at equilibrium, at rest, no force loop
}

TEST(HybridForceImpedance, ImpedancePartUsesTableIStiffness) {
  Fixture f;
  f.reference.force_control = false;
  f.state.O_T_EE = test::Translated(f.reference.O_T_d, {0.02, 0.0, 0.0});
  HybridForceImpedance c(LawParams());
  const Command cmd = c.Update(f.state, f.model, f.reference, 0.001);
  Vector7 expected = Vector7::Zero();
  expected(0) = -2.0;  // 100 N/m · 2 cm, through joints 0 and 6
  expected(6) = -2.0;
  EXPECT_LT((cmd.tau_nm - expected).norm(), 1e-12);
  EXPECT_NEAR(cmd.telemetry[kU], 0.5 * 100.0 * 0.02 * 0.02, 1e-12);
}

TEST(HybridForceImpedance, TankStaysInBoundsUnderRandomInputs) {
  std::mt19937_64 rng(test::TestSeed() + 5);
  HybridForceImpedance c;
  Fixture f;
  const std::uint64_t count = test::TestCount(5000);
  double force_loop_work_j = 0.0;
  for (std::uint64_t i = 0; i < count; ++i) {
    f.model.O_J_EE = test::RandomJacobian(rng);
    f.state.O_T_EE = test::RandomPose(rng, 3.0, 1.0);
    for (int j = 0; j < 7; ++j) f.state.dq(j) = test::Uniform(rng, -1.0, 1.0);
    f.state.O_F_ext << test::RandomVector3(rng, 30.0), test::RandomVector3(rng, 3.0);
    f.reference.force_control = (i / 100) % 2 == 0;
    const Command cmd = c.Update(f.state, f.model, f.reference, 0.001);
    ASSERT_TRUE(cmd.tau_nm.allFinite());
    ASSERT_GE(cmd.telemetry[kETank], 0.5);
    ASSERT_LE(cmd.telemetry[kETank], 5.0);
    ASSERT_LE(std::abs(cmd.telemetry[kFi]), 10.0);
    // Power the force loop injects never exceeds |P̲_tank|.
    ASSERT_GE(cmd.telemetry[kGamma] * cmd.telemetry[kPTask], -0.175 - 1e-12);
    // Passivity of the tank-powered port: Σ γ w_F·ẋ dt <= E_tank(0) − E_tank.
    force_loop_work_j += -cmd.telemetry[kGamma] * cmd.telemetry[kPTask] * 0.001;
    ASSERT_LE(force_loop_work_j, 3.0 - cmd.telemetry[kETank] + 1e-9) << "step " << i;
  }
}

}  // namespace
}  // namespace faultbench
