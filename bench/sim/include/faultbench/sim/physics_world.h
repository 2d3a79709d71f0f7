// The Bullet side of the bench: one fixed-base btMultiBody built from a
// RobotDescription, static work-cell boxes with explicit contact compliance,
// one internal step per call, and contact forces read from the manifolds.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "faultbench/model/robot_description.h"

class btCollisionObject;
class btCollisionShape;
class btMultiBody;
class btMultiBodyDynamicsWorld;

namespace faultbench {

/// Compliance of a contact: an implicit Kelvin-Voigt spring-damper per
/// contact point (Bullet's CF_HAS_CONTACT_STIFFNESS_DAMPING path:
/// cfm = 1/(dt·k + c), erp = dt·k/(dt·k + c)) plus Coulomb friction.
struct ContactMaterial {
  /// Contact stiffness k, N/m (per contact point).
  double stiffness_n_per_m = 1e5;
  /// Contact damping c, N·s/m (per contact point).
  double damping_n_s_per_m = 100.0;
  /// Coulomb friction coefficient μ (dimensionless).
  double friction_coefficient = 0.3;
};

/// A static box of the work cell (workbench, fixture).
struct StaticBox {
  /// Name of the contact channel (trace columns f_<name>_x/y/z).
  std::string name;
  /// Full size along the box axes, m.
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();
  /// Pose of the box centre in the world (= robot base) frame.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  /// Compliance of every contact on this box. The robot's colliders are
  /// rigid (k = 1e30 N/m, c = 0), so a contact with this box has exactly this
  /// stiffness and damping (Bullet combines 1/(1/k0 + 1/k1) and c0 + c1).
  ContactMaterial material;
};

/// Settings of the physics world.
struct PhysicsSettings {
  /// Gravity in the world frame, m/s².
  Eigen::Vector3d gravity_m_per_s2 = Eigen::Vector3d(0.0, 0.0, -9.81);
  /// Constraint-solver iterations per step (PyBullet uses 50).
  int solver_iterations = 50;
  /// Early exit of the solver when the squared residual falls below this.
  double solver_residual_threshold = 1e-9;
  /// Add Bullet joint-limit constraints at the URDF limits.
  bool joint_limits = true;
};

/// One contact point after a step, with the force it transmitted.
struct ContactPoint {
  /// Object ids (see PhysicsWorld::ObjectId): object_a is the one the force acts on.
  int object_a = -1;
  int object_b = -1;
  /// Contact position in the world frame (midpoint of the two witness points), m.
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  /// Force on object_a from object_b in the world frame, N: normal impulse plus
  /// both friction impulses, divided by the step length.
  Eigen::Vector3d force_on_a_n = Eigen::Vector3d::Zero();
  /// Penetration depth (positive = overlapping), m.
  double penetration_m = 0.0;
};

/// A Bullet world holding one robot and static boxes. A fresh world per run;
/// single-threaded; deterministic for the same binary and inputs.
class PhysicsWorld {
 public:
  PhysicsWorld(const RobotDescription& robot, const PhysicsSettings& settings);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  /// Adds a static box; returns its object id. Call before the first Step.
  int AddStaticBox(const StaticBox& box);

  /// Adds a kinematic cylinder (axis = local z) whose pose the bench moves
  /// (e.g. a screw head); returns its object id. Contacts on it have its
  /// material's k, c and μ like a static box. Its velocity is not seen by the
  /// solver (the bench moves it slowly, millimetres per second).
  int AddKinematicCylinder(const std::string& name, double radius_m, double height_m,
                           const Eigen::Isometry3d& pose, const ContactMaterial& material);
  /// Moves a kinematic object (takes effect at the next Step).
  void SetObjectPose(int object_id, const Eigen::Isometry3d& pose);
  /// Removes a kinematic or static object from (or returns it to) collision.
  void SetObjectEnabled(int object_id, bool enabled);
  bool IsObjectEnabled(int object_id) const;

  /// Shortens the capsule collision shape named `shape_name` (its URDF
  /// collision element name) of robot body `body` by `length_m` at the end
  /// farther from the body frame origin (a bit that breaks loses its tip;
  /// the end in the chuck stays). Takes effect at the next Step: the
  /// compound's child and local AABB, the collider's broadphase AABB are
  /// updated, and the cached contact points of the body's pairs are dropped
  /// (they hold points on the old shape). The robot description the physics
  /// was built from (mass, frames) is unchanged. Throws InternalError if the
  /// body has no capsule of that name or `length_m` is not in (0, its
  /// length].
  void ShortenCapsule(int body, const std::string& shape_name, double length_m);
  /// Current length (between the end-sphere centres) of that capsule, m.
  double CapsuleLength(int body, const std::string& shape_name) const;

  /// Adds an external force (world frame, N) on robot body `body` acting at
  /// `point_world`, for the next Step only (Bullet clears applied forces
  /// after every step).
  void ApplyExternalForce(int body, const Eigen::Vector3d& point_world,
                          const Eigen::Vector3d& force_n);
  /// Velocity (world frame, m/s) of a point fixed to robot body `body`,
  /// given at its current world position.
  Eigen::Vector3d PointVelocity(int body, const Eigen::Vector3d& point_world) const;

  /// Object id of robot body i (0 = base, 1..n = actuated links).
  static int RobotObjectId(int body) { return body; }
  /// True if an object id belongs to the robot.
  bool IsRobot(int object_id) const { return object_id >= 0 && object_id <= num_joints(); }
  /// Name of an object: the URDF link of a robot body, or the box name.
  const std::string& ObjectName(int object_id) const;

  int num_joints() const { return num_joints_; }

  /// Sets joint positions and velocities and updates the collider poses.
  void SetJointState(const Eigen::VectorXd& q, const Eigen::VectorXd& dq);
  Eigen::VectorXd JointPositions() const;
  Eigen::VectorXd JointVelocities() const;

  /// One internal step of exactly dt_s with the given joint torques (N·m or N
  /// for prismatic joints), applied for the whole step. Afterwards contacts()
  /// holds the contact points of this step.
  void Step(const Eigen::VectorXd& joint_torque, double dt_s);

  /// Contact points of the last step.
  const std::vector<ContactPoint>& contacts() const { return contacts_; }

  /// A named URDF frame resolved once, for a pose queried every step: the
  /// robot body it is fixed to and its pose in that body's frame.
  struct Frame {
    int body = 0;
    Eigen::Isometry3d body_T_frame = Eigen::Isometry3d::Identity();
  };
  /// Resolves a URDF frame; throws InputError naming the known frames.
  Frame FrameOf(const std::string& frame) const;
  /// World pose of a resolved frame at the current state.
  Eigen::Isometry3d FramePose(const Frame& frame) const;
  /// World pose of a named URDF frame at the current state
  /// (FramePose(FrameOf(frame))).
  Eigen::Isometry3d FramePose(const std::string& frame) const;

  /// Kinetic energy from Bullet's link velocities, Σ ½ m v² + ½ ωᵀ I ω, J.
  double KineticEnergy() const;
  /// Gravitational potential energy Σ -m g·p_com of the moving links, J.
  double PotentialEnergy() const;

  /// M⁻¹(q) from Bullet's articulated-body algorithm, column by column
  /// (calcAccelerationDeltasMultiDof with unit joint torques).
  Eigen::MatrixXd InverseMassMatrix() const;

  /// The underlying objects, for tests that cross-check Bullet itself.
  btMultiBody* multibody() const;
  btMultiBodyDynamicsWorld* dynamics_world() const;

 private:
  int AddEnvironmentObject(const std::string& name, std::unique_ptr<btCollisionShape> shape,
                           const Eigen::Isometry3d& pose, const ContactMaterial& material,
                           bool kinematic);
  btCollisionObject* EnvironmentObject(int object_id) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
  int num_joints_ = 0;
  std::vector<ContactPoint> contacts_;
};

}  // namespace faultbench
