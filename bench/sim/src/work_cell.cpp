#include "faultbench/sim/work_cell.h"

#include <numbers>

#include "faultbench/common/error.h"
#include "faultbench/common/format.h"
#include "faultbench/model/kdl_model.h"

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

Vector7 StartJointPositions(const RobotDescription& robot, const std::string& tcp_frame,
                            const Eigen::Isometry3d& O_T_tcp) {
  KdlModel model(robot, tcp_frame);
  const std::optional<Vector7> q = model.InverseKinematics(O_T_tcp, ReadyPose());
  const Eigen::Vector3d p = O_T_tcp.translation();
  FB_CHECK(q.has_value(), "no IK solution from the ready pose for the start pose of " + tcp_frame +
                              " at (" + FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ", " +
                              FormatNumber(p.z()) + ") m");
  return *q;
}

}  // namespace faultbench
