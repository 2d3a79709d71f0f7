// The interface every controller under test implements.
#pragma once

#include <string>
#include <vector>

#include "faultbench/model/reference.h"
#include "faultbench/model/robot_model.h"
#include "faultbench/model/robot_state.h"

namespace faultbench {

/// Output of one controller update.
struct Command {
  /// Joint torques on top of the bench's gravity compensation, N·m.
  Vector7 tau_nm = Vector7::Zero();
  /// Telemetry values in the order of Controller::TelemetryNames(). Written
  /// into the trace; never used by a safety check that could be gamed (the
  /// bench computes energies from the physics).
  std::vector<double> telemetry;
};

/// A controller under test. Implementations must be pure: no Bullet, no wall
/// clock, no global or static mutable state, no I/O. Given the same sequence of
/// inputs they must produce the same outputs.
class Controller {
 public:
  virtual ~Controller() = default;

  /// Registered name (e.g. "energy_aware_impedance") or plugin label.
  virtual std::string Name() const = 0;

  /// Names of the telemetry scalars, with units in the names
  /// (e.g. "e_total_j", "energy_scaling"). Fixed for the controller's life.
  virtual std::vector<std::string> TelemetryNames() const = 0;

  /// Called once before the first Update with the initial state and model.
  /// Resets all internal state (tanks, filters, held values).
  virtual void Reset(const RobotState& state, const RobotModel& model) = 0;

  /// One control step of length dt_s (s). Returns the joint torques and the
  /// telemetry. Must return finite torques; the bench ends the run with an
  /// `error` verdict if it does not.
  virtual Command Update(const RobotState& state, const RobotModel& model,
                         const Reference& reference, double dt_s) = 0;

  /// Whether Update and Reset read RobotModel::coriolis. The bench computes
  /// C(q, q̇)·q̇ (a Newton-Euler sweep, about 3 % of a tick) only for a
  /// controller that does; for one that says false the field holds NaN, so
  /// a read that was declared away poisons the torque and ends the run with
  /// an error instead of passing on a stale or zero value. Every plugin
  /// reads it (the C ABI always carries it); the built-in controllers do not.
  virtual bool ReadsCoriolis() const { return true; }
};

}  // namespace faultbench
