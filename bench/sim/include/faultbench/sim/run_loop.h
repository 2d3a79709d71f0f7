// The 1 kHz closed loop of one run: sense, task reference, controller,
// torque-limit reflex, physics, trace.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "faultbench/common/limit_violation.h"
#include "faultbench/common/trace.h"
#include "faultbench/model/controller.h"
#include "faultbench/sim/world.h"

namespace faultbench {

/// The task side of a run: issues a reference every tick from what the
/// robot senses (the unscrewing state machine, or the demo's press).
class ReferenceSource {
 public:
  virtual ~ReferenceSource() = default;
  /// Reference for the tick that starts at `state.time_s`.
  virtual Reference Next(const RobotState& state, const RobotModel& model) = 0;
};

/// What else acts every tick besides the task and the controller: the work
/// cell's thread model, fault injectors. Optional; adds its own trace columns
/// after the controller's telemetry.
class TickHooks {
 public:
  virtual ~TickHooks() = default;
  /// Before the tick's physics, with the tick's state and reference.
  virtual void BeforeStep(const RobotState& state, const Reference& reference) = 0;
  /// After the tick's physics.
  virtual void AfterStep(double dt_s) = 0;
  /// Names of the extra trace columns (fixed for the run).
  virtual std::vector<std::string> Columns() const = 0;
  /// Values of the extra columns after the tick, in Columns() order.
  virtual void Fill(std::span<double> values) const = 0;
};

/// Checks every tick, before the torque reaches the joints:
/// |τ_c + g(q)| ≤ effort limit (what the motors must deliver) and
/// |τ_c(k) − τ_c(k−1)| / dt ≤ kTorqueRateLimit_nm_per_s on the controller's
/// command (libfranka limits the rate of the commanded torque; τ_c(−1) = 0).
/// Nothing is clamped: the first violation is returned and the run stops.
class TorqueLimitMonitor {
 public:
  TorqueLimitMonitor(const Vector7& effort_limits_nm, double dt_s);
  std::optional<LimitViolation> Check(double time_s, const Vector7& tau_controller_nm,
                                      const Vector7& gravity_nm);

 private:
  Vector7 effort_limits_nm_;
  double dt_s_;
  Vector7 previous_nm_ = Vector7::Zero();
};

/// How a run ended.
struct RunOutcome {
  enum class Status {
    kCompleted,   ///< ran for the whole duration
    kReflexStop,  ///< a torque or torque-rate limit stopped it (a safety fail)
    kError,       ///< the controller threw or returned non-finite torque, or
                  ///< the simulation diverged (an `error` verdict)
  };
  Status status = Status::kCompleted;
  std::string message;
  std::optional<LimitViolation> violation;
  /// Simulated time covered by the trace, s.
  double simulated_s = 0.0;
  /// Every tick up to the end (also when the run stopped early).
  Trace trace;
};

/// Names of the trace columns of a run in `world` with `controller`: the
/// fixed bench columns (bench/README.md), one force triple and peak per
/// work-cell body, then the controller's telemetry as `ctl_<name>`.
std::vector<std::string> TraceColumns(const World& world, const Controller& controller,
                                      const TickHooks* hooks = nullptr);

/// Runs the closed loop for `duration_s` of simulated time at the world's
/// control period. Never throws for controller or physics failures: they end
/// the run with a status and a message, and the trace so far is kept.
RunOutcome RunClosedLoop(World& world, Controller& controller, ReferenceSource& task,
                         double duration_s, TickHooks* hooks = nullptr);

}  // namespace faultbench
