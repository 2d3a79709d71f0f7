// The closed loop's outcomes: completion, the torque and torque-rate
// reflex, and every controller failure mode ending the run with `error`
// while keeping the trace so far.
#include "faultbench/sim/run_loop.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "faultbench/sim/work_cell.h"

namespace faultbench {
namespace {

// A scripted controller: returns `torque(t)` and optionally misbehaves.
class ScriptedController final : public Controller {
 public:
  std::function<Vector7(double)> torque = [](double) { return Vector7::Zero(); };
  double throw_at_s = -1.0;
  bool short_telemetry = false;
  bool reads_coriolis = true;
  // Adds model.coriolis to the torque (scaled down to stay under the limits).
  bool uses_coriolis = false;
  std::string Name() const override { return "scripted"; }
  bool ReadsCoriolis() const override { return reads_coriolis; }
  std::vector<std::string> TelemetryNames() const override { return {"x"}; }
  void Reset(const RobotState&, const RobotModel&) override {}
  Command Update(const RobotState& s, const RobotModel& m, const Reference&, double) override {
    if (throw_at_s >= 0.0 && s.time_s >= throw_at_s) throw std::runtime_error("boom");
    Command c;
    c.tau_nm = torque(s.time_s);
    if (uses_coriolis) c.tau_nm += 1e-3 * m.coriolis;
    if (!short_telemetry) c.telemetry = {s.time_s};
    return c;
  }
};

class HoldTask final : public ReferenceSource {
 public:
  Reference Next(const RobotState& s, const RobotModel&) override {
    Reference r;
    r.O_T_d = s.O_T_EE;
    return r;
  }
};

WorldConfig ReadyWorld() {
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.q_initial = ReadyPose();
  return config;
}

TEST(RunLoop, CompletesAndRecordsEveryTick) {
  World world(ReadyWorld());
  ScriptedController controller;
  HoldTask task;
  const RunOutcome out = RunClosedLoop(world, controller, task, 0.5);
  EXPECT_EQ(out.status, RunOutcome::Status::kCompleted);
  EXPECT_EQ(out.trace.num_rows(), 500u);
  EXPECT_DOUBLE_EQ(out.simulated_s, 0.5);
  EXPECT_DOUBLE_EQ(out.trace.at(499, out.trace.ColumnIndex("ctl_x")), 0.499);
}

// A controller that declares it does not read C·q̇ gets NaN there: reading
// it anyway poisons its torque and ends the run with an error at the first
// tick, never a run on a zero or stale value. Declared (the default), the
// same law runs to the end.
TEST(RunLoop, ACoriolisReadDeclaredAwayEndsTheRunWithAnError) {
  for (const bool declared : {true, false}) {
    World world(ReadyWorld());
    ScriptedController controller;
    controller.uses_coriolis = true;
    controller.reads_coriolis = declared;
    HoldTask task;
    const RunOutcome out = RunClosedLoop(world, controller, task, 0.2);
    EXPECT_EQ(world.model_coriolis(), declared);
    if (declared) {
      EXPECT_EQ(out.status, RunOutcome::Status::kCompleted) << out.message;
      EXPECT_TRUE(world.model().coriolis.allFinite());
    } else {
      EXPECT_EQ(out.status, RunOutcome::Status::kError);
      EXPECT_NE(out.message.find("non-finite"), std::string::npos) << out.message;
      EXPECT_EQ(out.trace.num_rows(), 0u) << out.message;
      EXPECT_TRUE(world.model().coriolis.array().isNaN().all());
    }
  }
}

TEST(RunLoop, TorqueAboveTheEffortLimitStopsTheRunWithTheJointAndValue) {
  World world(ReadyWorld());
  ScriptedController controller;
  // Joint 5 (12 N·m limit): ramp at 500 N·m/s (under the rate limit) until
  // the total torque exceeds 12 N·m.
  controller.torque = [](double t) {
    Vector7 tau = Vector7::Zero();
    tau(4) = 500.0 * t;
    return tau;
  };
  HoldTask task;
  const RunOutcome out = RunClosedLoop(world, controller, task, 1.0);
  ASSERT_EQ(out.status, RunOutcome::Status::kReflexStop) << out.message;
  ASSERT_TRUE(out.violation.has_value());
  EXPECT_EQ(out.violation->kind, LimitViolation::Kind::kTorque);
  EXPECT_EQ(out.violation->joint, 4);
  EXPECT_DOUBLE_EQ(out.violation->limit, 12.0);
  EXPECT_GT(std::abs(out.violation->value), 12.0);
  // Gravity on joint 5 is small; the stop comes near 12/500 = 24 ms.
  EXPECT_NEAR(out.violation->time_s, 0.024, 0.004);
  EXPECT_NE(out.message.find("joint 5"), std::string::npos) << out.message;
  // The trace holds the ticks before the stop, and nothing past it.
  EXPECT_EQ(out.trace.num_rows(), static_cast<size_t>(std::llround(out.violation->time_s / 1e-3)));
}

TEST(RunLoop, TorqueRateAboveTheLimitStopsTheRun) {
  World world(ReadyWorld());
  ScriptedController controller;
  // A 2 N·m step on joint 1 in one tick: 2000 N·m/s > 1000 N·m/s.
  controller.torque = [](double t) {
    Vector7 tau = Vector7::Zero();
    if (t >= 0.1) tau(0) = 2.0;
    return tau;
  };
  HoldTask task;
  const RunOutcome out = RunClosedLoop(world, controller, task, 1.0);
  ASSERT_EQ(out.status, RunOutcome::Status::kReflexStop) << out.message;
  EXPECT_EQ(out.violation->kind, LimitViolation::Kind::kTorqueRate);
  EXPECT_EQ(out.violation->joint, 0);
  EXPECT_NEAR(out.violation->value, 2000.0, 1e-9);
  EXPECT_NEAR(out.violation->time_s, 0.1, 1e-9);
}

TEST(RunLoop, RateJustBelowTheLimitPasses) {
  World world(ReadyWorld());
  ScriptedController controller;
  controller.torque = [](double t) {  // 0.999 N·m per tick = 999 N·m/s
    Vector7 tau = Vector7::Zero();
    tau(0) = std::min(0.999 * std::floor(t / 1e-3 + 0.5), 5.0);
    return tau;
  };
  HoldTask task;
  EXPECT_EQ(RunClosedLoop(world, controller, task, 0.02).status, RunOutcome::Status::kCompleted);
}

TEST(RunLoop, NonFiniteTorqueEndsTheRunWithErrorAndKeepsTheTrace) {
  World world(ReadyWorld());
  ScriptedController controller;
  controller.torque = [](double t) {
    Vector7 tau = Vector7::Zero();
    if (t >= 0.05) tau(2) = std::numeric_limits<double>::quiet_NaN();
    return tau;
  };
  HoldTask task;
  const RunOutcome out = RunClosedLoop(world, controller, task, 1.0);
  EXPECT_EQ(out.status, RunOutcome::Status::kError);
  EXPECT_NE(out.message.find("non-finite torque"), std::string::npos) << out.message;
  EXPECT_NE(out.message.find("joint 3"), std::string::npos) << out.message;
  EXPECT_EQ(out.trace.num_rows(), 50u);
}

TEST(RunLoop, ControllerExceptionEndsTheRunWithError) {
  World world(ReadyWorld());
  ScriptedController controller;
  controller.throw_at_s = 0.01;
  HoldTask task;
  const RunOutcome out = RunClosedLoop(world, controller, task, 1.0);
  EXPECT_EQ(out.status, RunOutcome::Status::kError);
  EXPECT_NE(out.message.find("threw at t = 0.01 s: boom"), std::string::npos) << out.message;
  EXPECT_EQ(out.trace.num_rows(), 10u);
}

TEST(RunLoop, TelemetryOfTheWrongLengthIsAnError) {
  World world(ReadyWorld());
  ScriptedController controller;
  controller.short_telemetry = true;
  HoldTask task;
  const RunOutcome out = RunClosedLoop(world, controller, task, 1.0);
  EXPECT_EQ(out.status, RunOutcome::Status::kError);
  EXPECT_NE(out.message.find("0 telemetry values"), std::string::npos) << out.message;
}

}  // namespace
}  // namespace faultbench
