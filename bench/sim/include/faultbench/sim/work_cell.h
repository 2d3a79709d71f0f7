// The default work cell: the workbench the Panda is mounted on, the bit-down
// start pose, and the Franka ready configuration.
#pragma once

#include <string>

#include "faultbench/common/types.h"
#include "faultbench/model/robot_description.h"
#include "faultbench/sim/physics_world.h"

namespace faultbench {

/// Height of the workbench top in the robot base frame, m. The robot stands
/// on the bench, so its top is the base plane z = 0.
inline constexpr double kWorkbenchTopZ_m = 0.0;

/// Contact of the tool with the workbench (the screw plate has its own).
/// k lumps the structural compliance between the bit tip and the robot's
/// joints: Franka's joint elasticity (K ≈ 7000 N·m/rad per joint in
/// franka_description) seen at a 0.5-0.6 m lever, in series with the drill's
/// plastic housing in its adapter; the Hertz stiffness of the steel bit on the
/// bench (≈1e7 N/m) is negligible in series. c gives a damping ratio of about
/// 0.2 for the arm's 2-3 kg effective mass at the TCP.
inline constexpr ContactMaterial kWorkbenchContact{3e4, 100.0, 0.3};

/// The workbench as a static box: its top face at kWorkbenchTopZ_m, in front
/// of the robot from x = 0.2 m to 1.0 m (the base and link 1 stand behind it,
/// so the coarse link-1 capsule, which reaches below the base plane, does not
/// touch it), 1.2 m wide, 5 cm thick.
StaticBox Workbench();

/// A TCP pose with the bit pointing straight down (tool z = -base z, tool x =
/// base x) at (x_m, y_m, z_m) in the base frame (the demo's and runs' start).
Eigen::Isometry3d BitDownPose(double x_m, double y_m, double z_m);

/// The Franka "ready" joint configuration (0, -π/4, 0, -3π/4, 0, π/2, π/4).
Vector7 ReadyPose();

/// Joint positions at which a run starts with the TCP frame `tcp_frame` of
/// the already-loaded `robot` at `O_T_tcp` (base frame): KdlModel's damped
/// least-squares IK seeded with ReadyPose(). The one start-pose IK of the
/// bench (demo, runner, tests). Throws InternalError naming the target if it
/// does not converge.
Vector7 StartJointPositions(const RobotDescription& robot, const std::string& tcp_frame,
                            const Eigen::Isometry3d& O_T_tcp);

}  // namespace faultbench
