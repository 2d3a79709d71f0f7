#include "faultbench/sim/work_cell.h"

#include <numbers>

namespace faultbench {

StaticBox Workbench() {
  StaticBox box;
  box.name = "bench";
  box.size_m = Eigen::Vector3d(0.8, 1.2, 0.05);
  box.pose = Eigen::Isometry3d::Identity();
  box.pose.translation() = Eigen::Vector3d(0.6, 0.0, kWorkbenchTopZ_m - 0.025);
  box.material = kWorkbenchContact;
  return box;
}

Eigen::Isometry3d BitDownPose(double x_m, double y_m, double z_m) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(x_m, y_m, z_m);
  return pose;
}

Vector7 ReadyPose() {
  constexpr double pi = std::numbers::pi;
  Vector7 q;
  q << 0.0, -pi / 4, 0.0, -3 * pi / 4, 0.0, pi / 2, pi / 4;
  return q;
}

}  // namespace faultbench
