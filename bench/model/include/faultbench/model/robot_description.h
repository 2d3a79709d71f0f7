// A validated URDF robot: one serial chain of actuated joints from a fixed
// base, with fixed-joint links (flange, drill, TCP) that ride on the chain.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace faultbench {

/// Joint kind of an actuated chain joint.
enum class JointKind { kRevolute, kPrismatic };

/// Collision primitive of a body, in the body's link frame.
struct CollisionShape {
  enum class Kind { kSphere, kBox, kCylinder, kCapsule };
  Kind kind = Kind::kSphere;
  /// Element name in the URDF (a name starting with "capsule" turns a
  /// <cylinder> into a capsule whose length is the distance between the
  /// centres of its end spheres, as in Franka's collision model).
  std::string name;
  /// Sphere/cylinder/capsule radius, m.
  double radius_m = 0.0;
  /// Cylinder length, or capsule distance between sphere centres, m.
  double length_m = 0.0;
  /// Full box size, m.
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();
  /// Pose of the shape in the body's link frame (shape axis = local z).
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// Mass properties of a rigid body in its link frame.
struct MassProperties {
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();
  /// Inertia tensor about the COM, axes parallel to the link frame, kg·m².
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();
};

/// One rigid body of the merged chain: an actuated link together with every
/// link attached to it by fixed joints. Body 0 is the fixed base.
struct ChainBody {
  /// Name of the URDF link whose frame is the body frame.
  std::string link;
  /// Combined mass properties of the merged links, in the body frame.
  MassProperties mass;
  /// Combined collision shapes of the merged links, in the body frame.
  std::vector<CollisionShape> shapes;
  // --- the joint that moves this body (unused for body 0) ---
  std::string joint;
  JointKind joint_kind = JointKind::kRevolute;
  /// Joint origin (URDF <origin>) in the parent BODY frame.
  Eigen::Isometry3d parent_T_joint = Eigen::Isometry3d::Identity();
  /// Unit joint axis in the joint (= this body) frame.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// Position limits (rad or m), velocity limit, effort limit (N·m or N).
  double lower = 0.0, upper = 0.0, velocity_limit = 0.0, effort_limit = 0.0;
};

/// A validated robot loaded from a URDF file.
struct RobotDescription {
  /// File it was loaded from (used in every error message).
  std::filesystem::path source;
  /// Body 0 is the base, bodies 1..n are moved by the n actuated joints.
  std::vector<ChainBody> bodies;
  /// Every named link frame: (index of the body it rides on, pose in that
  /// body's frame). Contains the chain links and every merged link.
  std::map<std::string, std::pair<int, Eigen::Isometry3d>> frames;

  /// Number of actuated joints.
  int num_joints() const { return static_cast<int>(bodies.size()) - 1; }

  /// Body index and pose in the body frame of a named frame.
  /// Throws InputError naming the file and listing the known frames.
  const std::pair<int, Eigen::Isometry3d>& Frame(const std::string& name) const;

  /// Effort limits of the actuated joints, in joint order.
  Eigen::VectorXd EffortLimits() const;
};

/// Loads and validates a URDF robot with `base_link` as its fixed base.
/// Every link reachable from the base is either moved by a revolute or
/// prismatic joint (forming one serial chain) or attached by a fixed joint.
/// Throws InputError (naming the file and the element) for a missing or
/// malformed file, an unknown base link, a branching chain, an unsupported
/// joint or geometry type, a moving body without mass, or an inertia tensor
/// that is not physical.
RobotDescription LoadRobotDescription(const std::filesystem::path& urdf_path,
                                      const std::string& base_link);

/// Path of the shipped Panda + drill URDF: DataFile("urdf/panda_drill.urdf").
std::filesystem::path DefaultUrdfPath();

}  // namespace faultbench
