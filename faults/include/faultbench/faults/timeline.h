// The human-readable timeline of a case for `faultbench check-case`: the
// nominal phase schedule estimated from the parameters and, for each fault,
// its trigger in words and its parameters with units.
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "faultbench/task/scenario.h"
#include "faultbench/task/unscrew_task.h"
#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {

/// Phase start times of a fault-free run, estimated from the parameters, s.
struct NominalSchedule {
  /// Stiffness the engage estimate assumes (the pose offset that gives
  /// f_engage is f_engage / this), N/m.
  static constexpr double kAssumedStiffness_n_per_m = 900.0;
  double engage_start_s = 0.0;      ///< settle_s
  double unscrew_start_s = 0.0;     ///< + f_engage / 900 N/m / engage speed
  double release_start_s = 0.0;     ///< + (planned − end margin) / (pitch · spindle speed)
  double interaction_start_s = 0.0;  ///< + release_hold_s
  /// Start time of a phase.
  double Start(TaskPhase phase) const;
};

/// `free_rise_m`: rise at which the screw comes free (a broken shaft); when
/// it is below the rise at which the task stops the drill, the unscrew phase
/// ends there plus the task's contact-loss time loss_time_s.
NominalSchedule EstimateSchedule(const CellParams& cell, const TaskParams& task,
                                 double free_rise_m = std::numeric_limits<double>::infinity());

/// Estimated time a trigger holds in a fault-free run, s (for a screw rise:
/// unscrew start + rise / (pitch · spindle speed)).
double EstimateTriggerTime(const Trigger& trigger, const NominalSchedule& schedule,
                           const CellParams& cell);

/// The trigger in words: "at t = 0 s", "2 s after the task enters
/// 'interaction' (estimated t ≈ 24.4 s)", "when the screw has risen 8 mm
/// (estimated t ≈ 11.1 s)".
std::string DescribeTrigger(const Trigger& trigger, const NominalSchedule& schedule,
                            const CellParams& cell);

/// Multi-line text: case name, description, duration, nominal schedule
/// (and how the faults change it, for faults whose FaultType has
/// free_rise_m), faults (trigger, parameters with units), body-region assignments and
/// controller overrides. Fault types that are not built in are listed with
/// their raw parameters. The case's modelling parameters (Scenario::model, e.g. its
/// engagement force and speed) are applied over `cell` and `task` first.
std::string DescribeTimeline(const Scenario& scenario, const CellParams& cell,
                             const TaskParams& task);

}  // namespace faultbench
