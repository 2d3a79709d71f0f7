// Torque-rate saturation (franka_ros saturateTorqueRate), the last stage of
// every built-in controller: τ_k = τ_{k−1} + clamp(τ_d − τ_{k−1}, −Δ, Δ),
// Δ = rate·dt, τ_{−1} = 0 after Reset. Oracles: hand values (dyadic, so that
// the arithmetic is exact), and the same controller with the stage made
// inactive (1e9 N·m/s) for the unsaturated law.
#include "faultbench/controllers/torque_rate_saturation.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "faultbench/common/error.h"
#include "faultbench/controllers/cartesian_impedance.h"
#include "faultbench/controllers/controller_registry.h"
#include "faultbench/controllers/energy_aware_impedance.h"
#include "faultbench/controllers/hybrid_force_impedance.h"
#include "test_fixtures.h"

namespace faultbench {
namespace {

Vector7 Joints(double a, double b, double c, double d, double e, double f, double g) {
  Vector7 v;
  v << a, b, c, d, e, f, g;
  return v;
}

// ---------------------------------------------------------------------------
// The stage on its own.

TEST(TorqueRateSaturation, ClipsEachJointToExactlyDelta) {
  TorqueRateSaturation s(2.0);  // Δ = 2 N·m/s · 0.5 s = 1 N·m
  EXPECT_FALSE(s.saturated());  // nothing applied yet
  const Vector7 out = s.Apply(Joints(5.0, -3.0, 0.5, -0.25, 1.0, -1.0, 0.0), 0.5);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(out(i), Joints(1.0, -1.0, 0.5, -0.25, 1.0, -1.0, 0.0)(i)) << "joint " << i;
  }
  EXPECT_TRUE(s.saturated());  // joints 0 and 1 were clipped
  // Still far: one more Δ from the previous command, per joint and sign.
  const Vector7 next = s.Apply(Joints(5.0, -3.0, 0.5, -0.25, 1.0, -1.0, 0.0), 0.5);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(next(i), Joints(2.0, -2.0, 0.5, -0.25, 1.0, -1.0, 0.0)(i)) << "joint " << i;
  }
  EXPECT_TRUE(s.saturated());
  // Reversal: the step is measured from τ_{k−1}, not from zero.
  const Vector7 back = s.Apply(Joints(-5.0, 3.0, 0.5, -0.25, 1.0, -1.0, 0.0), 0.5);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(back(i), Joints(1.0, -1.0, 0.5, -0.25, 1.0, -1.0, 0.0)(i)) << "joint " << i;
  }
  EXPECT_TRUE(s.saturated());
}

TEST(TorqueRateSaturation, SingleJointClippedSetsTheFlag) {
  TorqueRateSaturation s(4.0);  // Δ = 1 at dt = 0.25 s
  const Vector7 out = s.Apply(Joints(0.0, 0.0, 0.0, 0.0, 0.0, -1.5, 0.0), 0.25);
  EXPECT_EQ(out(5), -1.0);
  for (int i = 0; i < 7; ++i) {
    if (i != 5) {
      EXPECT_EQ(out(i), 0.0) << "joint " << i;
    }
  }
  EXPECT_TRUE(s.saturated());
}

TEST(TorqueRateSaturation, PassesThroughBelowAndOnDelta) {
  TorqueRateSaturation s(2.0);  // Δ = 1 at dt = 0.5 s
  const Vector7 desired = Joints(0.5, -0.5, 1.0, -1.0, 0.0, 0.75, -0.125);
  const Vector7 out = s.Apply(desired, 0.5);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(out(i), desired(i)) << "joint " << i;
  EXPECT_FALSE(s.saturated());  // |step| = Δ exactly is not clipped
  // From there, steps below Δ again pass unchanged.
  const Vector7 desired2 = Joints(1.25, -1.25, 1.5, -0.5, 0.875, 0.0, 0.75);
  const Vector7 out2 = s.Apply(desired2, 0.5);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(out2(i), desired2(i)) << "joint " << i;
  EXPECT_FALSE(s.saturated());
  // A clipped tick followed by one that is not: the flag is per tick.
  s.Apply(Joints(9.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), 0.5);
  EXPECT_TRUE(s.saturated());
  s.Apply(Joints(2.25, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), 0.5);  // joint 0 at Δ, others within
  EXPECT_FALSE(s.saturated());
}

TEST(TorqueRateSaturation, DeltaIsRateTimesThisTicksDt) {
  TorqueRateSaturation s(999.0);
  const double delta = 999.0 * 0.001;
  EXPECT_DOUBLE_EQ(delta, 0.999);
  const Vector7 out = s.Apply(Vector7::Constant(10.0), 0.001);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(out(i), delta) << "joint " << i;
  // A longer tick allows a proportionally larger step.
  const Vector7 out2 = s.Apply(Vector7::Constant(10.0), 0.002);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(out2(i), delta + 999.0 * 0.002) << "joint " << i;
}

TEST(TorqueRateSaturation, ResetReturnsToZero) {
  TorqueRateSaturation s(2.0);
  s.Apply(Vector7::Constant(3.0), 0.5);
  s.Apply(Vector7::Constant(3.0), 0.5);  // at 2
  EXPECT_TRUE(s.saturated());
  s.Reset();
  EXPECT_FALSE(s.saturated());
  // τ_{−1} = 0 again: the next command is clipped to ±Δ from zero ...
  const Vector7 out = s.Apply(Vector7::Constant(-3.0), 0.5);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(out(i), -1.0) << "joint " << i;
  s.Reset();
  // ... and a small one passes from zero unchanged.
  const Vector7 small = Joints(0.5, 0.0, -0.5, 0.25, 0.0, 0.0, 1.0);
  const Vector7 out2 = s.Apply(small, 0.5);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(out2(i), small(i)) << "joint " << i;
  EXPECT_FALSE(s.saturated());
}

TEST(TorqueRateSaturation, NonPositiveRateIsAnInternalError) {
  EXPECT_THROW(TorqueRateSaturation(0.0), InternalError);
  EXPECT_THROW(TorqueRateSaturation(-1.0), InternalError);
}

// ---------------------------------------------------------------------------
// The stage inside each built-in controller.

// At rest, at the start pose of a random "linear arm"; the reference jumps
// 0.2 m and 0.4 rad away (a large step: every joint's law torque is well
// above 1 N·m).
struct StepFixture {
  RobotState state;
  RobotModel model;
  Reference reference;
  StepFixture() {
    std::mt19937_64 rng(test::TestSeed() + 11);
    test::LinearArm arm;
    arm.mass = test::RandomMass(rng);
    arm.jacobian = test::RandomJacobian(rng);
    arm.O_T_EE0 = test::RandomPose(rng, 1.0, 0.5);
    state = arm.State();
    model = arm.Model();
    reference.O_T_d = test::Translated(arm.O_T_EE0, {0.15, -0.1, 0.1});
    reference.O_T_d.linear() = test::ExpRotation({0.4, 0.0, -0.2}) * arm.O_T_EE0.linear();
  }
};

constexpr double kDt = 0.001;
constexpr double kDefaultDelta = 0.999;  // 999 N·m/s · 1 ms

// First tick after Reset from rest: with defaults every joint's change is at
// most 0.999 N·m and is exactly the clamp of the law's torque; with 1e9 the
// same tick is the law itself (unclipped, flag 0). Then, holding the state,
// the default controller ramps by at most Δ a tick and reaches the law.
template <typename ControllerT, typename ParamsT>
void CheckFirstTickAfterStep(std::size_t flag_index, std::size_t telemetry_size) {
  StepFixture f;
  ParamsT law_params;
  law_params.torque_rate_limit_n_m_per_s = 1e9;
  ControllerT law(law_params);
  ControllerT limited;  // defaults: 999 N·m/s
  ASSERT_EQ(limited.TelemetryNames().size(), telemetry_size);
  ASSERT_EQ(limited.TelemetryNames().back(), "torque_rate_saturated");
  ASSERT_EQ(limited.TelemetryNames().at(flag_index), "torque_rate_saturated");
  law.Reset(f.state, f.model);
  limited.Reset(f.state, f.model);

  const Command raw = law.Update(f.state, f.model, f.reference, kDt);
  const Command cmd = limited.Update(f.state, f.model, f.reference, kDt);
  ASSERT_EQ(raw.telemetry.size(), telemetry_size);
  ASSERT_EQ(cmd.telemetry.size(), telemetry_size);

  // 1e9: unclipped, and a large step indeed.
  EXPECT_EQ(raw.telemetry[flag_index], 0.0);
  EXPECT_GT(raw.tau_nm.cwiseAbs().maxCoeff(), 1.0);
  // Defaults: the change from τ_{−1} = 0 is at most 0.999 N·m per joint, and
  // is the clamp of the law's torque.
  EXPECT_EQ(cmd.telemetry[flag_index], 1.0);
  for (int i = 0; i < 7; ++i) {
    EXPECT_LE(std::abs(cmd.tau_nm(i)), kDefaultDelta + 1e-15) << "joint " << i;
    EXPECT_NEAR(cmd.tau_nm(i), std::clamp(raw.tau_nm(i), -kDefaultDelta, kDefaultDelta), 1e-15)
        << "joint " << i;
  }
  // The stage is last: all other telemetry is the law's, unchanged.
  for (std::size_t k = 0; k < telemetry_size; ++k) {
    if (k == flag_index) continue;
    EXPECT_EQ(cmd.telemetry[k], raw.telemetry[k]) << limited.TelemetryNames()[k];
  }

  // Holding the state: at most Δ a tick, until the law's torque is reached.
  Vector7 previous = cmd.tau_nm;
  const int ticks = static_cast<int>(std::ceil(raw.tau_nm.cwiseAbs().maxCoeff() / kDefaultDelta));
  Command last;
  for (int k = 1; k < ticks + 2; ++k) {
    const Command law_k = law.Update(f.state, f.model, f.reference, kDt);
    last = limited.Update(f.state, f.model, f.reference, kDt);
    for (int i = 0; i < 7; ++i) {
      ASSERT_LE(std::abs(last.tau_nm(i) - previous(i)), kDefaultDelta + 1e-12)
          << "tick " << k << " joint " << i;
    }
    ASSERT_EQ(law_k.telemetry[flag_index], 0.0);
    previous = last.tau_nm;
  }
  EXPECT_EQ(last.telemetry[flag_index], 0.0);
  EXPECT_LT((last.tau_nm - raw.tau_nm).norm(), 1e-12);

  // Reset: τ_{−1} = 0 again, so the next tick is clipped from zero again.
  limited.Reset(f.state, f.model);
  const Command again = limited.Update(f.state, f.model, f.reference, kDt);
  EXPECT_EQ(again.telemetry[flag_index], 1.0);
  EXPECT_LT((again.tau_nm - cmd.tau_nm).norm(), 1e-15);
}

TEST(TorqueRateSaturation, CartesianImpedanceFirstTickAfterStep) {
  CheckFirstTickAfterStep<CartesianImpedance, CartesianImpedanceParams>(3, 4);
}

TEST(TorqueRateSaturation, EnergyAwareImpedanceFirstTickAfterStep) {
  CheckFirstTickAfterStep<EnergyAwareImpedance, EnergyAwareImpedanceParams>(13, 14);
}

TEST(TorqueRateSaturation, HybridForceImpedanceFirstTickAfterStep) {
  CheckFirstTickAfterStep<HybridForceImpedance, HybridForceImpedanceParams>(14, 15);
}

TEST(TorqueRateSaturation, HybridForceImpedanceFirstTickOfForceControl) {
  // Force control from rest in free space: f_cmd ≈ 18 N along tool z is a
  // step too, and is clipped the same way.
  StepFixture f;
  f.reference.O_T_d = f.state.O_T_EE;  // no spring: only the force loop
  f.reference.force_control = true;
  f.reference.O_F_d.head<3>() = 15.0 * f.state.O_T_EE.linear().col(2);  // 15 N along tool z
  HybridForceImpedanceParams law_params;
  law_params.torque_rate_limit_n_m_per_s = 1e9;
  HybridForceImpedance law(law_params);
  HybridForceImpedance limited;
  law.Reset(f.state, f.model);
  limited.Reset(f.state, f.model);
  const Command raw = law.Update(f.state, f.model, f.reference, kDt);
  const Command cmd = limited.Update(f.state, f.model, f.reference, kDt);
  EXPECT_EQ(raw.telemetry[14], 0.0);
  EXPECT_GT(raw.tau_nm.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_EQ(cmd.telemetry[14], 1.0);
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(cmd.tau_nm(i), std::clamp(raw.tau_nm(i), -kDefaultDelta, kDefaultDelta), 1e-15)
        << "joint " << i;
  }
  EXPECT_NEAR(raw.telemetry[13], 15.0 + 0.2 * 15.0 + 5.0 * 15.0 * kDt, 1e-12);  // f_command_n
  EXPECT_EQ(cmd.telemetry[13], raw.telemetry[13]);  // the loop is unchanged by the stage
}

TEST(TorqueRateSaturation, EnergyAwareDefaultsUnderRandomInputs) {
  // The random sequence of EnergyAwareImpedance.RandomInputsKeepEveryInvariant
  // with the default rate: the command never changes by more than Δ a tick,
  // and the law's own quantities (λ, β, γ, tank) keep their bounds. (τᵀq̇ <= P̄
  // is a property of the law's torque and is not checked here: the clipped
  // command can exceed it on such jumps; see README.)
  std::mt19937_64 rng(test::TestSeed() + 7);
  EnergyAwareImpedance c;
  RobotState state;
  RobotModel model;
  Reference reference;
  Vector7 previous = Vector7::Zero();
  const std::uint64_t count = test::TestCount(5000);
  std::uint64_t clipped = 0;
  for (std::uint64_t i = 0; i < count; ++i) {
    model.mass = test::RandomMass(rng);
    model.O_J_EE = test::RandomJacobian(rng);
    reference.O_T_d = test::RandomPose(rng, 3.0, 1.0);
    state.O_T_EE = test::RandomPose(rng, 3.0, 1.0);
    for (int j = 0; j < 7; ++j) {
      state.dq(j) = test::Uniform(rng, -1.0, 1.0) * (i % 3 == 0 ? 0.01 : 1.0);
    }
    const Command cmd = c.Update(state, model, reference, kDt);
    ASSERT_TRUE(cmd.tau_nm.allFinite());
    for (int j = 0; j < 7; ++j) {
      ASSERT_LE(std::abs(cmd.tau_nm(j) - previous(j)), kDefaultDelta + 1e-12)
          << "step " << i << " joint " << j;
    }
    ASSERT_GE(cmd.telemetry[6], 0.0);   // λ
    ASSERT_LE(cmd.telemetry[6], 1.0);
    ASSERT_GE(cmd.telemetry[7], 1.0);   // β
    ASSERT_GE(cmd.telemetry[8], 0.0);   // γ
    ASSERT_LE(cmd.telemetry[8], 1.0);
    ASSERT_GE(cmd.telemetry[3], 0.5);   // E_tank
    ASSERT_LE(cmd.telemetry[3], 5.0);
    if (cmd.telemetry[13] == 1.0) ++clipped;
    previous = cmd.tau_nm;
  }
  EXPECT_GT(clipped, count / 2);  // the stage was exercised
}

// ---------------------------------------------------------------------------
// The parameter.

TEST(TorqueRateSaturation, ParameterDefaultAndRangeInEverySchema) {
  EXPECT_EQ(CartesianImpedanceParams().torque_rate_limit_n_m_per_s, 999.0);
  EXPECT_EQ(EnergyAwareImpedanceParams().torque_rate_limit_n_m_per_s, 999.0);
  EXPECT_EQ(HybridForceImpedanceParams().torque_rate_limit_n_m_per_s, 999.0);
  // The schema's default is the struct's.
  EXPECT_EQ(CartesianImpedanceParams::FromJson(nlohmann::json(), "t").torque_rate_limit_n_m_per_s,
            999.0);
  EXPECT_EQ(
      EnergyAwareImpedanceParams::FromJson(nlohmann::json(), "t").torque_rate_limit_n_m_per_s,
      999.0);
  EXPECT_EQ(
      HybridForceImpedanceParams::FromJson(nlohmann::json(), "t").torque_rate_limit_n_m_per_s,
      999.0);
  // Both ends of [1, 1e9] are accepted and reach the struct.
  const nlohmann::json top{{"torque_rate_limit_n_m_per_s", 1e9}};
  const nlohmann::json bottom{{"torque_rate_limit_n_m_per_s", 1}};
  EXPECT_EQ(CartesianImpedanceParams::FromJson(top, "t").torque_rate_limit_n_m_per_s, 1e9);
  EXPECT_EQ(EnergyAwareImpedanceParams::FromJson(bottom, "t").torque_rate_limit_n_m_per_s, 1.0);
  EXPECT_EQ(HybridForceImpedanceParams::FromJson(top, "t").torque_rate_limit_n_m_per_s, 1e9);
}

TEST(TorqueRateSaturation, ZeroRateIsRejectedWithItsRange) {
  const nlohmann::json zero{{"torque_rate_limit_n_m_per_s", 0}};
  const std::string expected =
      "case.json: /torque_rate_limit_n_m_per_s = 0: must be in [1, 1000000000] (N·m/s)";
  for (const std::string& name : BuiltinControllerNames()) {
    try {
      MakeController(name, zero, "case.json");
      ADD_FAILURE() << name << ": no throw";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), expected) << name;
    }
  }
  try {
    CartesianImpedanceParams::FromJson(zero, "case.json");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }
  // Above the range too.
  EXPECT_THROW(EnergyAwareImpedanceParams::FromJson(
                   nlohmann::json{{"torque_rate_limit_n_m_per_s", 2e9}}, "case.json"),
               InputError);
}

TEST(TorqueRateSaturation, JsonRateReachesEveryController) {
  // Through the registry: 1e9 leaves the first tick of the step unclipped,
  // the default clips it.
  StepFixture f;
  for (const std::string& name : BuiltinControllerNames()) {
    const auto law = MakeController(name, nlohmann::json{{"torque_rate_limit_n_m_per_s", 1e9}},
                                    "t");
    const auto limited = MakeController(name, nlohmann::json(), "t");
    law->Reset(f.state, f.model);
    limited->Reset(f.state, f.model);
    const Command raw = law->Update(f.state, f.model, f.reference, kDt);
    const Command cmd = limited->Update(f.state, f.model, f.reference, kDt);
    EXPECT_EQ(raw.telemetry.back(), 0.0) << name;
    EXPECT_EQ(cmd.telemetry.back(), 1.0) << name;
    EXPECT_GT(raw.tau_nm.cwiseAbs().maxCoeff(), 1.0) << name;
    EXPECT_LE(cmd.tau_nm.cwiseAbs().maxCoeff(), kDefaultDelta + 1e-15) << name;
  }
}

}  // namespace
}  // namespace faultbench
