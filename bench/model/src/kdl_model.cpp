#include "faultbench/model/kdl_model.h"

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "faultbench/common/error.h"

namespace faultbench {
namespace {

KDL::Vector ToKdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

KDL::Frame ToKdl(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0),
                                  r(2, 1), r(2, 2)),
                    ToKdl(t.translation()));
}

Eigen::Isometry3d FromKdl(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    t.translation()(i) = f.p(i);
    for (int j = 0; j < 3; ++j) t.linear()(i, j) = f.M(i, j);
  }
  return t;
}

// One KDL segment per merged body. A URDF joint at origin O (in the parent
// body frame) with axis a (in the joint frame) becomes a KDL joint through
// O.p along O.R·a, followed by the fixed tip O: pose(q) = Rot(O.R a, q) about
// O.p, times O = O · Rot(a, q), which is the URDF convention.
KDL::Chain BuildChain(const RobotDescription& robot, const std::string& tip_frame) {
  if (robot.num_joints() != kNumJoints) {
    throw InputError(robot.source.string() + ": expected " + std::to_string(kNumJoints) +
                     " actuated joints from the base, got " + std::to_string(robot.num_joints()));
  }
  const auto& [tip_body, body_T_tip] = robot.Frame(tip_frame);
  if (tip_body != robot.num_joints()) {
    throw InputError(robot.source.string() + ": frame '" + tip_frame +
                     "' must ride on the last actuated link '" + robot.bodies.back().link + "'");
  }
  KDL::Chain chain;
  for (int i = 1; i <= robot.num_joints(); ++i) {
    const ChainBody& body = robot.bodies[i];
    const KDL::Frame origin = ToKdl(body.parent_T_joint);
    const KDL::Joint::JointType type =
        body.joint_kind == JointKind::kRevolute ? KDL::Joint::RotAxis : KDL::Joint::TransAxis;
    const KDL::Joint joint(body.joint, origin.p, origin.M * ToKdl(body.axis), type);
    const Eigen::Matrix3d& I = body.mass.inertia_kg_m2;
    const KDL::RigidBodyInertia inertia(
        body.mass.mass_kg, ToKdl(body.mass.com_m),
        KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
    chain.addSegment(KDL::Segment(body.link, joint, origin, inertia));
  }
  chain.addSegment(KDL::Segment(tip_frame, KDL::Joint(KDL::Joint::Fixed), ToKdl(body_T_tip)));
  return chain;
}

}  // namespace

struct KdlModel::Impl {
  Impl(const RobotDescription& robot, const std::string& tip, const Eigen::Vector3d& g)
      : chain(BuildChain(robot, tip)),
        fk(chain),
        jac_solver(chain),
        dyn(chain, ToKdl(g)),
        q(kNumJoints),
        dq(kNumJoints),
        jac(kNumJoints),
        mass(kNumJoints),
        coriolis(kNumJoints),
        gravity(kNumJoints) {}

  void Load(const Vector7& q_in) {
    for (int i = 0; i < kNumJoints; ++i) q(i) = q_in(i);
  }

  KDL::Chain chain;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac_solver;
  KDL::ChainDynParam dyn;
  KDL::JntArray q, dq;
  KDL::Jacobian jac;
  KDL::JntSpaceInertiaMatrix mass;
  KDL::JntArray coriolis, gravity;
  KDL::Frame frame;
};

KdlModel::KdlModel(const RobotDescription& robot, const std::string& tip_frame,
                   const Eigen::Vector3d& gravity_O)
    : impl_(std::make_unique<Impl>(robot, tip_frame, gravity_O)) {}

KdlModel::~KdlModel() = default;

void KdlModel::Compute(const Vector7& q, const Vector7& dq, RobotModel* out) {
  Impl& m = *impl_;
  m.Load(q);
  for (int i = 0; i < kNumJoints; ++i) m.dq(i) = dq(i);
  FB_CHECK(m.fk.JntToCart(m.q, m.frame) >= 0, "KDL forward kinematics failed");
  FB_CHECK(m.jac_solver.JntToJac(m.q, m.jac) >= 0, "KDL Jacobian failed");
  FB_CHECK(m.dyn.JntToMass(m.q, m.mass) >= 0, "KDL mass matrix failed");
  FB_CHECK(m.dyn.JntToCoriolis(m.q, m.dq, m.coriolis) >= 0, "KDL Coriolis failed");
  FB_CHECK(m.dyn.JntToGravity(m.q, m.gravity) >= 0, "KDL gravity failed");
  out->O_T_EE = FromKdl(m.frame);
  out->O_J_EE = m.jac.data;
  out->mass = m.mass.data;
  out->coriolis = m.coriolis.data;
  out->gravity = m.gravity.data;
}

Eigen::Isometry3d KdlModel::ForwardKinematics(const Vector7& q) {
  impl_->Load(q);
  FB_CHECK(impl_->fk.JntToCart(impl_->q, impl_->frame) >= 0, "KDL forward kinematics failed");
  return FromKdl(impl_->frame);
}

std::optional<Vector7> KdlModel::InverseKinematics(const Eigen::Isometry3d& O_T_target,
                                                   const Vector7& seed) {
  // Damped least squares (Levenberg-Marquardt with a fixed small damping) on
  // the pose error [p_target - p; log(R_target Rᵀ)], using the geometric
  // Jacobian. Deterministic: fixed iteration rule, no randomness.
  constexpr double kDamping = 1e-4;
  constexpr int kMaxIterations = 500;
  Vector7 q = seed;
  RobotModel m;
  for (int it = 0; it < kMaxIterations; ++it) {
    Compute(q, Vector7::Zero(), &m);
    Vector6 error;
    error.head<3>() = O_T_target.translation() - m.O_T_EE.translation();
    const Eigen::AngleAxisd rot(O_T_target.linear() * m.O_T_EE.linear().transpose());
    error.tail<3>() = rot.axis() * rot.angle();
    if (error.head<3>().norm() < 1e-12 && error.tail<3>().norm() < 1e-12) return q;
    const Matrix6 jjt = m.O_J_EE * m.O_J_EE.transpose() + kDamping * kDamping * Matrix6::Identity();
    q += m.O_J_EE.transpose() * jjt.ldlt().solve(error);
  }
  return std::nullopt;
}

}  // namespace faultbench
