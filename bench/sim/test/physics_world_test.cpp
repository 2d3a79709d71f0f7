// Physics of the Bullet world against closed-form oracles: a compliant
// impact (Kelvin-Voigt), static penetration, and energy conservation of the
// unactuated Panda.
#include "faultbench/sim/physics_world.h"

#include <cmath>

#include <gtest/gtest.h>

#include "faultbench/sim/world.h"

namespace faultbench {
namespace {

const std::filesystem::path kSlider =
    std::filesystem::path(FAULTBENCH_SOURCE_DIR) / "bench/sim/test/data/slider_sphere.urdf";

// Peak contact force of a mass m hitting a Kelvin-Voigt surface (k, c) at
// speed v0 under gravity g, from the closed-form solution of
// m δ'' = m g - k δ - c δ' (δ = penetration), sampled densely until the
// force returns to zero.
double KelvinVoigtPeak(double m, double k, double c, double v0, double g) {
  const double omega = std::sqrt(k / m);
  const double zeta = c / (2.0 * std::sqrt(k * m));
  const double omega_d = omega * std::sqrt(1.0 - zeta * zeta);
  const double ds = m * g / k;
  const double a = -ds;
  const double b = (v0 + zeta * omega * a) / omega_d;
  double peak = 0.0;
  for (double t = 0.0; t < 10.0 / omega; t += 1e-7) {
    const double e = std::exp(-zeta * omega * t);
    const double cs = std::cos(omega_d * t), sn = std::sin(omega_d * t);
    const double d = ds + e * (a * cs + b * sn);
    const double dd = e * ((-zeta * omega * a + omega_d * b) * cs +
                           (-zeta * omega * b - omega_d * a) * sn);
    const double f = k * d + c * dd;
    if (f < 0.0) break;
    peak = std::max(peak, f);
  }
  return peak;
}

struct DropResult {
  double peak_force_n = 0.0;
  double impact_speed_m_per_s = 0.0;
  double static_force_n = 0.0;
  double static_penetration_m = 0.0;
};

// Drops the slider's sphere from `height_m` onto a box with (k, c); returns
// the peak of Σ impulse/dt over the steps and the resting force.
DropResult Drop(double dt_s, double k, double c, double height_m) {
  const RobotDescription rig = LoadRobotDescription(kSlider, "base");
  PhysicsSettings settings;
  settings.joint_limits = false;
  PhysicsWorld world(rig, settings);
  StaticBox floor{"floor", Eigen::Vector3d(0.2, 0.2, 0.1), Eigen::Isometry3d::Identity(),
                  ContactMaterial{k, c, 0.5}};
  floor.pose.translation() = Eigen::Vector3d(0, 0, -0.05);  // top face at z = 0
  const int floor_id = world.AddStaticBox(floor);
  const double radius = 0.0025;
  Eigen::VectorXd q(1), dq(1);
  q << radius + height_m;
  dq << 0.0;
  world.SetJointState(q, dq);
  DropResult r;
  const Eigen::VectorXd no_torque = Eigen::VectorXd::Zero(1);
  const int steps = static_cast<int>(std::lround(0.6 / dt_s));
  for (int s = 0; s < steps; ++s) {
    const double v_before = world.JointVelocities()(0);
    world.Step(no_torque, dt_s);
    double fz = 0.0;
    for (const ContactPoint& p : world.contacts()) {
      if (p.object_a == floor_id) fz -= p.force_on_a_n.z();
      if (p.object_b == floor_id) fz += p.force_on_a_n.z();
    }
    if (fz > 0.0 && r.impact_speed_m_per_s == 0.0) r.impact_speed_m_per_s = -v_before;
    r.peak_force_n = std::max(r.peak_force_n, fz);
    r.static_force_n = fz;
  }
  r.static_penetration_m = radius - world.JointPositions()(0);
  return r;
}

// Contact parameters of the bench's tool-on-workbench contact (bench/README.md:
// the lumped joint elasticity of the arm in series with the drill mount).
constexpr double kK = 3e4;    // N/m
constexpr double kC = 100.0;  // N·s/m, ζ ≈ 0.24 for 1.5 kg
constexpr double kMass = 1.5;
constexpr double kG = 9.81;

TEST(DropTest, PeakMatchesKelvinVoigtWithin5PercentAndIsIndependentOfDt) {
  const double h = 0.01;  // 1 cm drop: 0.44 m/s at contact
  const DropResult coarse = Drop(0.5e-3, kK, kC, h);
  const DropResult fine = Drop(0.25e-3, kK, kC, h);
  const double v0 = std::sqrt(2.0 * kG * h);
  const double analytic = KelvinVoigtPeak(kMass, kK, kC, v0, kG);
  RecordProperty("peak_0p5ms_n", std::to_string(coarse.peak_force_n));
  RecordProperty("peak_0p25ms_n", std::to_string(fine.peak_force_n));
  RecordProperty("peak_analytic_n", std::to_string(analytic));
  std::printf("drop: analytic %.3f N, dt 0.5 ms %.3f N, dt 0.25 ms %.3f N\n", analytic,
              coarse.peak_force_n, fine.peak_force_n);
  EXPECT_NEAR(coarse.peak_force_n, analytic, 0.05 * analytic);
  EXPECT_NEAR(fine.peak_force_n, analytic, 0.05 * analytic);
  EXPECT_NEAR(coarse.peak_force_n, fine.peak_force_n, 0.05 * fine.peak_force_n);
}

TEST(DropTest, RestingForceIsWeightAndPenetrationIsWeightOverStiffness) {
  const DropResult r = Drop(0.5e-3, kK, kC, 0.005);
  EXPECT_NEAR(r.static_force_n, kMass * kG, 1e-6 * kMass * kG);
  EXPECT_NEAR(r.static_penetration_m, kMass * kG / kK, 1e-3 * kMass * kG / kK);
}

TEST(DropTest, PeakFollowsTheConfiguredStiffness) {
  // Undamped surfaces of 2.5e4 and 1e5 N/m: the peak ratio is the analytic
  // one (about 1.85, not 2, because of the weight), so the configured
  // stiffness, not a solver default, sets the force.
  const double v0 = std::sqrt(2.0 * kG * 0.01);
  const double soft = Drop(0.25e-3, 2.5e4, 0.0, 0.01).peak_force_n;
  const double hard = Drop(0.25e-3, 1e5, 0.0, 0.01).peak_force_n;
  const double expected =
      KelvinVoigtPeak(kMass, 1e5, 0.0, v0, kG) / KelvinVoigtPeak(kMass, 2.5e4, 0.0, v0, kG);
  EXPECT_NEAR(hard / soft, expected, 0.05 * expected);
}

struct EnergyDrift {
  double max_drift_j = 0.0;    // max |T + U - E0| over the run
  double max_kinetic_j = 0.0;  // max T over the run
};

// Runs the unactuated Panda (no joint limits, no friction, no damping) for
// 2 s from q0 with joint velocities dq0 and returns the energy drift.
EnergyDrift RunUnactuated(const Eigen::VectorXd& q0, const Eigen::VectorXd& dq0, double dt,
                          double gravity) {
  const RobotDescription robot = LoadRobotDescription(DefaultUrdfPath(), "panda_link0");
  PhysicsSettings settings;
  settings.joint_limits = false;  // a limit constraint would remove energy
  settings.gravity_m_per_s2 = Eigen::Vector3d(0, 0, -gravity);
  PhysicsWorld world(robot, settings);
  world.SetJointState(q0, dq0);
  const double e0 = world.KineticEnergy() + world.PotentialEnergy();
  EnergyDrift r;
  for (int s = 0; s < static_cast<int>(std::lround(2.0 / dt)); ++s) {
    world.Step(Eigen::VectorXd::Zero(7), dt);
    const double kinetic = world.KineticEnergy();
    r.max_kinetic_j = std::max(r.max_kinetic_j, kinetic);
    r.max_drift_j = std::max(r.max_drift_j, std::abs(kinetic + world.PotentialEnergy() - e0));
  }
  return r;
}

// The bench's physics step (2 per 1 ms control tick).
constexpr double kPhysicsDt = 0.5e-3;

TEST(Energy, FreelySpinningPandaConservesKineticEnergyWithin1Percent) {
  // No gravity, every joint at 0.5 rad/s: the Coriolis and gyroscopic
  // coupling exchanges energy between the links, the total stays.
  Eigen::VectorXd q(7);
  q << 0.3, -0.4, 0.2, -1.8, 0.1, 1.2, 0.5;
  const EnergyDrift r = RunUnactuated(q, Eigen::VectorXd::Constant(7, 0.5), kPhysicsDt, 0.0);
  std::printf("spin: T %.4f J, max |E - E0| %.2e J (%.3f %%)\n", r.max_kinetic_j,
              r.max_drift_j, 100.0 * r.max_drift_j / r.max_kinetic_j);
  ASSERT_GT(r.max_kinetic_j, 0.5);
  EXPECT_LT(r.max_drift_j, 0.01 * r.max_kinetic_j);
}

TEST(Energy, SwingingPandaUnderGravityConservesEnergyToFirstOrderInDt) {
  // The arm hangs from its base (q2 past horizontal) and swings freely under
  // gravity, exchanging several joules between U and T; the unactuated wrist
  // whips to about 20 rad/s (8x the Panda's velocity limit), the hardest case
  // for the integrator. 1 % of the largest kinetic energy is the scale (the
  // zero of U is arbitrary). Bullet's multibody integrator is semi-implicit
  // Euler, so the drift is first order in dt: halving dt halves it. Bounds:
  // 1 % at 0.25 ms; at the bench's 0.5 ms physics step the documented bound
  // is 2 % (measured 1.23 %; the spin test above, at Panda-like speeds,
  // drifts 0.09 %).
  Eigen::VectorXd q(7);
  q << 0.2, 2.6, 0.3, -0.6, 0.2, 0.8, 0.1;
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(7);
  const EnergyDrift fine = RunUnactuated(q, rest, 0.5 * kPhysicsDt, 9.81);
  const EnergyDrift bench = RunUnactuated(q, rest, kPhysicsDt, 9.81);
  const EnergyDrift coarse = RunUnactuated(q, rest, 2.0 * kPhysicsDt, 9.81);
  std::printf("swing: max T %.3f J; max |E - E0| %.4f / %.4f / %.4f J (%.2f / %.2f / %.2f %%) "
              "at dt 0.25 / 0.5 / 1 ms\n",
              bench.max_kinetic_j, fine.max_drift_j, bench.max_drift_j, coarse.max_drift_j,
              100 * fine.max_drift_j / fine.max_kinetic_j,
              100 * bench.max_drift_j / bench.max_kinetic_j,
              100 * coarse.max_drift_j / coarse.max_kinetic_j);
  ASSERT_GT(bench.max_kinetic_j, 5.0);
  EXPECT_LT(fine.max_drift_j, 0.01 * fine.max_kinetic_j);
  EXPECT_LT(bench.max_drift_j, 0.02 * bench.max_kinetic_j);
  EXPECT_NEAR(coarse.max_drift_j / bench.max_drift_j, 2.0, 0.4);
  EXPECT_NEAR(bench.max_drift_j / fine.max_drift_j, 2.0, 0.4);
}

}  // namespace
}  // namespace faultbench
