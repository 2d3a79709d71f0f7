#include "faultbench/model/kdl_model.h"

#include <array>
#include <limits>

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
        ns(chain.getNrOfSegments()),
        ag_gravity(-KDL::Twist(ToKdl(g), KDL::Vector::Zero())),
        fk(chain),
        jac_solver(chain),
        dyn(chain, ToKdl(g)),
        q(kNumJoints),
        dq(kNumJoints),
        jac(kNumJoints),
        mass(kNumJoints),
        coriolis(kNumJoints),
        gravity(kNumJoints) {
    FB_CHECK(ns == kNumJoints + 1, "KDL chain has " << ns << " segments, expected "
                                                    << kNumJoints + 1);
    for (unsigned int i = 0; i < ns; ++i) {
      const bool fixed = chain.getSegment(i).getJoint().getType() == KDL::Joint::Fixed;
      FB_CHECK(fixed == (i == ns - 1), "KDL segment " << i << ": only the tip may be fixed");
    }
  }

  void Load(const Vector7& q_in) {
    for (int i = 0; i < kNumJoints; ++i) q(i) = q_in(i);
  }

  // The fused pass: every segment pose and joint twist is evaluated once and
  // shared by the forward kinematics, the Jacobian and the two Newton-Euler
  // sweeps run side by side (C·q̇ without gravity, g with q̇ = 0). Each
  // quantity is formed with the same KDL operations in the same order as
  // ChainFkSolverPos_recursive, ChainJntToJacSolver and ChainIdSolver_RNE
  // form it, leaving out only terms that are exactly zero (q̈ = 0, joint
  // rotor inertia times q̈, no external wrench, q̇ = 0 in the gravity sweep),
  // so the results are bit-identical to ComputeWithSeparateSolvers
  // (kdl_fused_pass_test compares the bits, signed zeros included). M(q)
  // is KDL's composite-rigid-body pass on rigid-body rather than
  // articulated-body inertias (see the end of Fused): equal to the last bits,
  // not bit-identical. With `dynamics` false only the pose and the Jacobian
  // are computed (for the IK).
  void Fused(const Vector7& q_in, const Vector7& dq_in, bool dynamics, bool with_coriolis,
             RobotModel* out);

  KDL::Chain chain;
  unsigned int ns;
  KDL::Twist ag_gravity;
  // Per segment (joints 1-7, then the fixed tip): scratch of the fused pass.
  std::array<KDL::Frame, kNumJoints + 1> X;
  std::array<KDL::Twist, kNumJoints + 1> S, vj, v, a_c, a_g;
  std::array<KDL::Wrench, kNumJoints + 1> f_c, f_g;
  std::array<KDL::RigidBodyInertia, kNumJoints + 1> Ic;
  // The separate KDL solvers: the reference the fused pass is checked against.
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac_solver;
  KDL::ChainDynParam dyn;
  KDL::JntArray q, dq;
  KDL::Jacobian jac;
  KDL::JntSpaceInertiaMatrix mass;
  KDL::JntArray coriolis, gravity;
  KDL::Frame frame;
};

void KdlModel::Impl::Fused(const Vector7& q_in, const Vector7& dq_in, bool dynamics,
                           bool with_coriolis, RobotModel* out) {
  const int nj = kNumJoints;
  const KDL::Twist zero_twist = KDL::Twist::Zero();
  // Root to leaf: segment poses, unit twists, FK and the Jacobian columns
  // (ChainJntToJacSolver: each new segment moves the reference point of the
  // columns filled so far to its tip; the others are still zero there), and
  // the velocity and acceleration sweeps of the two Newton-Euler passes.
  KDL::Frame T_tmp = KDL::Frame::Identity();
  int j = 0;
  for (unsigned int i = 0; i < ns; ++i) {
    const KDL::Segment& segment = chain.getSegment(i);
    const bool moving = segment.getJoint().getType() != KDL::Joint::Fixed;
    const double q_ = moving ? q_in(j) : 0.0;
    const double qdot_ = moving ? dq_in(j) : 0.0;
    X[i] = segment.pose(q_);
    const KDL::Twist unit = segment.twist(q_, 1.0);
    const KDL::Frame total = T_tmp * X[i];
    const KDL::Vector base_ab = total.p - T_tmp.p;
    for (int k = 0; k < j; ++k) {
      KDL::Twist column(KDL::Vector(out->O_J_EE(0, k), out->O_J_EE(1, k), out->O_J_EE(2, k)),
                        KDL::Vector(out->O_J_EE(3, k), out->O_J_EE(4, k), out->O_J_EE(5, k)));
      column = column.RefPoint(base_ab);
      for (int r = 0; r < 6; ++r) out->O_J_EE(r, k) = column(r);
    }
    if (moving) {
      const KDL::Twist t_tmp = T_tmp.M * unit;
      for (int r = 0; r < 6; ++r) out->O_J_EE(r, j) = t_tmp(r);
    }
    T_tmp = total;
    if (dynamics) {
      S[i] = X[i].M.Inverse(unit);
      const KDL::RigidBodyInertia& inertia = segment.getInertia();
      // Coriolis sweep (no gravity, q̈ = 0) and gravity sweep (q̇ = 0, q̈ = 0),
      // term by term as ChainIdSolver_RNE::CartToJnt.
      if (with_coriolis) {
        vj[i] = X[i].M.Inverse(segment.twist(q_, qdot_));
        if (i == 0) {
          v[i] = vj[i];
          a_c[i] = X[i].Inverse(zero_twist) + v[i] * vj[i];
        } else {
          v[i] = X[i].Inverse(v[i - 1]) + vj[i];
          a_c[i] = X[i].Inverse(a_c[i - 1]) + v[i] * vj[i];
        }
        f_c[i] = inertia * a_c[i] + v[i] * (inertia * v[i]);
      }
      a_g[i] = i == 0 ? X[i].Inverse(ag_gravity) : X[i].Inverse(a_g[i - 1]);
      f_g[i] = inertia * a_g[i];
    }
    if (moving) ++j;
  }
  out->O_T_EE = FromKdl(T_tmp);
  if (!dynamics) return;
  // Leaf to root: the two force sweeps (ChainIdSolver_RNE).
  int k = nj - 1;
  for (int i = static_cast<int>(ns) - 1; i >= 0; --i) {
    const KDL::Joint& joint = chain.getSegment(i).getJoint();
    if (joint.getType() != KDL::Joint::Fixed) {
      out->coriolis(k) =
          with_coriolis ? KDL::dot(S[i], f_c[i]) : std::numeric_limits<double>::quiet_NaN();
      out->gravity(k) = KDL::dot(S[i], f_g[i]);
    }
    if (i != 0) {
      if (with_coriolis) f_c[i - 1] = f_c[i - 1] + X[i] * f_c[i];
      f_g[i - 1] = f_g[i - 1] + X[i] * f_g[i];
    }
    if (joint.getType() != KDL::Joint::Fixed) --k;
  }
  // M(q): the composite-rigid-body pass of ChainDynParam::JntToMass, step
  // for step and in its order, on this pass's segment poses and unit twists,
  // with one difference: the composite inertias are KDL::RigidBodyInertia
  // (mass, first moment, rotational inertia; a sum of rigid bodies is a
  // rigid body) where KDL carries a general 6x6 ArticulatedBodyInertia. The
  // same quantity in half the instructions; it equals KDL's to the last
  // bits (kdl_fused_pass_test: within 1e-13 of |M|, exactly symmetric).
  for (unsigned int i = 0; i < ns; ++i) Ic[i] = chain.getSegment(i).getInertia();
  k = nj - 1;
  for (int i = static_cast<int>(ns) - 1; i >= 0; --i) {
    if (i != 0) Ic[i - 1] = Ic[i - 1] + X[i] * Ic[i];
    const KDL::Joint& joint = chain.getSegment(i).getJoint();
    if (joint.getType() == KDL::Joint::Fixed) continue;
    KDL::Wrench F = Ic[i] * S[i];
    out->mass(k, k) = KDL::dot(S[i], F) + joint.getInertia();
    int column = k;
    for (int l = i; l != 0;) {
      F = X[l] * F;
      --l;
      if (chain.getSegment(l).getJoint().getType() != KDL::Joint::Fixed) {
        --column;
        out->mass(k, column) = KDL::dot(F, S[l]);
        out->mass(column, k) = out->mass(k, column);
      }
    }
    --k;
  }
}

KdlModel::KdlModel(const RobotDescription& robot, const std::string& tip_frame,
                   const Eigen::Vector3d& gravity_O)
    : impl_(std::make_unique<Impl>(robot, tip_frame, gravity_O)) {}

KdlModel::~KdlModel() = default;

void KdlModel::Compute(const Vector7& q, const Vector7& dq, RobotModel* out, bool coriolis) {
  impl_->Fused(q, dq, /*dynamics=*/true, coriolis, out);
}

void KdlModel::ComputeWithSeparateSolvers(const Vector7& q, const Vector7& dq,
                                          RobotModel* out) {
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
    impl_->Fused(q, Vector7::Zero(), /*dynamics=*/false, /*coriolis=*/false, &m);  // pose and Jacobian only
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
