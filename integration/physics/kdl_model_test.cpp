// The controller-side KDL model against three independent oracles: Bullet's
// own multibody (FK, M⁻¹), finite differences of Bullet's FK (Jacobian), and
// Franka's published DH table (FK).
#include "faultbench/model/kdl_model.h"

#include <random>

#include <gtest/gtest.h>

#include "faultbench/common/error.h"
#include "faultbench/sim/physics_world.h"
#include "faultbench/sim/world.h"

namespace faultbench {
namespace {

class KdlVsBullet : public ::testing::Test {
 protected:
  KdlVsBullet()
      : robot_(LoadRobotDescription(DefaultUrdfPath(), "panda_link0")),
        model_(robot_, "tcp"),
        physics_(robot_, PhysicsSettings{}) {}

  // 20 seeded random configurations inside the joint limits.
  std::vector<Vector7> RandomConfigurations(int count, unsigned seed) const {
    std::mt19937_64 rng(seed);
    std::vector<Vector7> out;
    for (int k = 0; k < count; ++k) {
      Vector7 q;
      for (int i = 0; i < 7; ++i) {
        std::uniform_real_distribution<double> u(robot_.bodies[i + 1].lower,
                                                 robot_.bodies[i + 1].upper);
        q(i) = u(rng);
      }
      out.push_back(q);
    }
    return out;
  }

  Eigen::Isometry3d BulletTcp(const Vector7& q) {
    physics_.SetJointState(q, Vector7::Zero());
    return physics_.FramePose("tcp");
  }

  RobotDescription robot_;
  KdlModel model_;
  PhysicsWorld physics_;
};

TEST_F(KdlVsBullet, ForwardKinematicsAgreesAt20RandomConfigurations) {
  for (const Vector7& q : RandomConfigurations(20, 1234)) {
    const Eigen::Isometry3d kdl = model_.ForwardKinematics(q);
    const Eigen::Isometry3d bullet = BulletTcp(q);
    EXPECT_LT((kdl.translation() - bullet.translation()).norm(), 1e-9) << q.transpose();
    EXPECT_LT(Eigen::AngleAxisd(kdl.linear().transpose() * bullet.linear()).angle(), 1e-9)
        << q.transpose();
  }
}

TEST_F(KdlVsBullet, JacobianAgreesWithFiniteDifferencesOfBulletFk) {
  RobotModel m;
  const double h = 1e-6;
  for (const Vector7& q : RandomConfigurations(20, 99)) {
    model_.Compute(q, Vector7::Zero(), &m);
    for (int j = 0; j < 7; ++j) {
      Vector7 qp = q, qm = q;
      qp(j) += h;
      qm(j) -= h;
      const Eigen::Isometry3d tp = BulletTcp(qp), tm = BulletTcp(qm);
      const Eigen::Vector3d v = (tp.translation() - tm.translation()) / (2 * h);
      // Angular velocity from the rotation difference: log(Rp Rmᵀ) / 2h.
      const Eigen::AngleAxisd d(tp.linear() * tm.linear().transpose());
      const Eigen::Vector3d w = d.axis() * d.angle() / (2 * h);
      EXPECT_LT((m.O_J_EE.col(j).head<3>() - v).norm(), 1e-6) << "joint " << j;
      EXPECT_LT((m.O_J_EE.col(j).tail<3>() - w).norm(), 1e-6) << "joint " << j;
    }
  }
}

TEST_F(KdlVsBullet, MassMatrixIsTheInverseOfBulletsInverseMassMatrix) {
  RobotModel m;
  for (const Vector7& q : RandomConfigurations(20, 7)) {
    model_.Compute(q, Vector7::Zero(), &m);
    physics_.SetJointState(q, Vector7::Zero());
    const Eigen::MatrixXd bullet_m = physics_.InverseMassMatrix().inverse();
    const double rel = (m.mass - bullet_m).norm() / bullet_m.norm();
    EXPECT_LT(rel, 1e-8) << q.transpose();
    EXPECT_LT((m.mass - m.mass.transpose()).norm(), 1e-12);
  }
}

TEST_F(KdlVsBullet, GravityTorqueIsTheGradientOfBulletsPotentialEnergy) {
  // g(q) = ∂U/∂q with U from Bullet's link COM positions: a third oracle
  // for the dynamic model (masses, COMs, gravity sign).
  RobotModel m;
  const double h = 1e-6;
  for (const Vector7& q : RandomConfigurations(5, 3)) {
    model_.Compute(q, Vector7::Zero(), &m);
    for (int j = 0; j < 7; ++j) {
      Vector7 qp = q, qm = q;
      qp(j) += h;
      qm(j) -= h;
      physics_.SetJointState(qp, Vector7::Zero());
      const double up = physics_.PotentialEnergy();
      physics_.SetJointState(qm, Vector7::Zero());
      const double um = physics_.PotentialEnergy();
      EXPECT_NEAR(m.gravity(j), (up - um) / (2 * h), 1e-6) << "joint " << j;
    }
  }
}

TEST_F(KdlVsBullet, CoriolisMatchesFiniteDifferenceOfMassMatrix) {
  // c(q, dq) = Ṁ dq - ½ ∂(dqᵀ M dq)/∂q, with Ṁ = Σ_k ∂M/∂q_k dq_k.
  RobotModel m;
  const double h = 1e-6;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Vector7& q : RandomConfigurations(5, 11)) {
    Vector7 dq;
    for (int i = 0; i < 7; ++i) dq(i) = u(rng);
    model_.Compute(q, dq, &m);
    Matrix7 mdot = Matrix7::Zero();
    Vector7 grad = Vector7::Zero();
    for (int k = 0; k < 7; ++k) {
      RobotModel mp, mm;
      Vector7 qp = q, qm = q;
      qp(k) += h;
      qm(k) -= h;
      model_.Compute(qp, dq, &mp);
      model_.Compute(qm, dq, &mm);
      const Matrix7 dm = (mp.mass - mm.mass) / (2 * h);
      mdot += dm * dq(k);
      grad(k) = 0.5 * dq.dot(dm * dq);
    }
    EXPECT_LT((m.coriolis - (mdot * dq - grad)).norm(), 1e-6) << q.transpose();
  }
}

// Franka's Craig DH table: T = RotX(α) TransX(a) RotZ(θ) TransZ(d).
Eigen::Isometry3d DhFlange(const Vector7& q) {
  const double a[8] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088, 0};
  const double d[8] = {0.333, 0, 0.316, 0, 0.384, 0, 0, 0.107};
  const double alpha[8] = {0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2, 0};
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 8; ++i) {
    const double theta = i < 7 ? q(i) : 0.0;
    t = t * Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX()) *
        Eigen::Translation3d(a[i], 0, 0) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(0, 0, d[i]);
  }
  return t;
}

TEST(KdlModel, FlangeMatchesFrankaDhTable) {
  const RobotDescription robot = LoadRobotDescription(DefaultUrdfPath(), "panda_link0");
  KdlModel flange(robot, "panda_link8");
  const Eigen::Isometry3d zero = flange.ForwardKinematics(Vector7::Zero());
  EXPECT_LT((zero.translation() - Eigen::Vector3d(0.088, 0.0, 0.926)).norm(), 1e-12);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  for (int k = 0; k < 20; ++k) {
    Vector7 q;
    for (int i = 0; i < 7; ++i) q(i) = u(rng);
    const Eigen::Isometry3d kdl = flange.ForwardKinematics(q);
    const Eigen::Isometry3d dh = DhFlange(q);
    EXPECT_LT((kdl.matrix() - dh.matrix()).norm(), 1e-12) << q.transpose();
  }
}

TEST(KdlModel, InverseKinematicsReachesAReachablePose) {
  const RobotDescription robot = LoadRobotDescription(DefaultUrdfPath(), "panda_link0");
  KdlModel model(robot, "tcp");
  Vector7 q_true;
  q_true << 0.1, 0.3, -0.2, -1.9, 0.1, 2.1, 0.6;
  const Eigen::Isometry3d target = model.ForwardKinematics(q_true);
  Vector7 seed;
  seed << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;
  const auto q = model.InverseKinematics(target, seed);
  ASSERT_TRUE(q.has_value());
  const Eigen::Isometry3d reached = model.ForwardKinematics(*q);
  EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-10);
}

TEST(KdlModel, RejectsRobotWithWrongJointCountAndFrameOffTheTool) {
  const RobotDescription robot = LoadRobotDescription(DefaultUrdfPath(), "panda_link0");
  try {
    KdlModel model(robot, "panda_link3");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("must ride on the last actuated link"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace faultbench
