// KdlModel's fused pass against two references computed another way:
// KDL's five separate solvers (bit for bit; M to rounding), and the mechanics of the chain
// from an independent forward kinematics of the RobotDescription written here
// with Eigen (potential and kinetic energy, finite differences).
#include "faultbench/model/kdl_model.h"

#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "faultbench/model/robot_description.h"

namespace faultbench {
namespace {

const Eigen::Vector3d kGravity_m_per_s2(0.0, 0.0, -9.81);

RobotDescription Panda() {
  return LoadRobotDescription(
      std::filesystem::path(FAULTBENCH_SOURCE_DIR) / "urdf" / "panda_drill.urdf", "panda_link0");
}

// Pose of every body (1..n) in the base frame, straight from the URDF
// joint origins and axes: T_i = T_{i-1} · origin_i · Rot(axis_i, q_i).
std::vector<Eigen::Isometry3d> BodyPoses(const RobotDescription& robot, const Vector7& q) {
  std::vector<Eigen::Isometry3d> poses(robot.bodies.size(), Eigen::Isometry3d::Identity());
  for (size_t i = 1; i < robot.bodies.size(); ++i) {
    const ChainBody& body = robot.bodies[i];
    Eigen::Isometry3d joint = Eigen::Isometry3d::Identity();
    if (body.joint_kind == JointKind::kRevolute) {
      joint.linear() = Eigen::AngleAxisd(q(static_cast<int>(i) - 1), body.axis).toRotationMatrix();
    } else {
      joint.translation() = body.axis * q(static_cast<int>(i) - 1);
    }
    poses[i] = poses[i - 1] * body.parent_T_joint * joint;
  }
  return poses;
}

// V(q) = -Σ m_i gᵀ p_com,i: the potential energy of the chain in gravity.
double PotentialEnergy(const RobotDescription& robot, const Vector7& q) {
  const std::vector<Eigen::Isometry3d> poses = BodyPoses(robot, q);
  double v = 0.0;
  for (size_t i = 1; i < robot.bodies.size(); ++i) {
    v -= robot.bodies[i].mass.mass_kg * kGravity_m_per_s2.dot(poses[i] * robot.bodies[i].mass.com_m);
  }
  return v;
}

// T(q, q̇) = Σ ½ m_i |v_com,i|² + ½ ω_iᵀ (R_i I_i R_iᵀ) ω_i with the body
// velocities from central differences of the poses along q̇ (step h in time).
double KineticEnergy(const RobotDescription& robot, const Vector7& q, const Vector7& dq) {
  const double h = 1e-6;
  const std::vector<Eigen::Isometry3d> plus = BodyPoses(robot, q + h * dq);
  const std::vector<Eigen::Isometry3d> minus = BodyPoses(robot, q - h * dq);
  const std::vector<Eigen::Isometry3d> mid = BodyPoses(robot, q);
  double t = 0.0;
  for (size_t i = 1; i < robot.bodies.size(); ++i) {
    const MassProperties& m = robot.bodies[i].mass;
    const Eigen::Vector3d v = (plus[i] * m.com_m - minus[i] * m.com_m) / (2.0 * h);
    const Eigen::AngleAxisd turn(plus[i].linear() * minus[i].linear().transpose());
    const Eigen::Vector3d w = turn.axis() * turn.angle() / (2.0 * h);
    const Eigen::Matrix3d inertia_O = mid[i].linear() * m.inertia_kg_m2 * mid[i].linear().transpose();
    t += 0.5 * m.mass_kg * v.squaredNorm() + 0.5 * w.dot(inertia_O * w);
  }
  return t;
}

Vector7 RandomWithinLimits(const RobotDescription& robot, std::mt19937_64& rng) {
  Vector7 q;
  for (int j = 0; j < kNumJoints; ++j) {
    const ChainBody& b = robot.bodies[j + 1];
    q(j) = std::uniform_real_distribution<double>(b.lower, b.upper)(rng);
  }
  return q;
}

Vector7 RandomVelocity(std::mt19937_64& rng, double max_rad_per_s) {
  Vector7 dq;
  for (int j = 0; j < kNumJoints; ++j) {
    dq(j) = std::uniform_real_distribution<double>(-max_rad_per_s, max_rad_per_s)(rng);
  }
  return dq;
}

template <typename Derived>
bool SameBits(const Eigen::MatrixBase<Derived>& a, const Eigen::MatrixBase<Derived>& b) {
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    for (Eigen::Index c = 0; c < a.cols(); ++c) {
      const double x = a(r, c), y = b(r, c);
      if (std::memcmp(&x, &y, sizeof(double)) != 0) return false;
    }
  }
  return true;
}

TEST(KdlFusedPass, PoseJacobianCoriolisAndGravityAreBitIdenticalToKdlsSeparateSolvers) {
  const RobotDescription robot = Panda();
  KdlModel fused(robot, "tcp", kGravity_m_per_s2);
  KdlModel separate(robot, "tcp", kGravity_m_per_s2);
  std::mt19937_64 rng(12);
  for (int n = 0; n < 500; ++n) {
    const Vector7 q = RandomWithinLimits(robot, rng);
    // Every 5th state at rest: the Newton-Euler sweeps then see exact zeros.
    const Vector7 dq = n % 5 == 0 ? Vector7::Zero() : RandomVelocity(rng, 2.5);
    RobotModel a, b;
    fused.Compute(q, dq, &a);
    separate.ComputeWithSeparateSolvers(q, dq, &b);
    ASSERT_TRUE(SameBits(a.O_T_EE.matrix(), b.O_T_EE.matrix())) << "state " << n;
    ASSERT_TRUE(SameBits(a.O_J_EE, b.O_J_EE)) << "state " << n;
    ASSERT_TRUE(SameBits(a.coriolis, b.coriolis)) << "state " << n;
    ASSERT_TRUE(SameBits(a.gravity, b.gravity)) << "state " << n;
  }
}

// M(q) of the fused pass (rigid-body composite inertias) against KDL's own
// ChainDynParam::JntToMass (articulated-body inertias): the same algorithm
// on another representation, so equal to rounding. The bound, 1e-13 of the
// largest entry, is about 500 times the double epsilon: a wrong term (a
// missing joint inertia, a composite taken one segment short, a transposed
// coupling) is off by 1e-4 of |M| or more.
TEST(KdlFusedPass, MassMatrixEqualsKdlsJntToMassToRoundingAndIsExactlySymmetric) {
  const RobotDescription robot = Panda();
  KdlModel fused(robot, "tcp", kGravity_m_per_s2);
  KdlModel separate(robot, "tcp", kGravity_m_per_s2);
  std::mt19937_64 rng(21);
  double worst = 0.0;
  for (int n = 0; n < 500; ++n) {
    const Vector7 q = RandomWithinLimits(robot, rng);
    RobotModel a, b;
    fused.Compute(q, RandomVelocity(rng, 2.5), &a);
    separate.ComputeWithSeparateSolvers(q, Vector7::Zero(), &b);
    const double scale = b.mass.cwiseAbs().maxCoeff();
    const double error = (a.mass - b.mass).cwiseAbs().maxCoeff() / scale;
    worst = std::max(worst, error);
    ASSERT_LT(error, 1e-13) << "state " << n << "\n" << a.mass << "\n" << b.mass;
    ASSERT_TRUE(SameBits(a.mass, Matrix7(a.mass.transpose()))) << "state " << n;
  }
  std::printf("largest |M_fused - M_kdl| / max|M| over 500 states: %.2e\n", worst);
}

// Without the Coriolis sweep (a controller that does not read C·q̇) every
// other field keeps its bits and C·q̇ is NaN, never a stale or zero value.
TEST(KdlFusedPass, SkippingCoriolisChangesNoOtherBitAndLeavesNaN) {
  const RobotDescription robot = Panda();
  KdlModel with(robot, "tcp", kGravity_m_per_s2);
  KdlModel without(robot, "tcp", kGravity_m_per_s2);
  std::mt19937_64 rng(5);
  for (int n = 0; n < 200; ++n) {
    const Vector7 q = RandomWithinLimits(robot, rng);
    const Vector7 dq = RandomVelocity(rng, 2.5);
    RobotModel a, b;
    with.Compute(q, dq, &a);
    without.Compute(q, dq, &b, /*coriolis=*/false);
    ASSERT_TRUE(SameBits(a.O_T_EE.matrix(), b.O_T_EE.matrix())) << "state " << n;
    ASSERT_TRUE(SameBits(a.O_J_EE, b.O_J_EE)) << "state " << n;
    ASSERT_TRUE(SameBits(a.mass, b.mass)) << "state " << n;
    ASSERT_TRUE(SameBits(a.gravity, b.gravity)) << "state " << n;
    ASSERT_TRUE(a.coriolis.allFinite()) << "state " << n;
    ASSERT_TRUE(b.coriolis.array().isNaN().all()) << "state " << n << ": " << b.coriolis.transpose();
    // The same instance switches back and forth without residue.
    without.Compute(q, dq, &b);
    ASSERT_TRUE(SameBits(a.coriolis, b.coriolis)) << "state " << n;
  }
}

TEST(KdlFusedPass, OneInstanceGivesTheSameResultsInAnyCallOrder) {
  // The fused pass keeps per-segment scratch; interleaving it with the
  // separate solvers and with IK on the same instance changes nothing.
  const RobotDescription robot = Panda();
  KdlModel model(robot, "tcp", kGravity_m_per_s2);
  KdlModel fresh(robot, "tcp", kGravity_m_per_s2);
  std::mt19937_64 rng(7);
  for (int n = 0; n < 50; ++n) {
    const Vector7 q = RandomWithinLimits(robot, rng);
    const Vector7 dq = RandomVelocity(rng, 1.0);
    RobotModel scratch, a, b;
    model.ComputeWithSeparateSolvers(RandomWithinLimits(robot, rng), dq, &scratch);
    model.ForwardKinematics(RandomWithinLimits(robot, rng));
    model.Compute(q, dq, &a);
    fresh.ComputeWithSeparateSolvers(q, dq, &b);
    RobotModel c;
    fresh.Compute(q, dq, &c);
    ASSERT_TRUE(SameBits(a.mass, c.mass));
    ASSERT_TRUE(SameBits(a.O_J_EE, b.O_J_EE));
    ASSERT_TRUE(SameBits(a.gravity, b.gravity));
    ASSERT_TRUE(SameBits(a.coriolis, b.coriolis));
  }
}

TEST(KdlFusedPass, PoseAndJacobianMatchAnIndependentForwardKinematics) {
  const RobotDescription robot = Panda();
  KdlModel model(robot, "tcp", kGravity_m_per_s2);
  const Eigen::Isometry3d body_T_tcp = robot.Frame("tcp").second;
  std::mt19937_64 rng(3);
  for (int n = 0; n < 100; ++n) {
    const Vector7 q = RandomWithinLimits(robot, rng);
    RobotModel m;
    model.Compute(q, Vector7::Zero(), &m);
    const Eigen::Isometry3d tcp = BodyPoses(robot, q).back() * body_T_tcp;
    EXPECT_LT((m.O_T_EE.matrix() - tcp.matrix()).cwiseAbs().maxCoeff(), 1e-12);
    // Column j of J is the TCP twist per unit q̇_j: central differences.
    const double h = 1e-6;
    for (int j = 0; j < kNumJoints; ++j) {
      const Vector7 e = Vector7::Unit(j);
      const Eigen::Isometry3d p = BodyPoses(robot, q + h * e).back() * body_T_tcp;
      const Eigen::Isometry3d mi = BodyPoses(robot, q - h * e).back() * body_T_tcp;
      Vector6 twist;
      twist.head<3>() = (p.translation() - mi.translation()) / (2.0 * h);
      const Eigen::AngleAxisd turn(p.linear() * mi.linear().transpose());
      twist.tail<3>() = turn.axis() * turn.angle() / (2.0 * h);
      EXPECT_LT((m.O_J_EE.col(j) - twist).cwiseAbs().maxCoeff(), 1e-8) << "column " << j;
    }
  }
}

TEST(KdlFusedPass, GravityIsTheGradientOfThePotentialEnergy) {
  const RobotDescription robot = Panda();
  KdlModel model(robot, "tcp", kGravity_m_per_s2);
  std::mt19937_64 rng(5);
  for (int n = 0; n < 100; ++n) {
    const Vector7 q = RandomWithinLimits(robot, rng);
    RobotModel m;
    model.Compute(q, RandomVelocity(rng, 2.0), &m);  // g(q) does not depend on q̇
    const double h = 1e-6;
    for (int j = 0; j < kNumJoints; ++j) {
      const Vector7 e = Vector7::Unit(j);
      const double dv_dq =
          (PotentialEnergy(robot, q + h * e) - PotentialEnergy(robot, q - h * e)) / (2.0 * h);
      EXPECT_NEAR(m.gravity(j), dv_dq, 1e-7) << "joint " << j + 1;
    }
  }
}

TEST(KdlFusedPass, MassMatrixGivesTheKineticEnergy) {
  const RobotDescription robot = Panda();
  KdlModel model(robot, "tcp", kGravity_m_per_s2);
  std::mt19937_64 rng(9);
  for (int n = 0; n < 100; ++n) {
    const Vector7 q = RandomWithinLimits(robot, rng);
    RobotModel m;
    model.Compute(q, Vector7::Zero(), &m);
    for (int k = 0; k < 7; ++k) {  // ½q̇ᵀMq̇ along random directions fixes all of M
      const Vector7 dq = RandomVelocity(rng, 1.5);
      const double t = KineticEnergy(robot, q, dq);
      EXPECT_NEAR(0.5 * dq.dot(m.mass * dq), t, 1e-7 * std::max(1.0, t));
    }
  }
}

TEST(KdlFusedPass, CoriolisIsLagrangesVelocityTerm) {
  // With L = T - V and T = ½q̇ᵀM(q)q̇: d/dt ∂T/∂q̇ - ∂T/∂q = M q̈ + Ṁq̇ - ∂T/∂q,
  // so C(q,q̇)q̇ = Ṁ q̇ - ∂T/∂q, from central differences of M(q) alone.
  const RobotDescription robot = Panda();
  KdlModel model(robot, "tcp", kGravity_m_per_s2);
  std::mt19937_64 rng(11);
  auto mass_at = [&model](const Vector7& q) {
    RobotModel m;
    model.Compute(q, Vector7::Zero(), &m);
    return Matrix7(m.mass);
  };
  for (int n = 0; n < 100; ++n) {
    const Vector7 q = RandomWithinLimits(robot, rng);
    const Vector7 dq = RandomVelocity(rng, 2.0);
    RobotModel m;
    model.Compute(q, dq, &m);
    const double h = 1e-6;
    const Matrix7 m_dot = (mass_at(q + h * dq) - mass_at(q - h * dq)) / (2.0 * h);
    Vector7 dt_dq;
    for (int j = 0; j < kNumJoints; ++j) {
      const Vector7 e = Vector7::Unit(j);
      const Matrix7 dm = (mass_at(q + h * e) - mass_at(q - h * e)) / (2.0 * h);
      dt_dq(j) = 0.5 * dq.dot(dm * dq);
    }
    const Vector7 expected = m_dot * dq - dt_dq;
    EXPECT_LT((m.coriolis - expected).cwiseAbs().maxCoeff(), 1e-7) << "state " << n;
  }
}

}  // namespace
}  // namespace faultbench
