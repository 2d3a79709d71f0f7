// Hand-built robot models and random helpers for the controller tests.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "faultbench/common/types.h"
#include "faultbench/model/reference.h"
#include "faultbench/model/robot_model.h"
#include "faultbench/model/robot_state.h"

namespace faultbench::test {

/// Value of an unsigned environment variable, or `fallback` (for raising the
/// seed and count of randomized tests: FAULTBENCH_TEST_SEED,
/// FAULTBENCH_TEST_COUNT).
inline std::uint64_t EnvOr(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? std::strtoull(v, nullptr, 10) : fallback;
}
inline std::uint64_t TestSeed() { return EnvOr("FAULTBENCH_TEST_SEED", 20260101); }
inline std::uint64_t TestCount(std::uint64_t fallback) {
  return EnvOr("FAULTBENCH_TEST_COUNT", fallback);
}

inline double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Eigen::Vector3d RandomVector3(std::mt19937_64& rng, double scale) {
  return Eigen::Vector3d(Uniform(rng, -scale, scale), Uniform(rng, -scale, scale),
                         Uniform(rng, -scale, scale));
}

/// Rotation exp(ŵ) by Rodrigues via Eigen's AngleAxis.
inline Eigen::Matrix3d ExpRotation(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

inline Eigen::Isometry3d RandomPose(std::mt19937_64& rng, double max_angle_rad,
                                    double max_distance_m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d axis = RandomVector3(rng, 1.0).normalized();
  T.linear() = ExpRotation(axis * Uniform(rng, -max_angle_rad, max_angle_rad));
  T.translation() = RandomVector3(rng, max_distance_m);
  return T;
}

/// A fixed SPD mass matrix A Aᵀ + 0.2 I (kg·m²), entries of A in [-0.5, 0.5].
inline Matrix7 RandomMass(std::mt19937_64& rng) {
  Matrix7 A;
  for (int i = 0; i < 49; ++i) A.data()[i] = Uniform(rng, -0.5, 0.5);
  return A * A.transpose() + 0.2 * Matrix7::Identity();
}

/// A full-rank 6×7 Jacobian (smallest singular value > 0.1).
inline Matrix6x7 RandomJacobian(std::mt19937_64& rng) {
  while (true) {
    Matrix6x7 J;
    for (int i = 0; i < 42; ++i) J.data()[i] = Uniform(rng, -1.0, 1.0);
    Eigen::JacobiSVD<Matrix6x7> svd(J);
    if (svd.singularValues()(5) > 0.1) return J;
  }
}

/// Simple hand-built Jacobian: ẋ_i = q̇_i for i < 6, and joint 6 moves x.
inline Matrix6x7 SelectionJacobian() {
  Matrix6x7 J = Matrix6x7::Zero();
  J.leftCols<6>() = Matrix6::Identity();
  J(0, 6) = 1.0;
  return J;
}

/// A "linear arm" for driving controllers without physics: constant M and J,
/// TCP pose p = p0 + J_v (q − q0), R = exp(J_ω (q − q0)) R0; semi-implicit
/// Euler of M q̈ = τ + Jᵀ F_push.
struct LinearArm {
  Matrix7 mass;
  Matrix6x7 jacobian;
  Eigen::Isometry3d O_T_EE0 = Eigen::Isometry3d::Identity();
  Vector7 q = Vector7::Zero();
  Vector7 dq = Vector7::Zero();
  double time_s = 0.0;

  Eigen::Isometry3d Pose() const {
    const Vector6 x = jacobian * q;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = O_T_EE0.translation() + x.head<3>();
    T.linear() = ExpRotation(x.tail<3>()) * O_T_EE0.linear();
    return T;
  }
  RobotState State() const {
    RobotState s;
    s.time_s = time_s;
    s.q = q;
    s.dq = dq;
    s.O_T_EE = Pose();
    return s;
  }
  RobotModel Model() const {
    RobotModel m;
    m.O_T_EE = Pose();
    m.O_J_EE = jacobian;
    m.mass = mass;
    return m;
  }
  void Step(const Vector7& tau_nm, const Vector6& push, double dt_s) {
    const Vector7 ddq = mass.ldlt().solve(tau_nm + jacobian.transpose() * push);
    dq += dt_s * ddq;
    q += dt_s * dq;
    time_s += dt_s;
  }
};

/// Pose translated by `offset` (base frame) from `T`.
inline Eigen::Isometry3d Translated(const Eigen::Isometry3d& T, const Eigen::Vector3d& offset) {
  Eigen::Isometry3d out = T;
  out.translation() += offset;
  return out;
}

}  // namespace faultbench::test
