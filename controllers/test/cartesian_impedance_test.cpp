#include "faultbench/controllers/cartesian_impedance.h"

#include <limits>

#include <gtest/gtest.h>

#include "faultbench/controllers/controller_fault.h"
#include "faultbench/controllers/energy_aware_impedance.h"
#include "test_fixtures.h"

namespace faultbench {
namespace {

TEST(CartesianImpedance, TelemetryNames) {
  EXPECT_EQ(CartesianImpedance().TelemetryNames(),
            (std::vector<std::string>{"u_spring_j", "t_kinetic_j", "e_total_j",
                                      "torque_rate_saturated"}));
}

TEST(CartesianImpedance, TorqueIsJacobianTransposeTimesWrenchMinusDamping) {
  // Hand-built J: τ_i = Σ_r J(r, i) w_r − 5 q̇_i, with w from a 2 cm offset
  // along base y and 0.05 rad about base x (small: w ≈ −K Δx).
  std::mt19937_64 rng(test::TestSeed());
  RobotModel model;
  model.O_J_EE = test::RandomJacobian(rng);
  model.mass = test::RandomMass(rng);
  RobotState state;
  Reference reference;
  reference.O_T_d = test::RandomPose(rng, 1.0, 0.5);
  state.O_T_EE = test::Translated(reference.O_T_d, {0.0, 0.02, 0.0});
  model.O_T_EE = state.O_T_EE;
  for (int i = 0; i < 7; ++i) state.dq(i) = 0.1 * (i + 1);

  // The law itself: the last stage (torque-rate saturation) made inactive.
  CartesianImpedanceParams params;
  params.torque_rate_limit_n_m_per_s = 1e9;
  CartesianImpedance c(params);
  const Command cmd = c.Update(state, model, reference, 0.001);
  EXPECT_EQ(cmd.telemetry[3], 0.0);  // torque_rate_saturated
  const SpringEvaluation spring =
      SpatialSpring(900.0 * Eigen::Matrix3d::Identity(), 40.0 * Eigen::Matrix3d::Identity(),
                    Eigen::Matrix3d::Zero())
          .Evaluate(state.O_T_EE, reference.O_T_d);
  // Pure translation: w = [−900·Δp; 0] exactly.
  EXPECT_NEAR(spring.O_w_K(1), -18.0, 1e-12);
  for (int i = 0; i < 7; ++i) {
    double expected = 0.0;
    for (int r = 0; r < 6; ++r) expected += model.O_J_EE(r, i) * spring.O_w_K(r);
    expected -= 5.0 * state.dq(i);
    EXPECT_NEAR(cmd.tau_nm(i), expected, 1e-12) << "joint " << i;
  }
  EXPECT_NEAR(cmd.telemetry[0], 0.5 * 900.0 * 0.02 * 0.02, 1e-12);
  const double T = 0.5 * state.dq.dot(model.mass * state.dq);
  EXPECT_NEAR(cmd.telemetry[1], T, 1e-12);
  EXPECT_NEAR(cmd.telemetry[2], T + 0.5 * 900.0 * 0.02 * 0.02, 1e-12);
}

TEST(CartesianImpedance, EqualsEnergyAwareWhenNoLimitIsActive) {
  // Same spring and damping: with λ = β = γ = 1 the torques are identical.
  test::LinearArm arm;
  std::mt19937_64 rng(test::TestSeed() + 1);
  arm.mass = test::RandomMass(rng);
  arm.jacobian = test::RandomJacobian(rng);
  Reference reference;
  reference.O_T_d = test::Translated(arm.O_T_EE0, {0.005, 0.0, -0.003});
  CartesianImpedance standard;
  EnergyAwareImpedance aware;
  RobotState state = arm.State();
  state.dq(0) = 1e-4;  // slow: P_task tiny
  const Command a = standard.Update(state, arm.Model(), reference, 0.001);
  const Command b = aware.Update(state, arm.Model(), reference, 0.001);
  ASSERT_EQ(b.telemetry[6], 1.0);
  ASSERT_EQ(b.telemetry[7], 1.0);
  ASSERT_EQ(b.telemetry[8], 1.0);
  EXPECT_LT((a.tau_nm - b.tau_nm).norm(), 1e-12);
}

TEST(CartesianImpedance, NonFiniteInputThrows) {
  RobotState state;
  RobotModel model;
  Reference reference;
  model.O_J_EE(3, 4) = std::numeric_limits<double>::infinity();
  CartesianImpedance c;
  EXPECT_THROW(c.Update(state, model, reference, 0.001), ControllerFault);
}

}  // namespace
}  // namespace faultbench
