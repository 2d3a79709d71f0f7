#include "faultbench/controllers/spatial_spring.h"

#include <cmath>

#include <gtest/gtest.h>

#include "test_fixtures.h"

namespace faultbench {
namespace {

using test::ExpRotation;

// Anisotropic diagonal blocks with coupling, so that no symmetry hides an error.
SpatialSpring AnisotropicSpring() {
  return SpatialSpring(Eigen::Vector3d(900, 500, 300).asDiagonal(),
                       Eigen::Vector3d(40, 20, 70).asDiagonal(),
                       Eigen::Vector3d(5, -3, 8).asDiagonal());
}

Matrix6 FullStiffness() {
  Matrix6 K = Matrix6::Zero();
  K.topLeftCorner<3, 3>() = Eigen::Vector3d(900, 500, 300).asDiagonal();
  K.bottomRightCorner<3, 3>() = Eigen::Vector3d(40, 20, 70).asDiagonal();
  K.topRightCorner<3, 3>() = Eigen::Vector3d(5, -3, 8).asDiagonal();
  K.bottomLeftCorner<3, 3>() = K.topRightCorner<3, 3>().transpose();
  return K;
}

// TCP pose displaced from O_T_d by a twist expressed in the d frame.
Eigen::Isometry3d Displaced(const Eigen::Isometry3d& O_T_d, const Vector6& dx_d) {
  Eigen::Isometry3d T = O_T_d;
  T.translation() += O_T_d.linear() * dx_d.head<3>();
  T.linear() = O_T_d.linear() * ExpRotation(dx_d.tail<3>());
  return T;
}

TEST(SpatialSpring, CoStiffnessOfTableI) {
  // G = ½ tr(K) I − K: K_t = 900 I -> 450 I, K_r = 40 I -> 20 I.
  EXPECT_TRUE(CoStiffness(900.0 * Eigen::Matrix3d::Identity())
                  .isApprox(450.0 * Eigen::Matrix3d::Identity()));
  EXPECT_TRUE(CoStiffness(40.0 * Eigen::Matrix3d::Identity())
                  .isApprox(20.0 * Eigen::Matrix3d::Identity()));
}

TEST(SpatialSpring, ZeroAtEquilibrium) {
  std::mt19937_64 rng(test::TestSeed());
  const Eigen::Isometry3d d = test::RandomPose(rng, 3.0, 1.0);
  const SpringEvaluation e = AnisotropicSpring().Evaluate(d, d);
  EXPECT_NEAR(e.potential_j, 0.0, 1e-12);
  EXPECT_LT(e.O_w_K.norm(), 1e-12);
}

TEST(SpatialSpring, WrenchIsNegativeGradientOfPotential) {
  // Central differences of U along the six twist directions of the TCP (base
  // orientation, about the TCP: the frame of RobotModel::O_J_EE).
  std::mt19937_64 rng(test::TestSeed());
  const SpatialSpring spring = AnisotropicSpring();
  const int count = static_cast<int>(test::TestCount(20));
  const double h = 1e-6;
  for (int trial = 0; trial < count; ++trial) {
    const Eigen::Isometry3d d = test::RandomPose(rng, 3.0, 1.0);
    Eigen::Isometry3d ee = test::RandomPose(rng, 1.5, 0.4);
    ee.translation() += d.translation();
    ee.linear() = ee.linear() * d.linear();
    const SpringEvaluation e = spring.Evaluate(ee, d);
    for (int i = 0; i < 6; ++i) {
      auto potential = [&](double step) {
        Eigen::Isometry3d x = ee;
        Vector6 xi = Vector6::Zero();
        xi(i) = step;
        x.translation() += xi.head<3>();
        x.linear() = ExpRotation(xi.tail<3>()) * ee.linear();
        return spring.Evaluate(x, d).potential_j;
      };
      const double gradient = (potential(h) - potential(-h)) / (2.0 * h);
      EXPECT_NEAR(e.O_w_K(i), -gradient, 1e-5 * (1.0 + std::abs(gradient)))
          << "trial " << trial << " direction " << i;
    }
    // The TCP-frame wrench is the same wrench rotated.
    EXPECT_TRUE(e.O_w_K.head<3>().isApprox(ee.linear() * e.EE_w_K.head<3>(), 1e-12));
    EXPECT_TRUE(e.O_w_K.tail<3>().isApprox(ee.linear() * e.EE_w_K.tail<3>(), 1e-12));
  }
}

TEST(SpatialSpring, LinearSpringToFirstOrderAndQuadraticPotential) {
  // For Δx = [p; θ] (TCP displacement in the d frame), w^{EE} = −K Δx + O(|Δx|²)
  // and U = ½ Δxᵀ K Δx + O(|Δx|³).
  std::mt19937_64 rng(test::TestSeed() + 1);
  const SpatialSpring spring = AnisotropicSpring();
  const Matrix6 K = FullStiffness();
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Isometry3d d = test::RandomPose(rng, 3.0, 1.0);
    Vector6 direction;
    direction << test::RandomVector3(rng, 1.0), test::RandomVector3(rng, 1.0);
    for (double scale : {1e-2, 1e-3, 1e-4}) {
      const Vector6 dx = scale * direction;
      const SpringEvaluation e = spring.Evaluate(Displaced(d, dx), d);
      const Vector6 linear = -K * dx;
      // TCP frame ≈ d frame to first order.
      EXPECT_LT((e.EE_w_K - linear).norm(), 50.0 * 1000.0 * scale * scale)
          << "scale " << scale;
      const double quadratic = 0.5 * dx.dot(K * dx);
      EXPECT_NEAR(e.potential_j, quadratic, 50.0 * 1000.0 * scale * scale * scale)
          << "scale " << scale;
    }
  }
}

TEST(SpatialSpring, IsotropicPotentialClosedForm) {
  // K_t = k_t I, K_r = k_r I, K_c = 0: U = ½ k_t |p|² + k_r (1 − cos θ) exactly.
  std::mt19937_64 rng(test::TestSeed() + 2);
  const SpatialSpring spring(900.0 * Eigen::Matrix3d::Identity(),
                             40.0 * Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Zero());
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d d = test::RandomPose(rng, 3.0, 1.0);
    const Eigen::Isometry3d ee = test::RandomPose(rng, 3.0, 0.5);
    const double angle = Eigen::AngleAxisd(d.linear().transpose() * ee.linear()).angle();
    const double p2 = (ee.translation() - d.translation()).squaredNorm();
    EXPECT_NEAR(spring.Evaluate(ee, d).potential_j,
                0.5 * 900.0 * p2 + 40.0 * (1.0 - std::cos(angle)), 1e-9);
  }
}

TEST(SpatialSpring, HandComputedTranslation) {
  // 1 cm along base x with identity orientations: f = −9 N along x, no moment.
  const SpatialSpring spring(900.0 * Eigen::Matrix3d::Identity(),
                             40.0 * Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Zero());
  const Eigen::Isometry3d d = Eigen::Isometry3d::Identity();
  const SpringEvaluation e = spring.Evaluate(test::Translated(d, {0.01, 0, 0}), d);
  Vector6 expected;
  expected << -9.0, 0, 0, 0, 0, 0;
  EXPECT_LT((e.O_w_K - expected).norm(), 1e-12);
  EXPECT_NEAR(e.potential_j, 0.045, 1e-12);
  // Rotation of 0.1 rad about z: m_z = −40 sin(0.1)... to first order −4 N·m.
  Eigen::Isometry3d r = d;
  r.linear() = ExpRotation({0, 0, 0.1});
  const SpringEvaluation er = spring.Evaluate(r, d);
  EXPECT_NEAR(er.O_w_K(5), -40.0 * std::sin(0.1), 1e-12);
  EXPECT_NEAR(er.potential_j, 40.0 * (1.0 - std::cos(0.1)), 1e-12);
}

}  // namespace
}  // namespace faultbench
