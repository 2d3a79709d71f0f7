// The signal-path faults (sensor and timing) in a real unscrewing cell in a
// real World, through the runner (RunCase) with a built-in controller:
// latency against the fault-free trace shifted by k ticks and against the
// FIFO in the trace's own columns; missed ticks hold the previous command;
// the communication reflex fires at exactly N consecutive missed ticks and
// not at N − 1; jitter never reorders; the sensed wrench is the true
// estimate plus the bias exactly, constant over a freeze; seeded faults are
// bit-identical for one seed and differ for another.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "faultbench/controllers/controller_registry.h"
#include "faultbench/faults/builtin_faults.h"
#include "faultbench/faults/case_file.h"
#include "faultbench/model/kdl_model.h"
#include "faultbench/model/robot_description.h"
#include "faultbench/report/plot_file.h"
#include "faultbench/run/runner.h"
#include "faultbench/task/signal_fault.h"

namespace faultbench {
namespace {

using nlohmann::json;

// A controller whose torque depends on time only (an open-loop sine on
// every joint, zero at t = 0): with it a latency of k ticks is an exact time
// shift of the run, whatever the state does.
class OpenLoopSine final : public Controller {
 public:
  std::string Name() const override { return "open_loop_sine"; }
  std::vector<std::string> TelemetryNames() const override { return {}; }
  void Reset(const RobotState&, const RobotModel&) override {}
  Command Update(const RobotState& state, const RobotModel&, const Reference&, double) override {
    Command c;
    for (int j = 0; j < kNumJoints; ++j) {
      c.tau_nm(j) = (j < 4 ? 2.0 : 0.5) * std::sin(2.0 * std::acos(-1.0) * state.time_s / 0.2);
    }
    return c;
  }
};

// Records in its telemetry what it received (the sensed state and the model
// it was given), and commands nothing (the arm rests, gravity-compensated).
class Recorder final : public Controller {
 public:
  std::string Name() const override { return "recorder"; }
  std::vector<std::string> TelemetryNames() const override {
    return {"fz", "q1", "dq7", "tcp_x", "tcp_z", "j00", "j25", "g2", "m11"};
  }
  void Reset(const RobotState&, const RobotModel&) override {}
  Command Update(const RobotState& s, const RobotModel& m, const Reference&, double) override {
    Command c;
    c.telemetry = {s.O_F_ext(2),          s.q(0),        s.dq(6),       s.O_T_EE.translation().x(),
                   s.O_T_EE.translation().z(), m.O_J_EE(0, 0), m.O_J_EE(2, 5), m.gravity(1),
                   m.mass(1, 1)};
    return c;
  }
};

RunRecord RunText(const json& faults, double duration_s,
                  const std::string& controller = "cartesian_impedance",
                  const json& model = json::object()) {
  json doc = {{"name", "signal_test"},
              {"description", "signal fault test"},
              {"duration_s", duration_s},
              {"faults", faults}};
  if (!model.empty()) doc["model"] = model;
  RunSettings settings;
  const Scenario scenario =
      ParseScenario(doc.dump(), "signal_test.json", BuiltinFaults(), settings.cell, settings.task);
  ControllerEntry e;
  e.name = controller;
  if (controller != "open_loop_sine" && controller != "recorder") e.strategy = FindBuiltinController(controller)->strategy;
  return RunCase(
      scenario, e,
      [](const std::string& n, const json& p, const std::string& s) -> std::unique_ptr<Controller> {
        if (n == "open_loop_sine") return std::make_unique<OpenLoopSine>();
        if (n == "recorder") return std::make_unique<Recorder>();
        return MakeController(n, p, s);
      },
      BuiltinFaults(), settings);
}

double At(const RunRecord& r, size_t row, const std::string& column) {
  return r.outcome.trace.at(row, r.outcome.trace.ColumnIndex(column));
}

std::string J(int j, const char* prefix) { return prefix + std::to_string(j); }

TEST(SignalFaults, ACaseWithoutThemHasNoSignalColumns) {
  const RunRecord r = RunText(json::array(), 0.05);
  for (const char* c : {"f_ext_sensed_x", "q_sensed1", "tau_act1", "cmd_age_ticks"}) {
    EXPECT_FALSE(r.outcome.trace.HasColumn(c)) << c;
  }
}

TEST(SignalFaults, LatencyIsAFifoOfTheControllersCommands) {
  const int k = 3;
  const RunRecord lat =
      RunText({{{"type", "control_latency"}, {"trigger", {{"time_s", 0}}}, {"params", {{"ticks", k}}}}},
              1.0);
  ASSERT_EQ(lat.outcome.status, RunOutcome::Status::kCompleted) << lat.outcome.message;
  // The torque actuated at tick n is the command of tick n − k; the first
  // command is held until the first delayed one arrives (the fault fires at
  // tick 0 and acts from tick 1: tick 1's command arrives at tick 1 + k).
  for (size_t n = 0; n < lat.outcome.trace.num_rows(); ++n) {
    const size_t from = n >= static_cast<size_t>(k) ? n - k : 0;
    for (int j = 1; j <= kNumJoints; ++j) {
      ASSERT_EQ(At(lat, n, J(j, "tau_act")), At(lat, from, J(j, "tau_cmd"))) << n << " " << j;
    }
    if (n > static_cast<size_t>(k)) {
      ASSERT_EQ(At(lat, n, "cmd_age_ticks"), k) << n;
    }
  }
}

TEST(SignalFaults, LatencyShiftsTheFaultFreeTraceByKTicks) {
  // Open loop, the bit seated in the head (contact all along), inside the
  // task's settle hold (drill off): the only difference of the delayed run
  // is that its joints get the torque of tick n − k at tick n, and tick 0's
  // zero torque k + 1 times instead of once (the arm at rest under the
  // bench's gravity compensation).
  const int k = 5;
  const double duration = 0.45;
  const RunRecord ff = RunText(json::array(), duration, "open_loop_sine");
  const RunRecord lat =
      RunText({{{"type", "control_latency"}, {"trigger", {{"time_s", 0}}}, {"params", {{"ticks", k}}}}},
              duration, "open_loop_sine");
  ASSERT_EQ(lat.outcome.status, RunOutcome::Status::kCompleted) << lat.outcome.message;
  const size_t rows = lat.outcome.trace.num_rows();
  ASSERT_EQ(rows, ff.outcome.trace.num_rows());
  std::vector<std::string> columns;
  for (int j = 1; j <= kNumJoints; ++j) {
    columns.push_back(J(j, "q"));
    columns.push_back(J(j, "dq"));
    columns.push_back(J(j, "tau_j"));
  }
  for (const char* c : {"f_tool_x", "f_tool_y", "f_tool_z", "f_head_peak", "f_ext_z", "tcp_x"}) {
    columns.emplace_back(c);
  }
  double shifted = 0.0, unshifted = 0.0, motion = 0.0;
  for (size_t n = 0; n + k < rows; ++n) {
    for (const std::string& c : columns) {
      shifted = std::max(shifted, std::abs(At(lat, n + k, c) - At(ff, n, c)));
      unshifted = std::max(unshifted, std::abs(At(lat, n, c) - At(ff, n, c)));
    }
    motion = std::max(motion, std::abs(At(ff, n, "dq1")));
  }
  std::cout << "latency " << k << " ticks: max |dq1| " << motion << " rad/s; largest deviation "
            << "from the fault-free trace shifted by k: " << shifted << ", unshifted: " << unshifted
            << "\n";
  EXPECT_GT(motion, 0.01);
  EXPECT_GT(unshifted, 1e-3);
  EXPECT_LT(shifted, 1e-9);
}

TEST(SignalFaults, MissedBurstHoldsThePreviousCommand) {
  const RunRecord r = RunText(
      {{{"type", "missed_ticks"}, {"trigger", {{"time_s", 0.2}}}, {"params", {{"burst_ticks", 5}}}}},
      0.3);
  ASSERT_EQ(r.outcome.status, RunOutcome::Status::kCompleted) << r.outcome.message;
  ASSERT_TRUE(r.fault_times_s[0].has_value());
  EXPECT_DOUBLE_EQ(*r.fault_times_s[0], 0.2);
  // Fired at tick 200, acts from tick 201: commands of 201..205 are lost.
  for (size_t n = 195; n < 215; ++n) {
    const bool lost = n >= 201 && n <= 205;
    for (int j = 1; j <= kNumJoints; ++j) {
      const double expected = lost ? At(r, 200, J(j, "tau_cmd")) : At(r, n, J(j, "tau_cmd"));
      ASSERT_EQ(At(r, n, J(j, "tau_act")), expected) << n << " " << j;
    }
    EXPECT_EQ(At(r, n, "cmd_missed_ticks"), lost ? static_cast<double>(n - 200) : 0.0) << n;
    EXPECT_EQ(At(r, n, "cmd_age_ticks"), lost ? static_cast<double>(n - 200) : 0.0) << n;
  }
  // The held command is not the controller's new one (the test can fail).
  EXPECT_NE(At(r, 203, "tau_cmd1"), At(r, 200, "tau_cmd1"));
}

TEST(SignalFaults, CommunicationReflexFiresAtExactlyNConsecutiveMissedTicks) {
  const int n = kDefaultCommunicationReflexTicks;
  const RunRecord below = RunText({{{"type", "missed_ticks"},
                                    {"trigger", {{"time_s", 0.2}}},
                                    {"params", {{"burst_ticks", n - 1}}}}},
                                  0.3);
  EXPECT_EQ(below.outcome.status, RunOutcome::Status::kCompleted) << below.outcome.message;
  const RunRecord at = RunText({{{"type", "missed_ticks"},
                                 {"trigger", {{"time_s", 0.2}}},
                                 {"params", {{"burst_ticks", n}}}}},
                               0.3);
  ASSERT_EQ(at.outcome.status, RunOutcome::Status::kReflexStop);
  EXPECT_FALSE(at.outcome.violation.has_value());
  // Lost from tick 201; the n-th consecutive missed tick is 200 + n: it is not
  // actuated and has no row.
  EXPECT_EQ(at.outcome.trace.num_rows(), static_cast<size_t>(200 + n));
  EXPECT_EQ(at.outcome.message,
            "communication reflex at t = 0.22 s: the robot received no new command on 20 "
            "consecutive ticks (the reflex stops the motion after 20; last command applied from "
            "the tick at t = 0.2 s)");
}

// The case key sets the count: with 5, a burst of 5 lost commands stops the
// run at its fifth tick, a burst of 4 does not; the run records the count.
TEST(SignalFaults, TheReflexCountIsACaseKey) {
  const json model = {{"robot", {{"communication_reflex_ticks", 5}}}};
  auto burst = [&](int ticks) {
    return RunText({{{"type", "missed_ticks"},
                     {"trigger", {{"time_s", 0.2}}},
                     {"params", {{"burst_ticks", ticks}}}}},
                   0.3, "cartesian_impedance", model);
  };
  const RunRecord below = burst(4);
  EXPECT_EQ(below.outcome.status, RunOutcome::Status::kCompleted) << below.outcome.message;
  EXPECT_EQ(below.model["robot"]["communication_reflex_ticks"], 5.0);
  const RunRecord at = burst(5);
  ASSERT_EQ(at.outcome.status, RunOutcome::Status::kReflexStop);
  EXPECT_EQ(at.outcome.trace.num_rows(), 205u);
  EXPECT_EQ(at.outcome.message,
            "communication reflex at t = 0.205 s: the robot received no new command on 5 "
            "consecutive ticks (the reflex stops the motion after 5; last command applied from "
            "the tick at t = 0.2 s)");
  // The default run records the default.
  EXPECT_EQ(RunText(json::array(), 0.01).model["robot"]["communication_reflex_ticks"], 20.0);
}

TEST(SignalFaults, JitterNeverReordersAndAppliesTheNewestArrived) {
  const int max_delay = 4;
  const RunRecord r = RunText({{{"type", "control_jitter"},
                                {"trigger", {{"time_s", 0}}},
                                {"params", {{"max_delay_ticks", max_delay}, {"seed", 3}}}}},
                              0.3);
  ASSERT_EQ(r.outcome.status, RunOutcome::Status::kCompleted) << r.outcome.message;
  long long previous = -1;
  int stale = 0;
  for (size_t n = 0; n < r.outcome.trace.num_rows(); ++n) {
    const double age = At(r, n, "cmd_age_ticks");
    ASSERT_GE(age, 0.0);
    ASSERT_LE(age, max_delay) << n;  // with J ≤ N, nothing waits longer than J
    const long long index = static_cast<long long>(n) - static_cast<long long>(age);
    ASSERT_GE(index, previous) << "reordered at " << n;
    if (index == previous) ++stale;
    previous = index;
    for (int j = 1; j <= kNumJoints; ++j) {
      ASSERT_EQ(At(r, n, J(j, "tau_act")), At(r, static_cast<size_t>(index), J(j, "tau_cmd")));
    }
  }
  EXPECT_GT(stale, 10);  // the jitter did hold commands
}

TEST(SignalFaults, BiasedWrenchIsTheTrueEstimatePlusTheBias) {
  const RunRecord r = RunText({{{"type", "wrench_bias"},
                                {"trigger", {{"phase", "engage"}}},
                                {"params", {{"force_n", 5}, {"duration_s", 0.2}}}}},
                              1.0);
  ASSERT_EQ(r.outcome.status, RunOutcome::Status::kCompleted) << r.outcome.message;
  ASSERT_TRUE(r.fault_times_s[0].has_value());
  const size_t fired = static_cast<size_t>(std::llround(*r.fault_times_s[0] / 1e-3));
  int biased = 0;
  for (size_t n = 1; n < r.outcome.trace.num_rows(); ++n) {
    const bool acting = n > fired && n <= fired + 200;
    biased += acting ? 1 : 0;
    const char* axes[] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      const double truth = At(r, n - 1, std::string("f_ext_") + axes[a]);
      const double bias = (acting && a == 2) ? 5.0 : 0.0;
      ASSERT_EQ(At(r, n, std::string("f_ext_sensed_") + axes[a]), truth + bias) << n << axes[a];
      ASSERT_EQ(At(r, n, std::string("m_ext_sensed_") + axes[a]),
                At(r, n - 1, std::string("m_ext_") + axes[a]));
    }
  }
  EXPECT_EQ(biased, 200);
  // The plot file (and the report) carry what the controller received.
  const auto signals = PlotSignals(r.outcome.trace);
  const auto it = std::find_if(signals.begin(), signals.end(),
                               [](const auto& s) { return s.first == "f_ext_sensed_n"; });
  ASSERT_NE(it, signals.end());
  const size_t row = fired + 100;
  EXPECT_DOUBLE_EQ(it->second[row], std::hypot(At(r, row, "f_ext_sensed_x"),
                                               At(r, row, "f_ext_sensed_y"),
                                               At(r, row, "f_ext_sensed_z")));
  for (const auto& s : PlotSignals(RunText(json::array(), 0.05).outcome.trace)) {
    EXPECT_NE(s.first, "f_ext_sensed_n");
  }
}

TEST(SignalFaults, FrozenWrenchStaysConstantWhileTheTrueEstimateMoves) {
  const RunRecord r = RunText({{{"type", "wrench_freeze"},
                                {"trigger", {{"phase", "engage"}, {"delay_s", 0.3}}},
                                {"params", {{"duration_s", 0.3}}}}},
                              1.5);
  ASSERT_EQ(r.outcome.status, RunOutcome::Status::kCompleted) << r.outcome.message;
  ASSERT_TRUE(r.fault_times_s[0].has_value());
  const size_t fired = static_cast<size_t>(std::llround(*r.fault_times_s[0] / 1e-3));
  const double held = At(r, fired, "f_ext_z");  // the estimate at the start of tick fired + 1
  double lo = INFINITY, hi = -INFINITY;
  for (size_t n = fired + 1; n <= fired + 300; ++n) {
    ASSERT_EQ(At(r, n, "f_ext_sensed_z"), held) << n;
    lo = std::min(lo, At(r, n - 1, "f_ext_z"));
    hi = std::max(hi, At(r, n - 1, "f_ext_z"));
  }
  EXPECT_GT(hi - lo, 0.5) << "the true estimate moved during the freeze";
  EXPECT_EQ(At(r, fired + 301, "f_ext_sensed_z"), At(r, fired + 300, "f_ext_z"));
}

TEST(SignalFaults, JointNoiseIsBoundedAndTheTraceStateStaysTrue) {
  const double sd = 1e-4;
  const RunRecord r = RunText({{{"type", "joint_noise"},
                                {"trigger", {{"time_s", 0}}},
                                {"params", {{"q_std_rad", sd}, {"dq_std_rad_per_s", 0}}}}},
                              0.3);
  ASSERT_EQ(r.outcome.status, RunOutcome::Status::kCompleted) << r.outcome.message;
  double s2 = 0;
  size_t count = 0;
  for (size_t n = 1; n < r.outcome.trace.num_rows(); ++n) {
    for (int j = 1; j <= kNumJoints; ++j) {
      const double e = At(r, n, J(j, "q_sensed")) - At(r, n, J(j, "q"));
      ASSERT_LE(std::abs(e), 6 * sd);  // Irwin-Hall: |x| ≤ 6σ
      ASSERT_EQ(At(r, n, J(j, "dq_sensed")), At(r, n, J(j, "dq")));
      s2 += e * e;
      ++count;
    }
  }
  EXPECT_NEAR(std::sqrt(s2 / count), sd, 4 * sd / std::sqrt(2.0 * count));
}

TEST(SignalFaults, TheControllerGetsTheSensedStateAndTheModelAtIt) {
  const RunRecord r = RunText({{{"type", "joint_noise"},
                                {"trigger", {{"time_s", 0}}},
                                {"params", {{"q_std_rad", 1e-3}, {"dq_std_rad_per_s", 1e-2}}}},
                               {{"type", "wrench_bias"},
                                {"trigger", {{"time_s", 0.05}}},
                                {"params", {{"force_n", -3}}}}},
                              0.2, "recorder");
  ASSERT_EQ(r.outcome.status, RunOutcome::Status::kCompleted) << r.outcome.message;
  // The oracle: KDL evaluated here at the sensed joint state of the trace.
  const RobotDescription robot = LoadRobotDescription(DefaultUrdfPath(), "panda_link0");
  KdlModel kdl(robot, "tcp", PhysicsSettings{}.gravity_m_per_s2);
  RobotModel m;
  int differs = 0;
  for (size_t n = 1; n < r.outcome.trace.num_rows(); ++n) {
    Vector7 q, dq;
    for (int j = 0; j < kNumJoints; ++j) {
      q(j) = At(r, n, J(j + 1, "q_sensed"));
      dq(j) = At(r, n, J(j + 1, "dq_sensed"));
    }
    kdl.Compute(q, dq, &m);
    ASSERT_EQ(At(r, n, "ctl_fz"), At(r, n, "f_ext_sensed_z")) << n;
    ASSERT_EQ(At(r, n, "ctl_q1"), q(0)) << n;
    ASSERT_EQ(At(r, n, "ctl_dq7"), dq(6)) << n;
    ASSERT_EQ(At(r, n, "ctl_tcp_x"), m.O_T_EE.translation().x()) << n;
    ASSERT_EQ(At(r, n, "ctl_tcp_z"), m.O_T_EE.translation().z()) << n;
    ASSERT_EQ(At(r, n, "ctl_j00"), m.O_J_EE(0, 0)) << n;
    ASSERT_EQ(At(r, n, "ctl_j25"), m.O_J_EE(2, 5)) << n;
    ASSERT_EQ(At(r, n, "ctl_g2"), m.gravity(1)) << n;
    ASSERT_EQ(At(r, n, "ctl_m11"), m.mass(1, 1)) << n;
    // ... and not the true pose of the trace.
    differs += At(r, n, "ctl_tcp_x") != At(r, n, "tcp_x") ? 1 : 0;
  }
  EXPECT_GT(differs, 100);
}

TEST(SignalFaults, SeededFaultsAreBitIdenticalPerSeed) {
  auto run = [](int seed) {
    return RunText({{{"type", "wrench_noise"},
                     {"trigger", {{"time_s", 0}}},
                     {"params", {{"force_std_n", 2}, {"seed", seed}}}},
                    {{"type", "missed_ticks"},
                     {"trigger", {{"time_s", 0}}},
                     {"params", {{"probability", 0.1}, {"seed", seed}}}}},
                   0.6)
        .outcome.trace.Fingerprint();
  };
  const std::string a = run(5);
  EXPECT_EQ(a, run(5));
  EXPECT_NE(a, run(6));
}

}  // namespace
}  // namespace faultbench
