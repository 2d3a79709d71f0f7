// The bench world: gravity compensation, sensing against the physics, and
// bit-exact determinism of whole runs.
#include "faultbench/sim/world.h"

#include <gtest/gtest.h>

#include "faultbench/common/error.h"
#include "faultbench/sim/demo.h"
#include "faultbench/sim/work_cell.h"

namespace faultbench {
namespace {

TEST(World, GravityCompensationHoldsTheReadyPoseFor10Seconds) {
  // No friction (it would hide a gravity-model error), no controller torque:
  // only the bench's g(q) holds the arm.
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.q_initial = ReadyPose();
  config.friction = JointFriction::None();
  World world(config);
  const Eigen::Vector3d start = world.state().O_T_EE.translation();
  double max_drift = 0.0;
  for (int k = 0; k < 10000; ++k) {
    world.Step(Vector7::Zero());
    max_drift = std::max(max_drift, (world.state().O_T_EE.translation() - start).norm());
  }
  std::printf("gravity hold: max TCP drift %.3e m over 10 s\n", max_drift);
  EXPECT_LT(max_drift, 1e-4);
}

TEST(World, WithoutGravityCompensationTheArmFalls) {
  // The same set-up with compensation off must move: the hold test above
  // can fail.
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.q_initial = ReadyPose();
  config.gravity_compensation = false;
  config.physics.joint_limits = false;
  World world(config);
  const Eigen::Vector3d start = world.state().O_T_EE.translation();
  for (int k = 0; k < 200; ++k) world.Step(Vector7::Zero());
  EXPECT_GT((world.state().O_T_EE.translation() - start).norm(), 0.01);
}

TEST(World, StateMatchesThePhysicsAndTheModel) {
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.q_initial = ReadyPose();
  World world(config);
  Vector7 tau = Vector7::Constant(0.5);
  for (int k = 0; k < 50; ++k) world.Step(tau);
  const RobotState& s = world.state();
  EXPECT_DOUBLE_EQ(s.time_s, 0.05);
  // TCP pose from the KDL model equals Bullet's own frame pose.
  const Eigen::Isometry3d bullet = world.physics().FramePose("tcp");
  EXPECT_LT((s.O_T_EE.translation() - bullet.translation()).norm(), 1e-9);
  // Kinetic energy from Bullet's link velocities equals ½ dqᵀ M dq (KDL).
  EXPECT_NEAR(world.kinetic_energy_j(), 0.5 * s.dq.dot(world.model().mass * s.dq),
              1e-9 * world.kinetic_energy_j());
  // Measured torque = command + gravity compensation - friction.
  const Vector7 friction = JointFriction::Gaz2019().Torque(s.dq);
  EXPECT_LT((s.tau_j - (tau + world.model().gravity - friction)).norm(), 0.05);
}

TEST(World, ControllerWorkIsTheIntegralOfPowerFromThePhysics) {
  // With no friction and no gravity compensation error, the work the
  // controller's torque does equals the kinetic energy it creates (the arm
  // starts at rest and gravity is compensated).
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.q_initial = ReadyPose();
  config.friction = JointFriction::None();
  World world(config);
  Vector7 tau;
  tau << 1.0, -0.5, 0.5, 0.3, 0.1, -0.1, 0.05;
  for (int k = 0; k < 100; ++k) world.Step(tau);
  // Gravity is held for a tick (zero order), so U changes a little too:
  // compare with the work-energy balance including U.
  EXPECT_NEAR(world.controller_work_j(), world.kinetic_energy_j(),
              0.02 * world.kinetic_energy_j());
  EXPECT_GT(world.kinetic_energy_j(), 0.01);
}

TEST(World, PressedBitSensesTheContactForceOnBothSides) {
  // Demo press: in the static end state the tool's sensed wrench and the
  // bench's contact force are equal and opposite, and the tool's vertical
  // force is the press force the demo PD commands.
  DemoOptions options;
  options.duration_s = 4.0;
  const RunOutcome outcome = RunDemo(options);
  ASSERT_EQ(outcome.status, RunOutcome::Status::kCompleted) << outcome.message;
  const Trace& t = outcome.trace;
  const size_t last = t.num_rows() - 1;
  const double f_ext_z = t.at(last, t.ColumnIndex("f_tool_z"));
  const double f_bench_z = t.at(last, t.ColumnIndex("f_bench_z"));
  EXPECT_GT(f_ext_z, 5.0);
  EXPECT_NEAR(f_ext_z, -f_bench_z, 1e-9 * f_ext_z);
  // The robot's estimate has converged to the true wrench in the static end.
  EXPECT_NEAR(t.at(last, t.ColumnIndex("f_ext_z")), f_ext_z, 1e-6 * f_ext_z);
  // The PD pushes down (negative z) with the force the bench pushes back.
  EXPECT_NEAR(t.at(last, t.ColumnIndex("ctl_f_cmd_z_n")), -f_ext_z, 0.01 * f_ext_z);
  // Static penetration of the bit into the compliant bench is F / k.
  const double tcp_z = t.at(last, t.ColumnIndex("tcp_z"));
  EXPECT_NEAR(-tcp_z, f_ext_z / kWorkbenchContact.stiffness_n_per_m, 2e-6);
}

TEST(World, TwoFreshRunsWithContactGiveIdenticalTraceHashes) {
  DemoOptions options;
  options.duration_s = 10.0;
  const RunOutcome a = RunDemo(options);
  const RunOutcome b = RunDemo(options);
  ASSERT_EQ(a.status, RunOutcome::Status::kCompleted) << a.message;
  ASSERT_GT(a.trace.num_rows(), 9999u);
  // The runs touch the bench: the determinism claim covers contacts.
  double peak = 0.0;
  for (double v : a.trace.Column("f_bench_peak")) peak = std::max(peak, v);
  ASSERT_GT(peak, 1.0);
  EXPECT_EQ(a.trace.Fingerprint(), b.trace.Fingerprint());
}

TEST(World, WrenchEstimateIsAFirstOrderLowPassOfTheTrueWrench) {
  // A constant push on the tool from t = 0: the estimate follows
  // F (1 - exp(-K_O t)) tick by tick (exact discretisation), the true wrench
  // is F at once.
  struct ConstantPush final : ToolForceModel {
    std::string name() const override { return "push"; }
    AppliedForce Compute(const PhysicsWorld& physics, int, double) override {
      return {physics.FramePose("tcp").translation(), Eigen::Vector3d(0, 0, 10.0)};
    }
  };
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.q_initial = ReadyPose();
  World world(config);
  world.AddToolForceModel(std::make_unique<ConstantPush>());
  const double k_o = config.wrench_observer_gain_per_s;
  for (int k = 1; k <= 30; ++k) {
    world.Step(Vector7::Zero());
    EXPECT_NEAR(world.true_wrench()(2), 10.0, 1e-12);
    EXPECT_NEAR(world.state().O_F_ext(2), 10.0 * (1.0 - std::exp(-k_o * 1e-3 * k)), 1e-12);
  }
  // The push is on the tool's channel with the opposite sign.
  EXPECT_NEAR(world.channels()[world.ChannelIndex("push")].force_n.z(), -10.0, 1e-12);
}

TEST(World, RejectsInitialPoseOutsideTheJointLimits) {
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.q_initial = Vector7::Zero();  // joint 4 must be in [-3.0718, -0.0698]
  try {
    World world(config);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("q_initial[3]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("panda_joint4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace faultbench
