// What the task asks of the controller at one control tick.
#pragma once

#include <string_view>

#include "faultbench/common/types.h"

namespace faultbench {

/// Phase of the unscrewing task (paper, section IV). The bench writes the
/// phase into the trace; controllers may read it but need not.
enum class TaskPhase : int {
  kHold = 0,         ///< hold the reference pose (start, demo, end)
  kEngage = 1,       ///< press the seated bit into the head up to f_engage
  kUnscrew = 2,      ///< drill on, follow the rising screw at ~f_engage
  kRelease = 3,      ///< screw out or contact lost: drill off, hold
  kInteraction = 4,  ///< a human may push the arm; hold the reference
};

/// Stable lower-case name of a phase, as written in traces and summaries.
std::string_view TaskPhaseName(TaskPhase phase);

/// Reference issued by the task to the controller every tick.
struct Reference {
  /// Desired TCP pose in the base frame (the impedance equilibrium H^0_d).
  Eigen::Isometry3d O_T_d = Eigen::Isometry3d::Identity();
  /// Desired wrench that the robot should APPLY to the environment at the TCP,
  /// base frame, [f (N); m (N·m)]. Read only while `force_control` is true.
  /// The paper's w_desired,z = -f_engage is (0, 0, -15 N, 0, 0, 0) for a bit
  /// pointing down.
  Vector6 O_F_d = Vector6::Zero();
  /// True while a force-controlled controller should regulate the force along
  /// the tool z axis towards O_F_d (the hybrid controller's force loop).
  bool force_control = false;
  /// Drill spindle command (the paper's microcontroller): true = spinning.
  bool drill_on = false;
  /// Task phase.
  TaskPhase phase = TaskPhase::kHold;
};

}  // namespace faultbench
