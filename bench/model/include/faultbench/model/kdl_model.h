// The controller-side robot model: kinematics and dynamics with orocos KDL,
// built from the same RobotDescription as the physics.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "faultbench/model/robot_description.h"
#include "faultbench/model/robot_model.h"

namespace faultbench {

/// KDL chain from the base to a named tip frame (the TCP), with FK, the
/// geometric Jacobian, M(q), C(q,dq)dq and g(q). Not thread-safe (solvers keep
/// scratch memory); use one per run.
class KdlModel {
 public:
  /// Builds the chain. Throws InputError if the robot does not have exactly
  /// kNumJoints actuated joints or if `tip_frame` is unknown or does not ride
  /// on the last body. `gravity_O` is the gravity vector in the base frame, m/s².
  KdlModel(const RobotDescription& robot, const std::string& tip_frame,
           const Eigen::Vector3d& gravity_O = Eigen::Vector3d(0.0, 0.0, -9.81));
  ~KdlModel();
  KdlModel(const KdlModel&) = delete;
  KdlModel& operator=(const KdlModel&) = delete;

  /// Fills every field of `out` at (q, dq) in one fused pass over the chain:
  /// each segment pose and joint twist is evaluated once and shared by the
  /// FK, the Jacobian, two Newton-Euler sweeps run side by side (C(q,dq)dq
  /// without gravity, g(q) with dq = 0) and a composite-rigid-body sweep for
  /// M(q). FK, J, C·q̇ and g are bit-identical to ComputeWithSeparateSolvers,
  /// M equal to rounding (bench/README.md, "Cost of a tick"). Allocates
  /// nothing.
  /// With `coriolis` false the C·q̇ sweep is skipped and out->coriolis is
  /// NaN; every other field has the same bits either way.
  void Compute(const Vector7& q, const Vector7& dq, RobotModel* out, bool coriolis = true);

  /// The same quantities from KDL's separate solvers
  /// (ChainFkSolverPos_recursive, ChainJntToJacSolver, ChainDynParam: five
  /// passes over the chain): the reference Compute is tested against.
  void ComputeWithSeparateSolvers(const Vector7& q, const Vector7& dq, RobotModel* out);

  /// TCP pose in the base frame at q.
  Eigen::Isometry3d ForwardKinematics(const Vector7& q);

  /// Joint positions that put the TCP at `O_T_target`, by damped least squares
  /// from `seed` (deterministic). Empty if it does not converge to 1e-12 m and
  /// 1e-12 rad within 500 iterations. Joint limits are not enforced here.
  std::optional<Vector7> InverseKinematics(const Eigen::Isometry3d& O_T_target,
                                           const Vector7& seed);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace faultbench
