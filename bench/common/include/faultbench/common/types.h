// Fixed-size linear-algebra types used across faultbench (7-DoF arm).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace faultbench {

/// Number of actuated joints of the Panda.
inline constexpr int kNumJoints = 7;

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Vector7 = Eigen::Matrix<double, kNumJoints, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix7 = Eigen::Matrix<double, kNumJoints, kNumJoints>;
using Matrix6x7 = Eigen::Matrix<double, 6, kNumJoints>;

}  // namespace faultbench
