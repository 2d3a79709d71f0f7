// The person's push (HandBody + HandPush arm law in the UnscrewingCell),
// checked against oracles computed another way: the contact spring from a
// force-displacement fit, the impact peak of a mass on a spring
// (F = v0 sqrt(k m)), the momentum balance m Δv = (F_arm − F_c) dt, the arm
// force never above its limit, and, in a real World, the quasi-static depth
// δ = F_lim / k of the palm and of the forearm.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "faultbench/gate/safety.h"
#include "faultbench/model/kdl_model.h"
#include "faultbench/sim/work_cell.h"
#include "faultbench/sim/world.h"
#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {
namespace {

constexpr double kStep_s = 0.0005;  // the bench's physics step (1 kHz, 2 substeps)

const IsoTable& Iso() {
  static const IsoTable table = IsoTable::Load(DefaultIsoTablePath());
  return table;
}

BodyMechanics Mechanics(int area) {
  const BodyAreaLimits& a = Iso().Area(area);
  return {a.area_number, a.effective_mass_kg, a.spring_constant_n_per_m};
}

// Peak contact force of a body of mass m arriving at v0 on a fixed surface
// with no arm force and no damping; also the speed it rebounds with.
struct Impact {
  double peak_n = 0.0;
  double rebound_m_per_s = 0.0;
};
Impact ImpactOnFixedSurface(double mass_kg, double k_n_per_m, double v0_m_per_s) {
  HandBody body(mass_kg, k_n_per_m, 0.0);
  body.Place(0.0, v0_m_per_s);  // touching the surface at 0
  Impact out;
  for (int i = 0; i < 20000 && !(body.position_m() < 0.0 && body.velocity_m_per_s() < 0.0); ++i) {
    out.peak_n = std::max(out.peak_n, body.Step(kStep_s, 0.0, 0.0, 0.0));
  }
  out.rebound_m_per_s = body.velocity_m_per_s();
  return out;
}

TEST(HumanHand, ContactSpringFromAForceDisplacementFitWithinOnePercent) {
  for (int area : {22, 15}) {
    SCOPED_TRACE(area);
    const BodyMechanics m = Mechanics(area);
    HandBody body(m.effective_mass_kg, m.spring_constant_n_per_m, 50.0);
    body.Place(0.0, 0.0);
    // A slow push against a fixed surface: the arm force rises 0 -> 60 N
    // over 3 s, so the contact is quasi-static (F_c ≈ F_arm).
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (int i = 1; i <= 6000; ++i) {
      const double arm = 60.0 * i / 6000.0;
      const double f = body.Step(kStep_s, arm, 0.0, 0.0);
      if (arm < 10.0) continue;  // past the first transient
      const double x = body.position_m();
      sx += x, sy += f, sxx += x * x, sxy += x * f, ++n;
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    EXPECT_NEAR(slope / m.spring_constant_n_per_m, 1.0, 0.01) << "fitted k = " << slope;
    // At 60 N the depth is F / k.
    EXPECT_NEAR(body.position_m() * m.spring_constant_n_per_m / 60.0, 1.0, 0.01);
  }
}

TEST(HumanHand, ImpactPeakIsSpeedTimesRootOfStiffnessTimesMass) {
  for (int area : {22, 15}) {
    SCOPED_TRACE(area);
    const BodyMechanics m = Mechanics(area);
    const double v0 = 0.2;
    const Impact hit = ImpactOnFixedSurface(m.effective_mass_kg, m.spring_constant_n_per_m, v0);
    const double expected = v0 * std::sqrt(m.spring_constant_n_per_m * m.effective_mass_kg);
    EXPECT_NEAR(hit.peak_n / expected, 1.0, 0.01) << hit.peak_n << " vs " << expected;
    // Elastic (no damping): it leaves at the speed it came.
    EXPECT_NEAR(hit.rebound_m_per_s / -v0, 1.0, 0.01);
  }
}

TEST(HumanHand, ForearmAndPalmImpactPeaksDifferAsTheirStiffnessesPredict) {
  const BodyMechanics palm = Mechanics(22), forearm = Mechanics(15);
  ASSERT_EQ(palm.spring_constant_n_per_m, 75e3);
  ASSERT_EQ(forearm.spring_constant_n_per_m, 40e3);
  const double v0 = 0.2;
  // Same approach speed and effective mass: the peaks scale as sqrt(k1/k2).
  const double same_mass =
      ImpactOnFixedSurface(palm.effective_mass_kg, forearm.spring_constant_n_per_m, v0).peak_n /
      ImpactOnFixedSurface(palm.effective_mass_kg, palm.spring_constant_n_per_m, v0).peak_n;
  EXPECT_NEAR(same_mass, std::sqrt(40.0 / 75.0), 0.005);
  // Each region's own mass (ISO table: 2 kg forearm, 0.6 kg hand): as sqrt(k1 m1 / k2 m2).
  const double own_mass =
      ImpactOnFixedSurface(forearm.effective_mass_kg, forearm.spring_constant_n_per_m, v0).peak_n /
      ImpactOnFixedSurface(palm.effective_mass_kg, palm.spring_constant_n_per_m, v0).peak_n;
  EXPECT_NEAR(own_mass, std::sqrt(40e3 * 2.0 / (75e3 * 0.6)), 0.01);
}

TEST(HumanHand, MomentumBalanceEveryStep) {
  const BodyMechanics m = Mechanics(22);
  HandBody body(m.effective_mass_kg, m.spring_constant_n_per_m, 50.0);
  body.Place(0.0, 0.0);
  // An arm force and a moving surface that make the contact open and close.
  for (int i = 0; i < 4000; ++i) {
    const double t = i * kStep_s;
    const double arm = 40.0 + 30.0 * std::sin(2.0 * M_PI * 3.0 * t);
    const double surface_v = 0.1 * std::cos(2.0 * M_PI * 5.0 * t);
    const double surface = 0.1 / (2.0 * M_PI * 5.0) * std::sin(2.0 * M_PI * 5.0 * t);
    const double v_before = body.velocity_m_per_s();
    const double f = body.Step(kStep_s, arm, surface, surface_v);
    ASSERT_GE(f, 0.0);
    const double lhs = m.effective_mass_kg * (body.velocity_m_per_s() - v_before);
    ASSERT_NEAR(lhs, (arm - f) * kStep_s, 1e-12) << "step " << i;
  }
}

TEST(HumanHand, ArmForceNeverAboveTheLimitAndYields) {
  HandPush push;
  push.force_limit_n = 40.0;
  push.speed_m_per_s = 0.2;
  for (double t = -0.1; t <= 2.0; t += 0.01) {
    for (double v = -3.0; v <= 1.0; v += 0.01) {
      const double f = push.ArmForce_n(t, v, 0.25);
      ASSERT_GE(f, 0.0);
      ASSERT_LE(f, push.force_limit_n) << "t " << t << " v " << v;
    }
  }
  EXPECT_EQ(push.ArmForce_n(1.0, 0.0, 0.25), 40.0);     // stalled after the ramp: the limit
  EXPECT_EQ(push.ArmForce_n(1.0, -0.5, 0.25), 40.0);    // pushed back: the arm yields at the limit
  EXPECT_EQ(push.ArmForce_n(1.0, 0.2, 0.25), 0.0);      // at the unloaded speed: no force
  EXPECT_NEAR(push.ArmForce_n(0.125, 0.0, 0.25), 20.0, 1e-12);  // half way up the ramp
  EXPECT_NEAR(push.ArmForce_n(1.0, 0.05, 0.25), 30.0, 1e-12);   // 1 - 0.05 / 0.2
}

// ---- in the real World: the hand pushes a Panda held by a Cartesian PD ----

WorldConfig SeatedConfig(const CellParams& p) {
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.boxes = {Workbench()};
  const Eigen::Isometry3d seated =
      BitDownPose(p.screw_x_m, p.screw_y_m, kWorkbenchTopZ_m + p.plate_size_m.z() + p.head_height_m);
  KdlModel kdl(LoadRobotDescription(DefaultUrdfPath(), "panda_link0"), "tcp");
  const std::optional<Vector7> q = kdl.InverseKinematics(seated, ReadyPose());
  EXPECT_TRUE(q.has_value());
  config.q_initial = q.value_or(ReadyPose());
  return config;
}

struct PushRun {
  double peak_contact_n = 0.0;
  double max_arm_force_n = 0.0;
  double hold_contact_n = 0.0;  // mean contact force at the end of the hold
  double hold_depth_m = 0.0;    // body part depth into the housing then
  bool held = false;
};

// A push up and sideways on the drill housing, with the robot held at its
// start pose by a Cartesian PD (a test controller, not one under test).
PushRun Push(int area, double force_limit_n) {
  CellParams params;
  params.hand_body = Mechanics(area);
  World world(SeatedConfig(params));
  UnscrewingCell cell(world, params);
  const Eigen::Vector3d start = world.state().O_T_EE.translation();
  const Eigen::Matrix3d start_rot = world.state().O_T_EE.linear();
  HandPush push;
  push.direction = Eigen::Vector3d(0.0, 0.6, 0.8);
  push.force_limit_n = force_limit_n;
  push.hold_s = 1.0;
  cell.StartPush(push);
  const int channel = world.ChannelIndex("human");
  PushRun out;
  double last_hold_depth = 0.0, last_hold_force = 0.0;
  for (int tick = 0; tick < 2500 && cell.hand_phase() != HandPhase::kReleasing; ++tick) {
    const RobotState& s = world.state();
    const RobotModel& m = world.model();
    const Vector6 twist = m.O_J_EE * s.dq;
    const Eigen::AngleAxisd rot(start_rot * s.O_T_EE.linear().transpose());
    Vector6 wrench;
    wrench.head<3>() = 2000.0 * (start - s.O_T_EE.translation()) - 90.0 * twist.head<3>();
    wrench.tail<3>() = 60.0 * rot.angle() * rot.axis() - 3.0 * twist.tail<3>();
    world.Step(m.O_J_EE.transpose() * wrench - 1.0 * s.dq);
    const ContactChannel& c = world.channels()[channel];
    out.peak_contact_n = std::max(out.peak_contact_n, c.peak_force_n);
    out.max_arm_force_n = std::max(out.max_arm_force_n, cell.hand_arm_force_n());
    if (cell.hand_phase() == HandPhase::kHolding) {
      out.held = true;
      const Eigen::Vector3d housing =
          world.physics().FramePose("panda_link8") * params.housing_point_in_flange_m;
      last_hold_depth =
          cell.hand_body_position_m() - (housing.dot(push.direction.normalized()) - params.housing_radius_m);
      last_hold_force = c.force_n.norm();
    }
  }
  out.hold_depth_m = last_hold_depth;
  out.hold_contact_n = last_hold_force;
  return out;
}

TEST(HumanHand, InTheWorldThePushIsCappedAndTheDepthIsForceOverStiffness) {
  for (double limit : {40.0, 60.0}) {
    const PushRun palm = Push(22, limit), forearm = Push(15, limit);
    for (const PushRun* r : {&palm, &forearm}) {
      SCOPED_TRACE(r == &palm ? "palm" : "forearm");
      ASSERT_TRUE(r->held);
      EXPECT_LE(r->max_arm_force_n, limit);
      EXPECT_GE(r->max_arm_force_n, 0.99 * limit);
      // At the end of the hold everything is at rest: contact = arm force.
      EXPECT_NEAR(r->hold_contact_n / limit, 1.0, 0.02) << r->hold_contact_n;
    }
    // Quasi-static depth δ = F / k: the forearm (40 N/mm) sinks deeper than
    // the palm (75 N/mm) by the ratio of the stiffnesses.
    EXPECT_NEAR(palm.hold_depth_m * 75e3 / limit, 1.0, 0.02) << palm.hold_depth_m;
    EXPECT_NEAR(forearm.hold_depth_m * 40e3 / limit, 1.0, 0.02) << forearm.hold_depth_m;
    EXPECT_NE(palm.peak_contact_n, forearm.peak_contact_n);
    RecordProperty("peak_palm_" + std::to_string(static_cast<int>(limit)), std::to_string(palm.peak_contact_n));
    std::printf("limit %.0f N: peak contact palm %.2f N, forearm %.2f N\n", limit, palm.peak_contact_n,
                forearm.peak_contact_n);
  }
}

}  // namespace
}  // namespace faultbench
