#include "faultbench/sim/run_loop.h"

#include <cmath>
#include <sstream>

#include "faultbench/common/error.h"
#include "faultbench/common/format.h"

namespace faultbench {

TorqueLimitMonitor::TorqueLimitMonitor(const Vector7& effort_limits_nm, double dt_s)
    : effort_limits_nm_(effort_limits_nm), dt_s_(dt_s) {}

std::optional<LimitViolation> TorqueLimitMonitor::Check(double time_s,
                                                        const Vector7& tau_controller_nm,
                                                        const Vector7& gravity_nm) {
  const Vector7 total = tau_controller_nm + gravity_nm;
  const Vector7 rate = (tau_controller_nm - previous_nm_) / dt_s_;
  previous_nm_ = tau_controller_nm;
  for (int j = 0; j < kNumJoints; ++j) {
    if (std::abs(total(j)) > effort_limits_nm_(j)) {
      return LimitViolation{LimitViolation::Kind::kTorque, time_s, j, total(j),
                            effort_limits_nm_(j)};
    }
  }
  for (int j = 0; j < kNumJoints; ++j) {
    if (std::abs(rate(j)) > kTorqueRateLimit_nm_per_s) {
      return LimitViolation{LimitViolation::Kind::kTorqueRate, time_s, j, rate(j),
                            kTorqueRateLimit_nm_per_s};
    }
  }
  return std::nullopt;
}

std::vector<std::string> TraceColumns(const World& world, const Controller& controller,
                                      const TickHooks* hooks, const SignalPath* signals) {
  std::vector<std::string> c = {"t_s", "phase", "drill_on"};
  auto add_joints = [&c](const std::string& prefix) {
    for (int i = 1; i <= kNumJoints; ++i) c.push_back(prefix + std::to_string(i));
  };
  add_joints("q");
  add_joints("dq");
  add_joints("tau_cmd");
  add_joints("tau_j");
  for (const char* n : {"tcp_x", "tcp_y", "tcp_z", "tcp_qw", "tcp_qx", "tcp_qy", "tcp_qz",
                        "ref_x", "ref_y", "ref_z", "f_ext_x", "f_ext_y", "f_ext_z", "m_ext_x",
                        "m_ext_y", "m_ext_z", "f_tool_x", "f_tool_y", "f_tool_z", "m_tool_x",
                        "m_tool_y", "m_tool_z"}) {
    c.emplace_back(n);
  }
  for (const ContactChannel& channel : world.channels()) {
    for (const char* axis : {"_x", "_y", "_z", "_peak"}) c.push_back("f_" + channel.name + axis);
  }
  for (const char* n : {"e_kin_j", "p_ctrl_w", "w_ctrl_j"}) c.emplace_back(n);
  for (const std::string& n : controller.TelemetryNames()) c.push_back("ctl_" + n);
  if (hooks != nullptr) {
    for (const std::string& n : hooks->Columns()) c.push_back(n);
  }
  if (signals != nullptr) {
    for (const std::string& n : signals->Columns()) c.push_back(n);
  }
  return c;
}

namespace {

// One trace row: the state at the start of the tick, what was commanded
// during it, and what the physics measured over it.
void FillRow(std::span<double> row, const RobotState& state, const Reference& ref,
             const Command& command, const World& world, const RobotState& after,
             const TickHooks* hooks, size_t hook_columns, const SignalPath* signals,
             size_t signal_columns) {
  size_t i = 0;
  row[i++] = state.time_s;
  row[i++] = static_cast<double>(static_cast<int>(ref.phase));
  row[i++] = ref.drill_on ? 1.0 : 0.0;
  for (int j = 0; j < kNumJoints; ++j) row[i++] = state.q(j);
  for (int j = 0; j < kNumJoints; ++j) row[i++] = state.dq(j);
  for (int j = 0; j < kNumJoints; ++j) row[i++] = command.tau_nm(j);
  for (int j = 0; j < kNumJoints; ++j) row[i++] = after.tau_j(j);
  const Eigen::Vector3d p = state.O_T_EE.translation();
  const Eigen::Quaterniond q(state.O_T_EE.linear());
  for (double v : {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()}) row[i++] = v;
  const Eigen::Vector3d pd = ref.O_T_d.translation();
  for (double v : {pd.x(), pd.y(), pd.z()}) row[i++] = v;
  for (int k = 0; k < 6; ++k) row[i++] = after.O_F_ext(k);
  for (int k = 0; k < 6; ++k) row[i++] = world.true_wrench()(k);
  for (const ContactChannel& ch : world.channels()) {
    for (double v : {ch.force_n.x(), ch.force_n.y(), ch.force_n.z(), ch.peak_force_n}) {
      row[i++] = v;
    }
  }
  row[i++] = world.kinetic_energy_j();
  row[i++] = world.controller_power_w();
  row[i++] = world.controller_work_j();
  for (double v : command.telemetry) row[i++] = v;
  if (hooks != nullptr) {
    hooks->Fill(row.subspan(i, hook_columns));
    i += hook_columns;
  }
  if (signals != nullptr) {
    signals->Fill(row.subspan(i, signal_columns));
    i += signal_columns;
  }
  FB_CHECK(i == row.size(), "trace row filled " << i << " of " << row.size() << " columns");
}

}  // namespace

RunOutcome RunClosedLoop(World& world, Controller& controller, ReferenceSource& task,
                         double duration_s, TickHooks* hooks, SignalPath* signals) {
  RunOutcome outcome;
  outcome.trace = Trace(TraceColumns(world, controller, hooks, signals));
  const double dt = world.config().control_dt_s;
  const long long ticks = std::llround(duration_s / dt);
  outcome.trace.Reserve(static_cast<size_t>(ticks));
  const size_t telemetry_size = controller.TelemetryNames().size();
  const size_t hook_columns = hooks != nullptr ? hooks->Columns().size() : 0;
  const size_t signal_columns = signals != nullptr ? signals->Columns().size() : 0;
  TorqueLimitMonitor monitor(Vector7(world.robot().EffortLimits()), dt);
  auto fail = [&](RunOutcome::Status status, const std::string& message) {
    outcome.status = status;
    outcome.message = message;
  };
  // The model carries C·q̇ only for a controller that reads it.
  world.SetModelCoriolis(controller.ReadsCoriolis());
  try {
    controller.Reset(world.state(), world.model());
  } catch (const std::exception& e) {
    fail(RunOutcome::Status::kError, "controller '" + controller.Name() + "' threw in Reset (at t = " +
                                         FormatNumber(world.state().time_s) +
                                         " s, before the first tick): " + e.what());
    return outcome;
  }
  for (long long k = 0; k < ticks; ++k) {
    // `truth` is the physics' state (the trace's state columns, the faults'
    // triggers); `state` and `model` what the robot program receives.
    const RobotState truth = world.state();
    RobotState sensed;
    const RobotModel* model = &world.model();
    if (signals != nullptr) {
      sensed = truth;
      model = &signals->Sense(k, world, sensed);
    }
    const RobotState& state = signals != nullptr ? sensed : truth;
    const Reference ref = task.Next(state, *model);
    Command command;
    try {
      command = controller.Update(state, *model, ref, dt);
    } catch (const std::exception& e) {
      std::ostringstream msg;
      msg << "controller '" << controller.Name() << "' threw at t = " << state.time_s
          << " s: " << e.what();
      fail(RunOutcome::Status::kError, msg.str());
      break;
    }
    if (!command.tau_nm.allFinite()) {
      int joint = 0;
      while (joint < kNumJoints && std::isfinite(command.tau_nm(joint))) ++joint;
      std::ostringstream msg;
      msg << "controller '" << controller.Name() << "' returned a non-finite torque at t = "
          << state.time_s << " s (joint " << joint + 1 << " = " << command.tau_nm(joint) << ")";
      fail(RunOutcome::Status::kError, msg.str());
      break;
    }
    if (command.telemetry.size() != telemetry_size) {
      std::ostringstream msg;
      msg << "controller '" << controller.Name() << "' returned " << command.telemetry.size()
          << " telemetry values at t = " << state.time_s << " s, but declared "
          << telemetry_size;
      fail(RunOutcome::Status::kError, msg.str());
      break;
    }
    Vector7 actuated = command.tau_nm;
    if (signals != nullptr) {
      if (std::optional<std::string> stop = signals->Actuate(k, command.tau_nm, actuated)) {
        fail(RunOutcome::Status::kReflexStop, *stop);
        break;
      }
    }
    if (auto violation = monitor.Check(truth.time_s, actuated, world.model().gravity)) {
      outcome.violation = violation;
      fail(RunOutcome::Status::kReflexStop, violation->Describe());
      break;
    }
    if (hooks != nullptr) hooks->BeforeStep(truth, ref);
    world.Step(actuated);
    if (hooks != nullptr) hooks->AfterStep(dt);
    const RobotState& after = world.state();
    FillRow(outcome.trace.AppendRow(), truth, ref, command, world, after, hooks, hook_columns,
            signals, signal_columns);
    outcome.simulated_s = after.time_s;
    if (!after.q.allFinite() || !after.dq.allFinite() || !after.O_F_ext.allFinite()) {
      std::ostringstream msg;
      msg << "simulation diverged at t = " << after.time_s << " s (non-finite joint state or "
          << "contact force)";
      fail(RunOutcome::Status::kError, msg.str());
      break;
    }
  }
  return outcome;
}

}  // namespace faultbench
