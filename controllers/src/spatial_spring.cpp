#include "faultbench/controllers/spatial_spring.h"

namespace faultbench {
namespace {

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(),
       v.z(), 0.0, -v.x(),
       -v.y(), v.x(), 0.0;
  return m;
}

// Asymmetric part as(A) = ½(A − Aᵀ), returned as its axial vector.
Eigen::Vector3d VeeAs(const Eigen::Matrix3d& a) {
  return Eigen::Vector3d(0.5 * (a(2, 1) - a(1, 2)), 0.5 * (a(0, 2) - a(2, 0)),
                         0.5 * (a(1, 0) - a(0, 1)));
}

}  // namespace

Eigen::Matrix3d CoStiffness(const Eigen::Matrix3d& K) {
  return 0.5 * K.trace() * Eigen::Matrix3d::Identity() - K;
}

SpatialSpring::SpatialSpring(const Eigen::Matrix3d& K_t, const Eigen::Matrix3d& K_r,
                             const Eigen::Matrix3d& K_c)
    : G_t_(CoStiffness(K_t)), G_r_(CoStiffness(K_r)), G_c_(CoStiffness(K_c)) {}

SpringEvaluation SpatialSpring::Evaluate(const Eigen::Isometry3d& O_T_EE,
                                         const Eigen::Isometry3d& O_T_d) const {
  // Relative configuration H^d_EE = (H^0_d)^{-1} H^0_EE.
  const Eigen::Matrix3d R_0_d = O_T_d.linear();
  const Eigen::Matrix3d R = R_0_d.transpose() * O_T_EE.linear();           // R^d_EE
  const Eigen::Vector3d p = R_0_d.transpose() * (O_T_EE.translation() - O_T_d.translation());
  const Eigen::Matrix3d Rt = R.transpose();                                // R^EE_d
  const Eigen::Matrix3d P = Hat(p);

  // Eq. (3), TCP frame.
  const Eigen::Vector3d f = -Rt * VeeAs(G_t_ * P) - VeeAs(G_t_ * Rt * P * R) -
                            2.0 * VeeAs(G_c_ * R);
  // Rᵀ as(A) R is the hat of Rᵀ vee(as(A)), so the first term is rotated.
  const Eigen::Vector3d m = -2.0 * VeeAs(G_r_ * R) - VeeAs(G_t_ * Rt * P * P * R) -
                            2.0 * VeeAs(G_c_ * P * R);

  SpringEvaluation out;
  out.EE_w_K.head<3>() = f;
  out.EE_w_K.tail<3>() = m;
  const Eigen::Matrix3d R_0_EE = O_T_EE.linear();
  out.O_w_K.head<3>() = R_0_EE * f;
  out.O_w_K.tail<3>() = R_0_EE * m;
  out.potential_j = -0.25 * (P * G_t_ * P).trace() - 0.25 * (P * R * G_t_ * Rt * P).trace() +
                    G_r_.trace() - (G_r_ * R).trace() + (G_c_ * Rt * P).trace();
  return out;
}

}  // namespace faultbench
