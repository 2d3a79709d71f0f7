// Model quantities of the arm at the current state: what a controller may
// use besides the sensed state (the analogue of libfranka's franka::Model).
#pragma once

#include "faultbench/common/types.h"

namespace faultbench {

/// Rigid-body model of the arm (links 1-7 plus the drill) evaluated at the
/// state of the current tick. Computed once per tick by the bench with
/// orocos KDL from the same URDF that builds the physics; controllers read it.
struct RobotModel {
  /// Pose of the TCP in the base frame O.
  Eigen::Isometry3d O_T_EE = Eigen::Isometry3d::Identity();
  /// Geometric Jacobian of the TCP in the base frame: rows [v (m/s); ω (rad/s)]
  /// per unit joint velocity, reference point at the TCP.
  Matrix6x7 O_J_EE = Matrix6x7::Zero();
  /// Joint-space mass matrix M(q), kg·m² (symmetric positive definite).
  Matrix7 mass = Matrix7::Zero();
  /// Coriolis and centrifugal torques C(q, dq)·dq, N·m; NaN for a
  /// controller whose ReadsCoriolis() is false (not computed).
  Vector7 coriolis = Vector7::Zero();
  /// Gravity torques g(q), N·m: the torque that holds the arm still. The bench
  /// already applies it; controllers command torque on top of it.
  Vector7 gravity = Vector7::Zero();
};

}  // namespace faultbench
