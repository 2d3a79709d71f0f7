#include "faultbench/controllers/energy_aware_impedance.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "faultbench/controllers/controller_fault.h"
#include "test_fixtures.h"

namespace faultbench {
namespace {

using test::Translated;

// Telemetry indices, checked against TelemetryNames() below.
enum Tm {
  kU = 0, kT, kETotal, kETank, kPTask, kFlow, kLambda, kBeta, kGamma, kPMotion,
  kPMotionScaled, kK, kJ, kRateSaturated
};

// Parameters for checking the control law itself (eq. 2-18) exactly: the
// last stage, torque-rate saturation, is made inactive (1e9 N·m/s, the top
// of its range). The stage has its own tests (torque_rate_saturation_test).
EnergyAwareImpedanceParams LawParams() {
  EnergyAwareImpedanceParams p;
  p.torque_rate_limit_n_m_per_s = 1e9;
  return p;
}

TEST(EnergyAwareImpedance, TelemetryNamesCarryUnits) {
  const std::vector<std::string> expected = {
      "u_spring_j",       "t_kinetic_j",       "e_total_j",      "e_tank_j",
      "p_task_w",         "tank_flow_w",       "energy_scaling", "damping_scaling",
      "power_scaling",    "p_motion_w",        "p_motion_scaled_w",
      "tank_draw_switch", "tank_fill_switch", "torque_rate_saturated"};
  EXPECT_EQ(EnergyAwareImpedance().TelemetryNames(), expected);
  EXPECT_EQ(expected.size(), static_cast<std::size_t>(kRateSaturated) + 1);
}

TEST(EnergyAwareImpedance, EnergyScalingEquation) {
  // Eq. (4)/(14) with Ē = 0.7 J, U the unscaled potential.
  EXPECT_EQ(EnergyScaling(0.2, 0.4, 0.7, 1.0, 1.0), 1.0);          // 0.6 <= 0.7
  EXPECT_EQ(EnergyScaling(0.3, 0.4, 0.7, 1.0, 0.5), 1.0);          // on the bound: case 1
  EXPECT_DOUBLE_EQ(EnergyScaling(0.2, 4.5, 0.7, 1.0, 1.0), 0.5 / 4.5);
  EXPECT_DOUBLE_EQ(EnergyScaling(0.0, 1.4, 0.7, 1.0, 1.0), 0.5);
  EXPECT_EQ(EnergyScaling(0.9, 4.5, 0.7, 1.0, 1.0), 0.0);          // T > Ē: off, not negative
  EXPECT_EQ(EnergyScaling(0.9, 0.0, 0.7, 1.0, 1.0), 0.0);          // no spring energy at all
  // Empty tank (k = 0): held at λ(t−1) ...
  EXPECT_EQ(EnergyScaling(0.0, 0.1, 0.7, 0.0, 0.3), 0.3);
  EXPECT_EQ(EnergyScaling(0.0, 1.4, 0.7, 0.0, 0.3), 0.3);
  // ... but still allowed to fall (text under eq. 14).
  EXPECT_DOUBLE_EQ(EnergyScaling(0.0, 7.0, 0.7, 0.0, 0.3), 0.1);
}

TEST(EnergyAwareImpedance, DampingScalingEquation) {
  // Eq. (17): β = 1 if P_motion <= P̄; else (γ τ_Kᵀq̇ − P̄) / (q̇ᵀ B q̇).
  EXPECT_EQ(DampingScaling(0.3, 0.1, 0.5), 1.0);    // P_motion = 0.2
  EXPECT_EQ(DampingScaling(0.75, 0.25, 0.5), 1.0);  // P_motion = 0.5: on the bound
  EXPECT_DOUBLE_EQ(DampingScaling(2.0, 0.5, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(2.0 - DampingScaling(2.0, 0.5, 0.5) * 0.5, 0.5);  // power lands on P̄
  EXPECT_EQ(DampingScaling(0.0, 0.0, 0.5), 1.0);    // at rest
}

struct Fixture {
  RobotState state;
  RobotModel model;
  Reference reference;
  Fixture() {
    model.O_J_EE = test::SelectionJacobian();  // ẋ = (q̇0 + q̇6, q̇1, ..., q̇5)
    model.mass = 2.0 * Matrix7::Identity();
  }
  void SetOffset(const Eigen::Vector3d& offset) {
    state.O_T_EE = Translated(reference.O_T_d, offset);
    model.O_T_EE = state.O_T_EE;
  }
};

Vector7 Joints06(double v) {
  Vector7 t = Vector7::Zero();
  t(0) = v;
  t(6) = v;
  return t;
}

TEST(EnergyAwareImpedance, BelowEnergyBoundIsTheStandardSpring) {
  Fixture f;
  f.SetOffset({0.01, 0.0, 0.0});  // U = ½·900·1e-4 = 0.045 J
  EnergyAwareImpedance c(LawParams());
  const Command cmd = c.Update(f.state, f.model, f.reference, 0.001);
  EXPECT_LT((cmd.tau_nm - Joints06(-9.0)).norm(), 1e-12);
  EXPECT_EQ(cmd.telemetry[kLambda], 1.0);
  EXPECT_EQ(cmd.telemetry[kBeta], 1.0);
  EXPECT_EQ(cmd.telemetry[kGamma], 1.0);
  EXPECT_NEAR(cmd.telemetry[kU], 0.045, 1e-12);
  EXPECT_EQ(cmd.telemetry[kETank], 3.0);
}

TEST(EnergyAwareImpedance, AboveEnergyBoundScalesTheSpring) {
  Fixture f;
  f.SetOffset({0.1, 0.0, 0.0});  // U = 4.5 J
  f.state.dq(1) = std::sqrt(0.2);  // T = ½·2·0.2 = 0.2 J, ẋ ⟂ w so P_task = 0
  EnergyAwareImpedance c(LawParams());
  const Command cmd = c.Update(f.state, f.model, f.reference, 0.001);
  const double lambda = (0.7 - 0.2) / 4.5;
  EXPECT_NEAR(cmd.telemetry[kLambda], lambda, 1e-12);
  EXPECT_NEAR(cmd.telemetry[kETotal], 0.7, 1e-12);
  EXPECT_NEAR(cmd.telemetry[kT], 0.2, 1e-15);
  Vector7 expected = Joints06(-90.0 * lambda);
  expected(1) = -5.0 * std::sqrt(0.2);
  EXPECT_LT((cmd.tau_nm - expected).norm(), 1e-10);
}

TEST(EnergyAwareImpedance, PowerScalingLimitsInjectionToTheTankLimit) {
  Fixture f;
  f.SetOffset({0.01, 0.0, 0.0});   // w = −9 N along x
  f.state.dq(0) = -0.5;            // towards equilibrium: spring power 4.5 W, T = 0.25 J
  EnergyAwareImpedance c(LawParams());
  const Command cmd = c.Update(f.state, f.model, f.reference, 0.001);
  const double gamma = 0.175 / 4.5;  // eq. (13)
  EXPECT_NEAR(cmd.telemetry[kPTask], -4.5, 1e-12);
  EXPECT_NEAR(cmd.telemetry[kGamma], gamma, 1e-12);
  EXPECT_EQ(cmd.telemetry[kLambda], 1.0);
  EXPECT_EQ(cmd.telemetry[kBeta], 1.0);  // 0.175 − 1.25 < 0.5
  Vector7 expected = Joints06(-9.0 * gamma);
  expected(0) += 2.5;
  EXPECT_LT((cmd.tau_nm - expected).norm(), 1e-12);
  EXPECT_NEAR(cmd.telemetry[kETank], 3.0 - 0.175 * 0.001, 1e-15);
  // Moving away (P_task > 0): γ = 1, the tank fills.
  f.state.dq(0) = +0.5;
  const Command away = c.Update(f.state, f.model, f.reference, 0.001);
  EXPECT_EQ(away.telemetry[kGamma], 1.0);
  EXPECT_NEAR(away.telemetry[kETank], 3.0 - 0.175e-3 + 4.5e-3, 1e-12);
}

TEST(EnergyAwareImpedance, DampingInjectionAbovePowerBound) {
  Fixture f;
  f.SetOffset({0.01, 0.0, 0.0});
  f.state.dq(0) = -0.5;  // spring power 4.5 W, damping power 5·0.25 = 1.25 W
  EnergyAwareImpedanceParams p = LawParams();
  p.tank.power_min_w = -100.0;  // γ = 1, so that β is what limits the power
  EnergyAwareImpedance c(p);
  const Command cmd = c.Update(f.state, f.model, f.reference, 0.001);
  const double beta = (4.5 - 0.5) / 1.25;  // 3.2
  EXPECT_EQ(cmd.telemetry[kGamma], 1.0);
  EXPECT_NEAR(cmd.telemetry[kBeta], beta, 1e-12);
  EXPECT_NEAR(cmd.telemetry[kPMotion], 4.5 - 1.25, 1e-12);
  Vector7 expected = Joints06(-9.0);
  expected(0) += beta * 5.0 * 0.5;
  EXPECT_LT((cmd.tau_nm - expected).norm(), 1e-12);
  EXPECT_NEAR(cmd.tau_nm.dot(f.state.dq), 0.5, 1e-12);  // lands on P̄_motion
  EXPECT_NEAR(cmd.telemetry[kPMotionScaled], 0.5, 1e-12);
}

TEST(EnergyAwareImpedance, EnergyScalingHeldWhileTankEmpty) {
  Fixture f;
  EnergyAwareImpedanceParams p = LawParams();
  p.tank.energy_initial_j = p.tank.energy_min_j;  // empty tank: k = 0 while P_task <= 0
  EnergyAwareImpedance c(p);
  f.SetOffset({0.1, 0.0, 0.0});  // λ = 0.7/4.5
  Command cmd = c.Update(f.state, f.model, f.reference, 0.001);
  const double lambda = 0.7 / 4.5;
  EXPECT_NEAR(cmd.telemetry[kLambda], lambda, 1e-12);
  EXPECT_EQ(cmd.telemetry[kK], 0.0);
  f.SetOffset({0.01, 0.0, 0.0});  // λ would be 1, but the tank is empty
  cmd = c.Update(f.state, f.model, f.reference, 0.001);
  EXPECT_NEAR(cmd.telemetry[kLambda], lambda, 1e-12);
  EXPECT_LT((cmd.tau_nm - Joints06(-9.0 * lambda)).norm(), 1e-12);  // P_task = 0: γ = 1
  // Moving towards equilibrium with an empty tank: held λ, no injection (γ = 0).
  f.state.dq(0) = -0.1;
  cmd = c.Update(f.state, f.model, f.reference, 0.001);
  EXPECT_NEAR(cmd.telemetry[kLambda], lambda, 1e-12);
  EXPECT_EQ(cmd.telemetry[kGamma], 0.0);
  EXPECT_LT((cmd.tau_nm - (-5.0 * f.state.dq)).norm(), 1e-12);
  EXPECT_EQ(cmd.telemetry[kETank], 0.5);
  // Moving away (P_task > 0): k = 1, λ returns to eq. (14) case 1, tank fills.
  f.state.dq(0) = +0.1;
  cmd = c.Update(f.state, f.model, f.reference, 0.001);
  EXPECT_EQ(cmd.telemetry[kK], 1.0);
  EXPECT_EQ(cmd.telemetry[kLambda], 1.0);
  EXPECT_GT(cmd.telemetry[kETank], 0.5);
  // Reset restores the tank and λ(t−1) = 1.
  c.Reset(f.state, f.model);
  f.state.dq.setZero();
  cmd = c.Update(f.state, f.model, f.reference, 0.001);
  EXPECT_EQ(cmd.telemetry[kETank], 0.5);
  EXPECT_EQ(cmd.telemetry[kLambda], 1.0);
}

// The test's own closed form of the spring potential for isotropic K (no
// co-stiffness, no traces): U = ½ k_t |p|² + k_r (1 − cos θ).
double ClosedFormPotential(const Eigen::Isometry3d& ee, const Eigen::Isometry3d& d) {
  const double angle = Eigen::AngleAxisd(d.linear().transpose() * ee.linear()).angle();
  return 0.5 * 900.0 * (ee.translation() - d.translation()).squaredNorm() +
         40.0 * (1.0 - std::cos(angle));
}

TEST(EnergyAwareImpedance, LargeDisplacementRespectsEnergyAndPowerBounds) {
  // Released from 0.37 m and 0.3 rad away (U ≈ 65 J at full stiffness), then
  // pushed by a "human" and released again. Every tick: E_total = T + λU,
  // with T = ½ q̇ᵀ M q̇ and U from the closed form above, is <= Ē = 0.7 J
  // (the bound holds on the sampled state of each tick; between ticks the
  // physics can move by one tick) unless the push alone makes T > Ē, in
  // which case λ = 0; and τᵀq̇ <= P̄ = 0.5 W. Passivity: the
  // work the controller has done on the arm, Σ τᵀq̇ dt, never exceeds what
  // the tank has given, E_tank(0) − E_tank(t).
  std::mt19937_64 rng(test::TestSeed());
  test::LinearArm arm;
  arm.mass = test::RandomMass(rng);
  arm.jacobian = test::RandomJacobian(rng);
  arm.O_T_EE0 = test::RandomPose(rng, 1.0, 0.5);
  Reference reference;
  reference.O_T_d = Translated(arm.O_T_EE0, {0.3, -0.1, 0.2});
  reference.O_T_d.linear() = test::ExpRotation({0.0, 0.3, 0.0}) * arm.O_T_EE0.linear();

  EnergyAwareImpedance c;
  c.Reset(arm.State(), arm.Model());
  const double dt = 0.001;
  double min_lambda = 1.0;
  double max_beta = 1.0;
  const double start_distance = ClosedFormPotential(arm.Pose(), reference.O_T_d);
  double work_j = 0.0;
  double max_work_j = 0.0;
  double u_before_push = 0.0;
  for (int tick = 0; tick < 8000; ++tick) {
    const RobotState state = arm.State();
    const RobotModel model = arm.Model();
    const Command cmd = c.Update(state, model, reference, dt);
    const double T = 0.5 * state.dq.dot(arm.mass * state.dq);
    const double U = ClosedFormPotential(state.O_T_EE, reference.O_T_d);
    const double lambda = cmd.telemetry[kLambda];
    if (tick < 4000) {
      ASSERT_LE(T, 0.7) << "tick " << tick;  // no external input yet
    }
    if (T <= 0.7) {
      ASSERT_LE(T + lambda * U, 0.7 + 1e-9) << "tick " << tick;
    } else {
      ASSERT_EQ(lambda, 0.0) << "tick " << tick;  // the push alone exceeds Ē: spring off
    }
    if (tick == 3999) u_before_push = U;
    ASSERT_NEAR(cmd.telemetry[kETotal], T + lambda * U, 1e-9) << "tick " << tick;
    ASSERT_LE(cmd.tau_nm.dot(state.dq), 0.5 + 1e-9) << "tick " << tick;
    ASSERT_GE(cmd.telemetry[kETank], 0.5);
    ASSERT_LE(cmd.telemetry[kETank], 5.0);
    work_j += cmd.tau_nm.dot(state.dq) * dt;
    max_work_j = std::max(max_work_j, work_j);
    ASSERT_LE(work_j, 3.0 - cmd.telemetry[kETank] + 1e-9) << "tick " << tick;
    min_lambda = std::min(min_lambda, lambda);
    max_beta = std::max(max_beta, cmd.telemetry[kBeta]);
    Vector6 push = Vector6::Zero();
    if (tick >= 4000 && tick < 5000) push << 0.0, 0.0, 8.0, 0.0, 0.0, 0.0;  // 8 N for 1 s
    arm.Step(cmd.tau_nm, push, dt);
  }
  EXPECT_LT(min_lambda, 0.05);  // the scaling was exercised
  EXPECT_GT(max_work_j, 0.001);  // and the controller did work (≈ 0.01-0.02 J)
  // It moved most of the way to the equilibrium before the push.
  EXPECT_LT(u_before_push, 0.25 * start_distance);
}

TEST(EnergyAwareImpedance, RandomInputsKeepEveryInvariant) {
  // Arbitrary state sequences (not a trajectory): finite torques, λ in [0, 1],
  // β >= 1, γ in [0, 1], tank in bounds, τᵀq̇ <= P̄, E_total <= max(Ē, T).
  // These are invariants of the law, eq. (18): the rate stage is made
  // inactive. With it (defaults), τᵀq̇ <= P̄ does not hold on every tick of
  // such jumps (the clipped torque is not the β-scaled one); see README.
  std::mt19937_64 rng(test::TestSeed() + 7);
  EnergyAwareImpedance c(LawParams());
  Fixture f;
  const std::uint64_t count = test::TestCount(5000);
  double work_j = 0.0;
  for (std::uint64_t i = 0; i < count; ++i) {
    f.model.mass = test::RandomMass(rng);
    f.model.O_J_EE = test::RandomJacobian(rng);
    f.reference.O_T_d = test::RandomPose(rng, 3.0, 1.0);
    f.state.O_T_EE = test::RandomPose(rng, 3.0, 1.0);
    for (int j = 0; j < 7; ++j) f.state.dq(j) = test::Uniform(rng, -1.0, 1.0) * (i % 3 == 0 ? 0.01 : 1.0);
    const Command cmd = c.Update(f.state, f.model, f.reference, 0.001);
    const double T = 0.5 * f.state.dq.dot(f.model.mass * f.state.dq);
    ASSERT_TRUE(cmd.tau_nm.allFinite());
    ASSERT_GE(cmd.telemetry[kLambda], 0.0);
    ASSERT_LE(cmd.telemetry[kLambda], 1.0);
    ASSERT_GE(cmd.telemetry[kBeta], 1.0);
    ASSERT_GE(cmd.telemetry[kGamma], 0.0);
    ASSERT_LE(cmd.telemetry[kGamma], 1.0);
    ASSERT_GE(cmd.telemetry[kETank], 0.5);
    ASSERT_LE(cmd.telemetry[kETank], 5.0);
    ASSERT_LE(cmd.tau_nm.dot(f.state.dq), 0.5 + 1e-9);
    ASSERT_LE(cmd.telemetry[kETotal], std::max(0.7, T) + 1e-9);
    // Sampled passivity: Σ τᵀq̇ dt <= E_tank(0) − E_tank.
    work_j += cmd.tau_nm.dot(f.state.dq) * 0.001;
    ASSERT_LE(work_j, 3.0 - cmd.telemetry[kETank] + 1e-9) << "step " << i;
  }
}

TEST(EnergyAwareImpedance, NonFiniteInputThrowsControllerFault) {
  Fixture f;
  EnergyAwareImpedance c;
  f.state.time_s = 1.25;
  f.state.dq(2) = std::numeric_limits<double>::quiet_NaN();
  try {
    c.Update(f.state, f.model, f.reference, 0.001);
    FAIL() << "no throw";
  } catch (const ControllerFault& e) {
    EXPECT_STREQ(e.what(),
                 "energy_aware_impedance: non-finite input state.dq[2] = nan at t = 1.25 s");
  }
  f.state.dq(2) = 0.0;
  EXPECT_THROW(c.Update(f.state, f.model, f.reference, 0.0), ControllerFault);
  // Finite but overflowing inputs: a ControllerFault too, not an internal error.
  f.SetOffset({0.01, 0.0, 0.0});
  f.state.dq(0) = 1e300;
  try {
    c.Update(f.state, f.model, f.reference, 0.001);
    FAIL() << "no throw";
  } catch (const ControllerFault& e) {
    EXPECT_EQ(std::string(e.what()).rfind("energy_aware_impedance: non-finite ", 0), 0u)
        << e.what();
  }
}

TEST(EnergyAwareImpedance, DeterministicAcrossFreshInstances) {
  std::mt19937_64 rng(test::TestSeed() + 3);
  EnergyAwareImpedance a;
  EnergyAwareImpedance b;
  Fixture f;
  for (int i = 0; i < 200; ++i) {
    f.state.O_T_EE = test::RandomPose(rng, 1.0, 0.3);
    for (int j = 0; j < 7; ++j) f.state.dq(j) = test::Uniform(rng, -0.5, 0.5);
    const Command ca = a.Update(f.state, f.model, f.reference, 0.001);
    const Command cb = b.Update(f.state, f.model, f.reference, 0.001);
    for (int j = 0; j < 7; ++j) ASSERT_EQ(ca.tau_nm(j), cb.tau_nm(j));
    ASSERT_EQ(ca.telemetry, cb.telemetry);
  }
}

}  // namespace
}  // namespace faultbench
