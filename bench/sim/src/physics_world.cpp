#include "faultbench/sim/physics_world.h"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Eigenvalues>

#include "faultbench/common/error.h"

namespace faultbench {
namespace {

// The robot's colliders are treated as rigid so that each contact's
// compliance is exactly the environment object's (see StaticBox::material).
constexpr double kRigidStiffness = 1e30;
// Broadphase group of the robot's moving links (a bit Bullet's own groups,
// btBroadphaseProxy::CollisionFilterGroups 1..32, do not use).
constexpr int kRobotLinkFilter = 64;
// Collision margin of boxes and cylinders (Bullet's default 4 cm would round
// off a 2 cm chuck entirely). Spheres and capsules are exact (margin = radius).
constexpr double kShapeMargin = 0.0005;

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d FromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btQuaternion ToBt(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

btTransform ToBt(const Eigen::Isometry3d& t) {
  return btTransform(ToBt(Eigen::Matrix3d(t.linear())), ToBt(Eigen::Vector3d(t.translation())));
}

Eigen::Isometry3d FromBt(const btTransform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btQuaternion q = t.getRotation();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  out.translation() = FromBt(t.getOrigin());
  return out;
}

// Principal-axis frame of a body: inertia = R·diag(d)·Rᵀ with det(R) = +1.
// Returns the pose of that frame (at the COM) in the body frame.
Eigen::Isometry3d PrincipalFrame(const MassProperties& mass, Eigen::Vector3d* diagonal) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(mass.inertia_kg_m2);
  Eigen::Matrix3d r = eig.eigenvectors();
  if (r.determinant() < 0.0) r.col(2) = -r.col(2);
  *diagonal = eig.eigenvalues();
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear() = r;
  frame.translation() = mass.com_m;
  return frame;
}

}  // namespace

struct PhysicsWorld::Impl {
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btMultiBody> multibody;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> link_colliders;
  std::vector<std::unique_ptr<btCollisionObject>> static_objects;
  // Object id -> environment object (nullptr for robot bodies).
  std::vector<btCollisionObject*> env_objects;
  std::vector<bool> enabled;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  RobotDescription robot;
  // Pose of each body's principal (Bullet link) frame in its URDF body frame.
  std::vector<Eigen::Isometry3d> body_T_com;
  std::vector<Eigen::Isometry3d> com_T_bodies;  // body_T_com[i].inverse()
  std::vector<std::string> object_names;
  mutable btAlignedObjectArray<btQuaternion> scratch_q;
  mutable btAlignedObjectArray<btVector3> scratch_v3;
  mutable btAlignedObjectArray<btScalar> scratch_r;
  mutable btAlignedObjectArray<btVector3> scratch_v;
  mutable btAlignedObjectArray<btMatrix3x3> scratch_m;
  // Link velocities of compTreeLinkVelocities, reused every call (hot path:
  // bench-side force laws ask for point velocities every physics step).
  mutable std::vector<btVector3> omega, vel;

  btCompoundShape* MakeCompound(const ChainBody& body, const Eigen::Isometry3d& com_T_body) {
    auto compound = std::make_unique<btCompoundShape>();
    for (const CollisionShape& s : body.shapes) {
      std::unique_ptr<btCollisionShape> child;
      switch (s.kind) {
        case CollisionShape::Kind::kSphere:
          child = std::make_unique<btSphereShape>(s.radius_m);
          break;
        case CollisionShape::Kind::kCapsule:
          child = std::make_unique<btCapsuleShapeZ>(s.radius_m, s.length_m);
          break;
        case CollisionShape::Kind::kCylinder: {
          auto cyl = std::make_unique<btCylinderShapeZ>(
              btVector3(s.radius_m, s.radius_m, 0.5 * s.length_m));
          cyl->setMargin(kShapeMargin);
          child = std::move(cyl);
          break;
        }
        case CollisionShape::Kind::kBox: {
          auto box = std::make_unique<btBoxShape>(ToBt(Eigen::Vector3d(0.5 * s.box_size_m)));
          box->setMargin(kShapeMargin);
          child = std::move(box);
          break;
        }
      }
      compound->addChildShape(ToBt(com_T_body * s.pose), child.get());
      shapes.push_back(std::move(child));
    }
    btCompoundShape* raw = compound.get();
    shapes.push_back(std::move(compound));
    return raw;
  }
};

PhysicsWorld::PhysicsWorld(const RobotDescription& robot, const PhysicsSettings& settings)
    : impl_(std::make_unique<Impl>()), num_joints_(robot.num_joints()) {
  Impl& m = *impl_;
  m.robot = robot;
  m.world = std::make_unique<btMultiBodyDynamicsWorld>(&m.dispatcher, &m.broadphase, &m.solver,
                                                        &m.collision_config);
  m.world->setGravity(ToBt(settings.gravity_m_per_s2));
  btContactSolverInfo& info = m.world->getSolverInfo();
  info.m_numIterations = settings.solver_iterations;
  info.m_leastSquaresResidualThreshold = settings.solver_residual_threshold;
  // Determinism (bench/README.md, Physics conventions): sort overlapping pairs by proxy uid.
  m.world->getDispatchInfo().m_deterministicOverlappingPairs = true;

  const int n = robot.num_joints();
  // Fixed base with its frame on the URDF root link frame (bench/README.md, "Robot");
  // base mass and inertia are then irrelevant.
  m.multibody = std::make_unique<btMultiBody>(n, 1.0, btVector3(1, 1, 1), /*fixedBase=*/true,
                                              /*canSleep=*/false);
  btMultiBody& mb = *m.multibody;
  mb.setBaseWorldTransform(btTransform::getIdentity());
  m.body_T_com.push_back(Eigen::Isometry3d::Identity());
  m.object_names.push_back(robot.bodies[0].link);
  m.env_objects.push_back(nullptr);
  m.enabled.push_back(true);
  for (int i = 1; i <= n; ++i) {
    const ChainBody& body = robot.bodies[i];
    Eigen::Vector3d diagonal;
    const Eigen::Isometry3d com_frame = PrincipalFrame(body.mass, &diagonal);
    m.body_T_com.push_back(com_frame);
    m.object_names.push_back(body.link);
    m.env_objects.push_back(nullptr);
    m.enabled.push_back(true);
    // URDF2Bullet's joint parameters (bench/README.md, "Robot") with P the parent's
    // principal frame, C this body's, J the joint origin in the parent body.
    const Eigen::Isometry3d offA = m.body_T_com[i - 1].inverse() * body.parent_T_joint;
    const Eigen::Isometry3d offB = com_frame.inverse();
    const Eigen::Matrix3d rot_parent_to_this = offB.linear() * offA.linear().transpose();
    const Eigen::Vector3d axis = offB.linear() * body.axis;
    const Eigen::Vector3d parent_com_to_pivot = offA.translation();
    const Eigen::Vector3d pivot_to_com = -offB.translation();
    if (body.joint_kind == JointKind::kRevolute) {
      mb.setupRevolute(i - 1, body.mass.mass_kg, ToBt(diagonal), i - 2, ToBt(rot_parent_to_this),
                       ToBt(axis), ToBt(parent_com_to_pivot), ToBt(pivot_to_com), true);
    } else {
      mb.setupPrismatic(i - 1, body.mass.mass_kg, ToBt(diagonal), i - 2,
                        ToBt(rot_parent_to_this), ToBt(axis), ToBt(parent_com_to_pivot),
                        ToBt(pivot_to_com), true);
    }
  }
  mb.finalizeMultiDof();
  for (const Eigen::Isometry3d& body_T_com : m.body_T_com) {
    m.com_T_bodies.push_back(body_T_com.inverse());
  }
  // Bullet's defaults would add velocity-dependent drag (0.04) to every link
  // and let bodies sleep; the bench models joint friction itself.
  mb.setLinearDamping(0.0);
  mb.setAngularDamping(0.0);
  mb.setHasSelfCollision(false);
  mb.setUseGyroTerm(true);
  mb.setCanSleep(false);
  m.world->addMultiBody(&mb);

  for (int i = 0; i <= n; ++i) {
    auto collider = std::make_unique<btMultiBodyLinkCollider>(&mb, i - 1);
    collider->setCollisionShape(m.MakeCompound(robot.bodies[i], m.body_T_com[i].inverse()));
    collider->setContactStiffnessAndDamping(kRigidStiffness, 0.0);
    collider->setFriction(1.0);  // combined friction = product: the box's μ
    collider->setRestitution(0.0);
    collider->setUserIndex(i);
    collider->setActivationState(DISABLE_DEACTIVATION);
    // Broadphase groups (bench/README.md, "Robot"): the links never pair with
    // each other nor with the base (self-collision is off, so such a pair
    // could only be tested and discarded every step); each link pairs with
    // every environment object. The base, fixed like the environment, pairs
    // with nothing.
    if (i == 0) {
      m.world->addCollisionObject(collider.get(), btBroadphaseProxy::StaticFilter,
                                  btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter ^
                                      kRobotLinkFilter);
      mb.setBaseCollider(collider.get());
    } else {
      m.world->addCollisionObject(collider.get(), kRobotLinkFilter,
                                  btBroadphaseProxy::AllFilter ^ kRobotLinkFilter);
      mb.getLink(i - 1).m_collider = collider.get();
    }
    m.link_colliders.push_back(std::move(collider));
  }
  if (settings.joint_limits) {
    for (int i = 1; i <= n; ++i) {
      auto limit = std::make_unique<btMultiBodyJointLimitConstraint>(
          &mb, i - 1, robot.bodies[i].lower, robot.bodies[i].upper);
      m.world->addMultiBodyConstraint(limit.get());
      m.limits.push_back(std::move(limit));
    }
  }
  SetJointState(Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n));
}

PhysicsWorld::~PhysicsWorld() {
  Impl& m = *impl_;
  for (auto& limit : m.limits) m.world->removeMultiBodyConstraint(limit.get());
  for (size_t id = 0; id < m.env_objects.size(); ++id) {
    if (m.env_objects[id] != nullptr && m.enabled[id]) {
      m.world->removeCollisionObject(m.env_objects[id]);
    }
  }
  for (auto& collider : m.link_colliders) m.world->removeCollisionObject(collider.get());
  m.world->removeMultiBody(m.multibody.get());
}

namespace {

void CheckMaterial(const std::string& name, const ContactMaterial& material) {
  if (!(material.stiffness_n_per_m > 0.0) || !(material.damping_n_s_per_m >= 0.0) ||
      !(material.friction_coefficient >= 0.0)) {
    throw InputError("object '" + name +
                     "': contact stiffness must be > 0 N/m, damping >= 0 N·s/m, friction >= 0");
  }
}

}  // namespace

int PhysicsWorld::AddEnvironmentObject(const std::string& name,
                                       std::unique_ptr<btCollisionShape> shape,
                                       const Eigen::Isometry3d& pose,
                                       const ContactMaterial& material, bool kinematic) {
  Impl& m = *impl_;
  CheckMaterial(name, material);
  auto object = std::make_unique<btCollisionObject>();
  object->setCollisionShape(shape.get());
  object->setWorldTransform(ToBt(pose));
  object->setCollisionFlags(object->getCollisionFlags() |
                            (kinematic ? btCollisionObject::CF_KINEMATIC_OBJECT
                                       : btCollisionObject::CF_STATIC_OBJECT));
  object->setContactStiffnessAndDamping(material.stiffness_n_per_m, material.damping_n_s_per_m);
  object->setFriction(material.friction_coefficient);
  object->setRestitution(0.0);
  object->setActivationState(DISABLE_DEACTIVATION);
  const int id = static_cast<int>(m.object_names.size());
  object->setUserIndex(id);
  m.world->addCollisionObject(object.get(), btBroadphaseProxy::StaticFilter,
                              btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
  m.object_names.push_back(name);
  m.env_objects.push_back(object.get());
  m.enabled.push_back(true);
  m.shapes.push_back(std::move(shape));
  m.static_objects.push_back(std::move(object));
  return id;
}

int PhysicsWorld::AddStaticBox(const StaticBox& box) {
  if (!(box.size_m.minCoeff() > 0.0)) {
    throw InputError("static box '" + box.name + "': size must be > 0 m in every axis");
  }
  auto shape = std::make_unique<btBoxShape>(ToBt(Eigen::Vector3d(0.5 * box.size_m)));
  shape->setMargin(kShapeMargin);
  return AddEnvironmentObject(box.name, std::move(shape), box.pose, box.material, false);
}

int PhysicsWorld::AddKinematicCylinder(const std::string& name, double radius_m, double height_m,
                                       const Eigen::Isometry3d& pose,
                                       const ContactMaterial& material) {
  if (!(radius_m > 0.0) || !(height_m > 0.0)) {
    throw InputError("cylinder '" + name + "': radius and height must be > 0 m");
  }
  auto shape = std::make_unique<btCylinderShapeZ>(btVector3(radius_m, radius_m, 0.5 * height_m));
  shape->setMargin(kShapeMargin);
  return AddEnvironmentObject(name, std::move(shape), pose, material, true);
}

btCollisionObject* PhysicsWorld::EnvironmentObject(int object_id) const {
  FB_CHECK(object_id >= 0 && object_id < static_cast<int>(impl_->env_objects.size()) &&
               impl_->env_objects[object_id] != nullptr,
           "object " << object_id << " is not an environment object");
  return impl_->env_objects[object_id];
}

void PhysicsWorld::SetObjectPose(int object_id, const Eigen::Isometry3d& pose) {
  btCollisionObject* object = EnvironmentObject(object_id);
  object->setWorldTransform(ToBt(pose));
  if (impl_->enabled[object_id]) impl_->world->updateSingleAabb(object);
}

void PhysicsWorld::SetObjectEnabled(int object_id, bool enabled) {
  btCollisionObject* object = EnvironmentObject(object_id);
  if (impl_->enabled[object_id] == enabled) return;
  if (enabled) {
    impl_->world->addCollisionObject(object, btBroadphaseProxy::StaticFilter,
                                     btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
  } else {
    impl_->world->removeCollisionObject(object);
  }
  impl_->enabled[object_id] = enabled;
}

bool PhysicsWorld::IsObjectEnabled(int object_id) const {
  FB_CHECK(object_id >= 0 && object_id < static_cast<int>(impl_->enabled.size()), "object id");
  return impl_->enabled[object_id];
}

void PhysicsWorld::ApplyExternalForce(int body, const Eigen::Vector3d& point_world,
                                      const Eigen::Vector3d& force_n) {
  FB_CHECK(body >= 1 && body <= num_joints_, "external force on body " << body);
  btMultiBody& mb = *impl_->multibody;
  const btVector3 com = impl_->link_colliders[body]->getWorldTransform().getOrigin();
  const btVector3 f = ToBt(force_n);
  mb.addLinkForce(body - 1, f);
  mb.addLinkTorque(body - 1, (ToBt(point_world) - com).cross(f));
}

Eigen::Vector3d PhysicsWorld::PointVelocity(int body, const Eigen::Vector3d& point_world) const {
  FB_CHECK(body >= 1 && body <= num_joints_, "point velocity of body " << body);
  const Impl& m = *impl_;
  m.omega.resize(num_joints_ + 1);
  m.vel.resize(num_joints_ + 1);
  m.multibody->compTreeLinkVelocities(m.omega.data(), m.vel.data());
  const std::vector<btVector3>& omega = m.omega;
  const std::vector<btVector3>& vel = m.vel;
  // compTreeLinkVelocities gives each link's COM velocities in its own frame.
  const btTransform& world_T_com = m.link_colliders[body]->getWorldTransform();
  const btVector3 w = world_T_com.getBasis() * omega[body];
  const btVector3 v = world_T_com.getBasis() * vel[body];
  return FromBt(v + w.cross(ToBt(point_world) - world_T_com.getOrigin()));
}

const std::string& PhysicsWorld::ObjectName(int object_id) const {
  FB_CHECK(object_id >= 0 && object_id < static_cast<int>(impl_->object_names.size()),
           "object id " << object_id);
  return impl_->object_names[object_id];
}

void PhysicsWorld::SetJointState(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  FB_CHECK(q.size() == num_joints_ && dq.size() == num_joints_, "joint state size");
  btMultiBody& mb = *impl_->multibody;
  for (int i = 0; i < num_joints_; ++i) {
    mb.setJointPos(i, q(i));
    mb.setJointVel(i, dq(i));
  }
  mb.forwardKinematics(impl_->scratch_q, impl_->scratch_v3);
  mb.updateCollisionObjectWorldTransforms(impl_->scratch_q, impl_->scratch_v3);
}

Eigen::VectorXd PhysicsWorld::JointPositions() const {
  Eigen::VectorXd q(num_joints_);
  for (int i = 0; i < num_joints_; ++i) q(i) = impl_->multibody->getJointPos(i);
  return q;
}

Eigen::VectorXd PhysicsWorld::JointVelocities() const {
  Eigen::VectorXd dq(num_joints_);
  for (int i = 0; i < num_joints_; ++i) dq(i) = impl_->multibody->getJointVel(i);
  return dq;
}

void PhysicsWorld::Step(const Eigen::VectorXd& joint_torque, double dt_s) {
  Impl& m = *impl_;
  FB_CHECK(joint_torque.size() == num_joints_, "torque size");
  FB_CHECK(dt_s > 0.0, "dt must be positive");
  for (int i = 0; i < num_joints_; ++i) m.multibody->addJointTorque(i, joint_torque(i));
  // maxSubSteps = 0: exactly one internal step of dt_s (bench/README.md, "Step").
  m.world->stepSimulation(dt_s, 0, dt_s);

  contacts_.clear();
  const int manifolds = m.dispatcher.getNumManifolds();
  for (int k = 0; k < manifolds; ++k) {
    const btPersistentManifold* manifold = m.dispatcher.getManifoldByIndexInternal(k);
    const int a = manifold->getBody0()->getUserIndex();
    const int b = manifold->getBody1()->getUserIndex();
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& pt = manifold->getContactPoint(p);
      // The solver applies +impulse along the normal (which points from B to
      // A) and along each friction direction to body A.
      const btVector3 impulse = pt.getAppliedImpulse() * pt.m_normalWorldOnB +
                                pt.m_appliedImpulseLateral1 * pt.m_lateralFrictionDir1 +
                                pt.m_appliedImpulseLateral2 * pt.m_lateralFrictionDir2;
      ContactPoint c;
      c.object_a = a;
      c.object_b = b;
      c.position_m = 0.5 * (FromBt(pt.getPositionWorldOnA()) + FromBt(pt.getPositionWorldOnB()));
      c.force_on_a_n = FromBt(impulse) / dt_s;
      c.penetration_m = -pt.getDistance();
      contacts_.push_back(c);
    }
  }
}

PhysicsWorld::Frame PhysicsWorld::FrameOf(const std::string& frame) const {
  const auto& [body, body_T_frame] = impl_->robot.Frame(frame);
  return Frame{body, body_T_frame};
}

Eigen::Isometry3d PhysicsWorld::FramePose(const Frame& frame) const {
  const Impl& m = *impl_;
  if (frame.body == 0) return frame.body_T_frame;
  // Each link collider sits on its link's principal (COM) frame and is
  // updated by every step and by SetJointState.
  const Eigen::Isometry3d world_T_com = FromBt(m.link_colliders[frame.body]->getWorldTransform());
  return world_T_com * m.com_T_bodies[frame.body] * frame.body_T_frame;
}

Eigen::Isometry3d PhysicsWorld::FramePose(const std::string& frame) const {
  return FramePose(FrameOf(frame));
}

double PhysicsWorld::KineticEnergy() const {
  const Impl& m = *impl_;
  std::vector<btVector3>& omega = m.omega;
  std::vector<btVector3>& vel = m.vel;
  omega.resize(num_joints_ + 1);
  vel.resize(num_joints_ + 1);
  m.multibody->compTreeLinkVelocities(omega.data(), vel.data());
  double energy = 0.0;
  for (int i = 0; i < num_joints_; ++i) {
    const btVector3& inertia = m.multibody->getLinkInertia(i);
    const btVector3& w = omega[i + 1];
    energy += 0.5 * m.multibody->getLinkMass(i) * vel[i + 1].length2() +
              0.5 * (inertia.x() * w.x() * w.x() + inertia.y() * w.y() * w.y() +
                     inertia.z() * w.z() * w.z());
  }
  return energy;
}

double PhysicsWorld::PotentialEnergy() const {
  const Impl& m = *impl_;
  const btVector3 g = m.world->getGravity();
  double energy = 0.0;
  for (int i = 0; i < num_joints_; ++i) {
    const btVector3 com = m.multibody->localPosToWorld(i, btVector3(0, 0, 0));
    energy -= m.multibody->getLinkMass(i) * g.dot(com);
  }
  return energy;
}

Eigen::MatrixXd PhysicsWorld::InverseMassMatrix() const {
  const Impl& m = *impl_;
  btMultiBody& mb = *m.multibody;
  const int n = num_joints_;
  // dt = 0: computes the articulated inertias without changing velocities.
  mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, m.scratch_r, m.scratch_v,
                                                          m.scratch_m, false, false, false);
  Eigen::MatrixXd minv(n, n);
  std::vector<btScalar> force(6 + n), out(6 + n);
  for (int j = 0; j < n; ++j) {
    std::fill(force.begin(), force.end(), 0.0);
    force[6 + j] = 1.0;
    mb.calcAccelerationDeltasMultiDof(force.data(), out.data(), m.scratch_r, m.scratch_v);
    for (int i = 0; i < n; ++i) minv(i, j) = out[6 + i];
  }
  return minv;
}

namespace {

int FindCapsule(const RobotDescription& robot, int body, const std::string& shape_name) {
  FB_CHECK(body >= 1 && body < static_cast<int>(robot.bodies.size()), "capsule on body " << body);
  const std::vector<CollisionShape>& shapes = robot.bodies[body].shapes;
  for (size_t k = 0; k < shapes.size(); ++k) {
    if (shapes[k].name == shape_name && shapes[k].kind == CollisionShape::Kind::kCapsule) {
      return static_cast<int>(k);
    }
  }
  FB_CHECK(false, "body " << body << " has no capsule collision shape '" << shape_name << "'");
  return -1;
}

}  // namespace

double PhysicsWorld::CapsuleLength(int body, const std::string& shape_name) const {
  return impl_->robot.bodies[body].shapes[FindCapsule(impl_->robot, body, shape_name)].length_m;
}

void PhysicsWorld::ShortenCapsule(int body, const std::string& shape_name, double length_m) {
  Impl& m = *impl_;
  const int k = FindCapsule(m.robot, body, shape_name);
  CollisionShape& s = m.robot.bodies[body].shapes[k];
  FB_CHECK(length_m > 0.0 && length_m <= s.length_m,
           "shorten capsule '" << shape_name << "' (" << s.length_m << " m) by " << length_m
                               << " m");
  // The end farther from the body origin is the tip; the other end stays.
  const Eigen::Vector3d axis = s.pose.linear().col(2);
  const Eigen::Vector3d centre = s.pose.translation();
  const Eigen::Vector3d tip_dir =
      (centre + 0.5 * s.length_m * axis).norm() >= (centre - 0.5 * s.length_m * axis).norm() ? axis
                                                                                              : -axis;
  s.length_m -= length_m;
  s.pose.translation() = centre - 0.5 * length_m * tip_dir;
  btMultiBodyLinkCollider* collider = m.link_colliders[body].get();
  auto* compound = static_cast<btCompoundShape*>(collider->getCollisionShape());
  // MakeCompound added the body's shapes in order: child k is shape k.
  auto* capsule = static_cast<btCapsuleShapeZ*>(compound->getChildShape(k));
  // btCapsuleShapeZ's implicit dimensions are (radius, radius, half height).
  capsule->setImplicitShapeDimensions(btVector3(s.radius_m, s.radius_m, 0.5 * s.length_m));
  compound->updateChildTransform(k, ToBt(m.body_T_com[body].inverse() * s.pose), true);
  m.world->updateSingleAabb(collider);
  // The manifolds of the body's pairs hold contact points on the old shape
  // (a point on the lost tip would keep pushing): drop them; the next step's
  // narrowphase builds them from the new shape.
  m.world->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(
      collider->getBroadphaseHandle(), &m.dispatcher);
}

btMultiBody* PhysicsWorld::multibody() const { return impl_->multibody.get(); }
btMultiBodyDynamicsWorld* PhysicsWorld::dynamics_world() const { return impl_->world.get(); }

}  // namespace faultbench
