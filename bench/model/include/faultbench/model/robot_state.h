// What the robot senses at one control tick (1 kHz): the controller's input.
#pragma once

#include "faultbench/common/types.h"

namespace faultbench {

/// Sensed state of the arm at one control tick, as a torque-controlled Panda
/// reports it. Produced by the bench from the physics; controllers only read it.
struct RobotState {
  /// Simulated time since the start of the run, s.
  double time_s = 0.0;
  /// Joint positions, rad.
  Vector7 q = Vector7::Zero();
  /// Joint velocities, rad/s.
  Vector7 dq = Vector7::Zero();
  /// Measured link-side joint torque, N·m: the motor torque (controller
  /// command plus the bench's gravity compensation) minus joint friction, as a
  /// link-side torque sensor sees it.
  Vector7 tau_j = Vector7::Zero();
  /// Pose of the tool centre point (bit tip, URDF frame `tcp`) in the robot
  /// base frame O.
  Eigen::Isometry3d O_T_EE = Eigen::Isometry3d::Identity();
  /// External wrench acting ON the robot at the TCP, expressed in the base
  /// frame O: [f (N); m (N·m)] with the moment taken about the TCP. Pressing
  /// the bit down on a surface gives a positive z force. Computed from the
  /// contact impulses on the tool (see World).
  Vector6 O_F_ext = Vector6::Zero();
};

}  // namespace faultbench
