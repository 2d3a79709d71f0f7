// Each injector against a real UnscrewingCell in a real World: what Fire
// does to the cell, when the trigger fires (never before its condition,
// exactly once), and when the slip force is released.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "faultbench/faults/bit_slip.h"
#include "faultbench/faults/broken_shaft.h"
#include "faultbench/faults/builtin_faults.h"
#include "faultbench/faults/human_push.h"
#include "faultbench/faults/stripped_head.h"
#include "faultbench/sim/work_cell.h"
#include "faultbench/sim/world.h"
#include "faultbench/task/unscrew_task.h"

namespace faultbench {
namespace {

using nlohmann::json;

WorldConfig CellWorldConfig(const CellParams& p) {
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.boxes = {Workbench()};
  const double plate_top_z_m = kWorkbenchTopZ_m + p.plate_size_m.z();
  config.q_initial = StartJointPositions(
      LoadRobotDescription(config.urdf_path, config.base_link), config.tcp_frame,
      BitDownPose(p.screw_x_m, p.screw_y_m, plate_top_z_m + p.head_height_m));
  return config;
}

// The Panda with the bit seated in the screw head, the cell and the task.
class FaultCellTest : public ::testing::Test {
 protected:
  FaultCellTest()
      : world_(CellWorldConfig(CellParams{})),
        cell_(world_, CellParams{}),
        task_(cell_, TaskParams{}, cell_.SeatedTcpPose(), world_.config().control_dt_s) {}

  std::unique_ptr<FaultInjector> Make(const std::string& type, const Trigger& trigger,
                                      const json& params = json::object()) {
    FaultSpec spec;
    spec.type = type;
    spec.trigger = trigger;
    spec.params = params;
    spec.pointer = "/faults/0";
    return BuiltinFaults().Create(spec, "test.json: /faults/0");
  }

  // One fault tick at time t with the robot state `state` (time_s set to t).
  void TickAt(FaultInjector& fault, double t_s, RobotState state) {
    state.time_s = t_s;
    FaultContext ctx{cell_, task_, state, t_s, task_.phase_start_s()};
    fault.Tick(ctx);
  }
  void TickAt(FaultInjector& fault, double t_s) { TickAt(fault, t_s, world_.state()); }

  // The state with the bit tip moved sideways by (dx, dy), m.
  RobotState TipShifted(double dx_m, double dy_m) const {
    RobotState state = world_.state();
    state.O_T_EE.translation() += Eigen::Vector3d(dx_m, dy_m, 0.0);
    return state;
  }

  static Trigger AtTime(double t_s) {
    Trigger t;
    t.kind = Trigger::Kind::kTime;
    t.time_s = t_s;
    return t;
  }

  World world_;
  UnscrewingCell cell_;
  UnscrewTask task_;
};

TEST_F(FaultCellTest, StartsSeatedOnTheHead) {
  const Eigen::Vector3d tip = world_.state().O_T_EE.translation();
  EXPECT_NEAR((tip - cell_.SeatedTcpPose().translation()).norm(), 0.0, 1e-9);
  EXPECT_TRUE(cell_.InRecess(tip));
}

TEST_F(FaultCellTest, FaultInjectorBrokenShaftShortensByExactlyTheDeficit) {
  auto fault = Make("broken_shaft", AtTime(0.0), {{"length_deficit_mm", 7.5}});
  EXPECT_EQ(fault->type(), "broken_shaft");
  EXPECT_EQ(cell_.screw().actual_length_m, 0.025);
  TickAt(*fault, 0.0);
  EXPECT_EQ(cell_.screw().actual_length_m, cell_.params().planned_length_m - 7.5e-3);
  EXPECT_NEAR(cell_.screw().actual_length_m, 0.0175, 1e-15);
}

TEST_F(FaultCellTest, FaultInjectorBrokenShaftDefaultDeficitIsThePapers10mm) {
  auto fault = Make("broken_shaft", AtTime(0.0));
  TickAt(*fault, 0.0);
  EXPECT_NEAR(cell_.screw().actual_length_m, 0.015, 1e-15);
}

TEST_F(FaultCellTest, TriggerTimeFiresAtItsTimeAndExactlyOnce) {
  auto fault = Make("broken_shaft", AtTime(1.0));
  TickAt(*fault, 0.0);
  TickAt(*fault, 0.999);
  EXPECT_FALSE(fault->fired_at_s().has_value());
  EXPECT_EQ(cell_.screw().actual_length_m, 0.025);
  TickAt(*fault, 1.0);
  ASSERT_TRUE(fault->fired_at_s().has_value());
  EXPECT_EQ(*fault->fired_at_s(), 1.0);
  EXPECT_NEAR(cell_.screw().actual_length_m, 0.015, 1e-15);
  // Fire is not repeated: a length restored after firing stays restored.
  cell_.SetActualLength(0.025);
  TickAt(*fault, 1.001);
  TickAt(*fault, 5.0);
  EXPECT_EQ(cell_.screw().actual_length_m, 0.025);
  EXPECT_EQ(*fault->fired_at_s(), 1.0);
}

TEST_F(FaultCellTest, TriggerPhaseWaitsForThePhaseAndItsDelay) {
  Trigger trigger;
  trigger.kind = Trigger::Kind::kPhase;
  trigger.phase = TaskPhase::kEngage;
  trigger.delay_s = 1.0;
  auto fault = Make("broken_shaft", trigger);
  TickAt(*fault, 0.4);  // still holding: wrong phase
  EXPECT_FALSE(fault->fired_at_s());
  RobotState state = world_.state();
  state.time_s = 0.5;  // settle_s: the task enters 'engage'
  task_.Next(state, world_.model());
  ASSERT_EQ(task_.phase(), TaskPhase::kEngage);
  ASSERT_EQ(task_.phase_start_s(), 0.5);
  TickAt(*fault, 0.5);
  TickAt(*fault, 1.49);
  EXPECT_FALSE(fault->fired_at_s());
  EXPECT_EQ(cell_.screw().actual_length_m, 0.025);
  TickAt(*fault, 1.5);
  ASSERT_TRUE(fault->fired_at_s());
  EXPECT_EQ(*fault->fired_at_s(), 1.5);
  EXPECT_NEAR(cell_.screw().actual_length_m, 0.015, 1e-15);
}

TEST_F(FaultCellTest, FaultInjectorStrippedHeadStripsDisengagesAndPushes) {
  auto fault = Make("stripped_head", AtTime(0.2), {{"cam_out_force_n", 12}, {"direction_deg", 30}});
  TickAt(*fault, 0.1);
  EXPECT_TRUE(cell_.screw().head_sound);
  EXPECT_TRUE(cell_.recess_engaged());
  EXPECT_EQ(cell_.slip_force(), Eigen::Vector3d::Zero());
  TickAt(*fault, 0.2);
  EXPECT_FALSE(cell_.screw().head_sound);
  EXPECT_FALSE(cell_.recess_engaged());
  const double a = 30.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR((cell_.slip_force() - 12.0 * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0)).norm(),
              0.0, 1e-12);
  EXPECT_NEAR(cell_.slip_force().norm(), 12.0, 1e-12);
}

TEST_F(FaultCellTest, FaultInjectorStrippedHeadDefaultsPushTenNewtonsAlongX) {
  auto fault = Make("stripped_head", AtTime(0.0));
  TickAt(*fault, 0.0);
  EXPECT_NEAR((cell_.slip_force() - Eigen::Vector3d(10.0, 0.0, 0.0)).norm(), 0.0, 1e-12);
}

TEST_F(FaultCellTest, FaultInjectorBitSlipKeepsTheHeadAndPushes) {
  auto fault = Make("bit_slip", AtTime(0.0), {{"force_n", 20}, {"direction_deg", -90}});
  TickAt(*fault, 0.0);
  EXPECT_TRUE(cell_.screw().head_sound);
  EXPECT_FALSE(cell_.recess_engaged());
  EXPECT_NEAR((cell_.slip_force() - Eigen::Vector3d(0.0, -20.0, 0.0)).norm(), 0.0, 1e-12);
}

TEST_F(FaultCellTest, FaultInjectorSlipForceClearsWhenTheTipLeavesTheHead) {
  for (const char* type : {"stripped_head", "bit_slip"}) {
    SCOPED_TRACE(type);
    cell_.SetSlipForce(Eigen::Vector3d::Zero());
    auto fault = Make(type, AtTime(0.0), {{"direction_deg", 90}});
    auto& slip = dynamic_cast<LateralSlipFault&>(*fault);
    TickAt(*fault, 0.0);
    ASSERT_GT(cell_.slip_force().norm(), 0.0);
    // 4 mm off the axis: still on the 4.75 mm head.
    TickAt(*fault, 0.1, TipShifted(0.0, 0.004));
    EXPECT_GT(cell_.slip_force().norm(), 0.0);
    EXPECT_FALSE(slip.cleared_at_s());
    // 5 mm off (3 mm along x, 4 mm along y): past the head's rim.
    TickAt(*fault, 0.2, TipShifted(0.003, 0.004));
    EXPECT_EQ(cell_.slip_force(), Eigen::Vector3d::Zero());
    ASSERT_TRUE(slip.cleared_at_s());
    EXPECT_EQ(*slip.cleared_at_s(), 0.2);
    // Once cleared it stays cleared, also when the tip comes back.
    TickAt(*fault, 0.3);
    EXPECT_EQ(cell_.slip_force(), Eigen::Vector3d::Zero());
  }
}

TEST_F(FaultCellTest, FaultInjectorSlipForceClearsAfterMaxPush) {
  auto fault = Make("bit_slip", AtTime(1.0), {{"max_push_s", 0.25}});
  TickAt(*fault, 1.0);
  TickAt(*fault, 1.249);
  EXPECT_NEAR(cell_.slip_force().norm(), 15.0, 1e-12);
  TickAt(*fault, 1.25);
  EXPECT_EQ(cell_.slip_force(), Eigen::Vector3d::Zero());
}

TEST_F(FaultCellTest, FaultInjectorHumanPushStartsTheHand) {
  auto fault = Make("human_push", AtTime(0.5), {{"direction", {0, 3, 4}}, {"force_limit_n", 80}});
  const auto& push = dynamic_cast<HumanPush&>(*fault).push();
  EXPECT_NEAR((push.direction - Eigen::Vector3d(0.0, 0.6, 0.8)).norm(), 0.0, 1e-15);
  EXPECT_EQ(push.force_limit_n, 80.0);
  EXPECT_EQ(push.speed_m_per_s, 0.2);
  EXPECT_EQ(push.max_displacement_m, 0.34);
  EXPECT_EQ(push.hold_s, 0.5);
  EXPECT_EQ(push.release_speed_m_per_s, 1.0);
  TickAt(*fault, 0.4);
  EXPECT_FALSE(cell_.hand_active());
  EXPECT_EQ(cell_.hand_phase(), HandPhase::kIdle);
  TickAt(*fault, 0.5);
  EXPECT_TRUE(cell_.hand_active());
  EXPECT_EQ(cell_.hand_phase(), HandPhase::kPushing);
}

TEST_F(FaultCellTest, FaultInjectorHumanPushDefaults) {
  auto fault = Make("human_push", AtTime(0.0));
  const auto& push = dynamic_cast<HumanPush&>(*fault).push();
  EXPECT_NEAR((push.direction - Eigen::Vector3d(0.0, 0.6, 0.8)).norm(), 0.0, 1e-15);
  EXPECT_EQ(push.force_limit_n, 60.0);
}

// A Cartesian PD written for this test (not a controller under test) that
// follows the task's reference, so the task engages and the screw rises.
Vector7 TestPd(const RobotState& state, const RobotModel& model, const Reference& ref) {
  constexpr double kTranslational = 3000.0, kRotational = 60.0;
  constexpr double kTransDamping = 120.0, kRotDamping = 3.0, kJointDamping = 1.0;
  const Vector6 twist = model.O_J_EE * state.dq;
  const Eigen::AngleAxisd rot(ref.O_T_d.linear() * state.O_T_EE.linear().transpose());
  Vector6 wrench;
  wrench.head<3>() = kTranslational * (ref.O_T_d.translation() - state.O_T_EE.translation()) -
                     kTransDamping * twist.head<3>();
  wrench.tail<3>() = kRotational * rot.angle() * rot.axis() - kRotDamping * twist.tail<3>();
  return model.O_J_EE.transpose() * wrench - kJointDamping * state.dq;
}

TEST_F(FaultCellTest, TriggerScrewRiseFiresWhenTheScrewHasRisen) {
  Trigger trigger;
  trigger.kind = Trigger::Kind::kScrewRise;
  trigger.rise_m = 0.001;
  auto fault = Make("broken_shaft", trigger);
  const double dt_s = world_.config().control_dt_s;
  int ticks_after_fire = 0;
  for (int tick = 0; tick < 10000 && ticks_after_fire < 100; ++tick) {
    const RobotState state = world_.state();
    const Reference ref = task_.Next(state, world_.model());
    const double rise_m = cell_.screw().rise_m;
    // The runner's order (CellHooks::BeforeStep in bench/run/src/runner.cpp):
    // the drill is switched as the reference asks, then the faults tick.
    cell_.SetDrillOn(ref.drill_on);
    FaultContext ctx{cell_, task_, state, state.time_s, task_.phase_start_s()};
    fault->Tick(ctx);
    if (rise_m < trigger.rise_m) {
      ASSERT_FALSE(fault->fired_at_s()) << "fired at rise " << rise_m;
      ASSERT_EQ(cell_.screw().actual_length_m, 0.025);
    } else {
      ASSERT_TRUE(fault->fired_at_s()) << "not fired at rise " << rise_m;
      ++ticks_after_fire;
    }
    world_.Step(TestPd(state, world_.model(), ref));
    cell_.Update(dt_s);
  }
  ASSERT_TRUE(fault->fired_at_s()) << "screw rose only " << cell_.screw().rise_m << " m";
  EXPECT_EQ(task_.phase(), TaskPhase::kUnscrew);
  EXPECT_NEAR(cell_.screw().actual_length_m, 0.015, 1e-15);
  // Fired on the first tick at which the rise had reached 1 mm: 1 mm at the
  // spindle's 1.6 mm/s after the drill started, within a tick.
  const double unscrew_start_s = task_.events().unscrew_start_s.value();
  EXPECT_NEAR(*fault->fired_at_s() - unscrew_start_s, 0.001 / 0.0016, 2.5e-3);
}

}  // namespace
}  // namespace faultbench
