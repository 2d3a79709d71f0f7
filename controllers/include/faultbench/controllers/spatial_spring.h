// The geometrically consistent spatial spring of the paper, eq. (2)-(3)
// (Stramigioli / Fasse co-stiffness formulation, as in [Ott 2008; Raiola 2018]).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "faultbench/common/types.h"

namespace faultbench {

/// Elastic wrench and potential of the spring between the TCP and its
/// equilibrium H^0_d at one pose.
struct SpringEvaluation {
  /// Wrench the spring applies ON the TCP, base-frame orientation, moment about
  /// the TCP: [f (N); m (N·m)]. This is the frame of RobotModel::O_J_EE, so
  /// the spring torque is O_J_EEᵀ · O_w_K. (The paper writes
  /// Ad^T_{H^EE_0} w^{EE,EE}_K with the spatial Jacobian J^{0,0}_EE; the
  /// product Jᵀw is the same, only the reference point of the moment differs.)
  Vector6 O_w_K = Vector6::Zero();
  /// The same wrench in the TCP frame, w^{EE,EE}_K of eq. (2)-(3).
  Vector6 EE_w_K = Vector6::Zero();
  /// Spring potential U (J), >= 0, zero at the equilibrium.
  double potential_j = 0.0;
};

/// Spatial spring with stiffness K = [K_t K_c; K_cᵀ K_r] (eq. 2). Stored as
/// co-stiffnesses G_x = ½ tr(K_x) I − K_x [Stramigioli 2001], which is what
/// eq. (3) uses. For small displacements the wrench equals −K·Δx with
/// Δx = [p; θ] (displacement of the TCP from H^0_d) and U = ½ ΔxᵀKΔx.
///
/// Potential (the storage whose negative gradient along the TCP twist is the
/// wrench of eq. 3), with R = R^d_EE, p = p^d_EE (TCP relative to H^0_d):
///   U = −¼ tr(p̂ G_t p̂) − ¼ tr(p̂ R G_t Rᵀ p̂) + tr(G_r) − tr(G_r R) + tr(G_c Rᵀ p̂).
class SpatialSpring {
 public:
  /// K_t (N/m), K_r (N·m/rad), K_c (N/rad): symmetric 3×3 stiffness blocks.
  SpatialSpring(const Eigen::Matrix3d& K_t, const Eigen::Matrix3d& K_r,
                const Eigen::Matrix3d& K_c);

  /// Wrench and potential with the TCP at O_T_EE and the equilibrium at O_T_d.
  SpringEvaluation Evaluate(const Eigen::Isometry3d& O_T_EE,
                            const Eigen::Isometry3d& O_T_d) const;

  const Eigen::Matrix3d& co_stiffness_translational() const { return G_t_; }
  const Eigen::Matrix3d& co_stiffness_rotational() const { return G_r_; }
  const Eigen::Matrix3d& co_stiffness_coupling() const { return G_c_; }

 private:
  Eigen::Matrix3d G_t_;
  Eigen::Matrix3d G_r_;
  Eigen::Matrix3d G_c_;
};

/// Co-stiffness G = ½ tr(K) I − K.
Eigen::Matrix3d CoStiffness(const Eigen::Matrix3d& K);

}  // namespace faultbench
