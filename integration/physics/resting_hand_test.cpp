// The body part resting on the plate (RestingHand, channel hand_plate) in a
// real World: the bit tip held at rest inside it pushes on the surface it is
// nearest to, with the tissue spring of ISO/TS 15066 area 19 (75 N/mm) on
// that depth. Oracle: F = k · depth, from the geometry of the placement (the
// tip's position is set through IK, the depth computed here from the
// thickness, the radius and the plate top), compared with the force the
// channel measured in the first physics step of a tick (the tip at rest:
// the damping term is zero there). Near the rim the force is radial: a tip
// that comes in from the side meets the finger's side (before, the top's
// law compressed the spring by the whole depth below the top at once).
#include <cmath>

#include <gtest/gtest.h>

#include "faultbench/model/robot_description.h"
#include "faultbench/sim/work_cell.h"
#include "faultbench/sim/world.h"
#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {
namespace {

constexpr double kThickness_m = 0.012, kRadius_m = 0.015;
constexpr double kK_n_per_m = 75e3;  // ISO/TS 15066 Table A.3, area 19

struct Touch {
  Eigen::Vector3d mean_n;  // force the robot exerts on the finger, mean over the tick
  double peak_n = 0.0;     // largest |force| of a physics step of the tick
};

// The tip at rest at (screw_x + dx, screw_y, plate top + height), the finger
// placed; one tick with zero controller torque (gravity compensated).
Touch TipAt(double dx_m, double height_m) {
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.boxes = {Workbench()};
  CellParams params;
  params.plate_hand.enabled = true;
  params.plate_hand.body = {19, 0.6, kK_n_per_m};
  double plate_top_m = 0.0;
  {
    config.q_initial = ReadyPose();
    World probe(config);
    plate_top_m = UnscrewingCell(probe, params).plate_top_z_m();
  }
  RobotDescription robot = LoadRobotDescription(config.urdf_path, config.base_link);
  config.q_initial = StartJointPositions(
      robot, config.tcp_frame,
      BitDownPose(params.screw_x_m + dx_m, params.screw_y_m, plate_top_m + height_m));
  World world(config, std::move(robot));
  UnscrewingCell cell(world, params);
  cell.PlaceHandOnPlate(kThickness_m, kRadius_m);
  world.Step(Vector7::Zero());
  const ContactChannel& ch = world.channels().at(world.ChannelIndex("hand_plate"));
  return {ch.force_n, ch.peak_force_n};
}

TEST(RestingHand, ATipBelowTheTopNearTheAxisIsPushedUpByKTimesItsDepth) {
  // 5 mm from the axis, 1 mm below the top: the top is nearest (rim 10 mm).
  const Touch t = TipAt(0.005, kThickness_m - 0.001);
  EXPECT_NEAR(t.peak_n, kK_n_per_m * 0.001, 0.005 * kK_n_per_m * 0.001);
  EXPECT_LT(t.mean_n.z(), -0.9 * kK_n_per_m * 0.001);  // the tip presses the finger down
  EXPECT_LT(std::abs(t.mean_n.x()), 1e-9);
}

TEST(RestingHand, ATipNearTheRimIsPushedOutwardsByKTimesItsDepthBehindTheRim) {
  // 14 mm from the axis (1 mm inside the rim), 5 mm below the top: the rim
  // is nearest. The top's law would give k · 5 mm = 375 N upwards.
  const Touch t = TipAt(0.014, kThickness_m - 0.005);
  EXPECT_NEAR(t.peak_n, kK_n_per_m * 0.001, 0.005 * kK_n_per_m * 0.001);
  EXPECT_LT(t.mean_n.x(), -0.9 * kK_n_per_m * 0.001);  // the tip presses the finger inwards
  EXPECT_LT(std::abs(t.mean_n.z()), 1e-9);
  // Radial: the tip, pushed during the tick, moves 0.1 mrad round the axis.
  EXPECT_LT(std::abs(t.mean_n.y()), 1e-3 * kK_n_per_m * 0.001);
}

TEST(RestingHand, ATipOutsideTheDiscOrAboveTheTopFeelsNothing) {
  EXPECT_EQ(TipAt(0.0155, kThickness_m - 0.005).peak_n, 0.0);
  EXPECT_EQ(TipAt(0.005, kThickness_m + 0.001).peak_n, 0.0);
}

}  // namespace
}  // namespace faultbench
