#include "faultbench/controllers/energy_tank.h"

#include <gtest/gtest.h>

#include "faultbench/common/error.h"
#include "test_fixtures.h"

namespace faultbench {
namespace {

const EnergyTankParams kTableI{};  // Ē = 5 J, E̲ = 0.5 J, E(0) = 3 J, P̲ = −0.175 W

TEST(EnergyTank, DrawSwitchKAtBothBounds) {
  // Eq. (12): k = 0 iff P_task <= 0 and E_tank <= E̲.
  EXPECT_EQ(TankDrawSwitch(-1.0, 0.5, kTableI), 0.0);
  EXPECT_EQ(TankDrawSwitch(0.0, 0.5, kTableI), 0.0);
  EXPECT_EQ(TankDrawSwitch(-1.0, 0.4, kTableI), 0.0);
  EXPECT_EQ(TankDrawSwitch(+1.0, 0.5, kTableI), 1.0);  // filling an empty tank is fine
  EXPECT_EQ(TankDrawSwitch(-1.0, 0.5000001, kTableI), 1.0);
  EXPECT_EQ(TankDrawSwitch(-1.0, 5.0, kTableI), 1.0);  // full tank may be drawn
}

TEST(EnergyTank, FillSwitchJAtBothBounds) {
  // Eq. (12): j = 0 iff P_task >= 0 and E_tank >= Ē.
  EXPECT_EQ(TankFillSwitch(+1.0, 5.0, kTableI), 0.0);
  EXPECT_EQ(TankFillSwitch(0.0, 5.0, kTableI), 0.0);
  EXPECT_EQ(TankFillSwitch(-1.0, 5.0, kTableI), 1.0);  // drawing a full tank is fine
  EXPECT_EQ(TankFillSwitch(+1.0, 4.9999999, kTableI), 1.0);
  EXPECT_EQ(TankFillSwitch(+1.0, 0.5, kTableI), 1.0);
}

TEST(EnergyTank, PowerScalingGammaBelowAndAbovePLimit) {
  // Eq. (13): γ = P̲/P_task if P_task < P̲ <= 0, else 1.
  EXPECT_DOUBLE_EQ(TankPowerScaling(-0.35, kTableI), 0.5);
  EXPECT_DOUBLE_EQ(TankPowerScaling(-1.75, kTableI), 0.1);
  EXPECT_EQ(TankPowerScaling(-0.175, kTableI), 1.0);  // at the limit: not below
  EXPECT_EQ(TankPowerScaling(-0.1, kTableI), 1.0);
  EXPECT_EQ(TankPowerScaling(+2.0, kTableI), 1.0);
}

TEST(EnergyTank, StepIntegratesRegulatedFlow) {
  EnergyTank tank(kTableI);
  // Draw 0.35 W for 1 ms: γ = 0.5, flow = −0.175 W, E = 3 − 0.000175 J.
  TankStep s = tank.Step(-0.35, 0.001);
  EXPECT_DOUBLE_EQ(s.power_scaling, 0.5);
  EXPECT_DOUBLE_EQ(s.flow_w, -0.175);
  EXPECT_DOUBLE_EQ(tank.energy_j(), 3.0 - 0.000175);
  // Fill 2 W for 1 ms: j = 1, unscaled.
  s = tank.Step(2.0, 0.001);
  EXPECT_EQ(s.power_scaling, 1.0);
  EXPECT_DOUBLE_EQ(s.flow_w, 2.0);
  EXPECT_DOUBLE_EQ(tank.energy_j(), 3.0 - 0.000175 + 0.002);
  // No power: nothing scaled, nothing drawn.
  s = tank.Step(0.0, 0.001);
  EXPECT_EQ(s.power_scaling, 1.0);
  EXPECT_EQ(s.flow_w, 0.0);
  tank.Reset();
  EXPECT_EQ(tank.energy_j(), 3.0);
}

TEST(EnergyTank, EmptyTankRefusesToInjectButAbsorbs) {
  EnergyTankParams p = kTableI;
  p.energy_initial_j = 0.5;
  EnergyTank tank(p);
  TankStep s = tank.Step(-0.1, 0.001);
  EXPECT_EQ(s.draw_switch, 0.0);
  EXPECT_EQ(s.power_scaling, 0.0);  // the injecting wrench is switched off
  EXPECT_EQ(s.flow_w, 0.0);
  EXPECT_EQ(tank.energy_j(), 0.5);
  s = tank.Step(+0.1, 0.001);
  EXPECT_EQ(s.power_scaling, 1.0);
  EXPECT_DOUBLE_EQ(tank.energy_j(), 0.5001);
}

TEST(EnergyTank, FullTankDissipatesSurplus) {
  EnergyTankParams p = kTableI;
  p.energy_initial_j = 5.0;
  EnergyTank tank(p);
  const TankStep s = tank.Step(+3.0, 0.001);
  EXPECT_EQ(s.fill_switch, 0.0);
  EXPECT_EQ(s.flow_w, 0.0);
  EXPECT_EQ(s.power_scaling, 1.0);
  EXPECT_EQ(tank.energy_j(), 5.0);
}

TEST(EnergyTank, LandsExactlyOnTheBoundInsteadOfOvershooting) {
  EnergyTankParams p = kTableI;
  p.energy_initial_j = 0.5 + 0.0001;  // less than one tick at −0.175 W
  EnergyTank tank(p);
  TankStep s = tank.Step(-1.0, 0.001);  // γ = 0.175: wants 0.000175 J, has 0.0001 J
  EXPECT_EQ(tank.energy_j(), 0.5);
  EXPECT_NEAR(s.draw_switch, 0.0001 / 0.000175, 1e-9);
  EXPECT_NEAR(s.power_scaling, 0.1, 1e-9);  // = drawn / (|P| dt)
  EXPECT_NEAR(s.flow_w * 0.001, -0.0001, 1e-15);

  p.energy_initial_j = 5.0 - 0.0001;
  EnergyTank full(p);
  s = full.Step(+1.0, 0.001);
  EXPECT_EQ(full.energy_j(), 5.0);
  EXPECT_NEAR(s.fill_switch, 0.1, 1e-9);
}

TEST(EnergyTank, NeverLeavesItsBoundsRandomized) {
  // Property: for any demand sequence E_tank stays in [E̲, Ē], the energy the
  // regulated wrench injects (−γ P_task dt for P_task < 0) equals what the
  // tank lost, and the injected power never exceeds |P̲_tank|.
  // FAULTBENCH_TEST_SEED / FAULTBENCH_TEST_COUNT override seed and steps.
  std::mt19937_64 rng(test::TestSeed());
  const std::uint64_t steps = test::TestCount(200000);
  EnergyTankParams p = kTableI;
  p.energy_max_j = 0.6;  // small tank so both bounds are hit often
  p.energy_initial_j = 0.55;
  EnergyTank tank(p);
  double injected_j = 0.0;
  double stored_j = 0.0;
  int hits_min = 0;
  int hits_max = 0;
  bool draining = true;
  for (std::uint64_t i = 0; i < steps; ++i) {
    // Long draining and filling phases, random magnitudes, some zero demand.
    if (test::Uniform(rng, 0.0, 1.0) < 0.001) draining = !draining;
    const double scale = test::Uniform(rng, 0.0, 1.0) < 0.5 ? 0.1 : 50.0;
    const double magnitude = test::Uniform(rng, 0.0, 1.0) < 0.05 ? 0.0 : test::Uniform(rng, 0.0, scale);
    const double demand = draining ? -magnitude : 0.2 * magnitude;
    const double dt = test::Uniform(rng, 1e-4, 2e-3);
    const double before = tank.energy_j();
    const TankStep s = tank.Step(demand, dt);
    ASSERT_GE(tank.energy_j(), p.energy_min_j) << "step " << i;
    ASSERT_LE(tank.energy_j(), p.energy_max_j) << "step " << i;
    ASSERT_GE(s.power_scaling, 0.0);
    ASSERT_LE(s.power_scaling, 1.0);
    if (demand < 0.0) {
      const double injected_w = -s.power_scaling * demand;
      ASSERT_LE(injected_w, -p.power_min_w * (1.0 + 1e-12)) << "step " << i;
      injected_j += injected_w * dt;
      ASSERT_NEAR(before - tank.energy_j(), injected_w * dt, 1e-12) << "step " << i;
    } else {
      stored_j += tank.energy_j() - before;
      ASSERT_LE(tank.energy_j() - before, demand * dt + 1e-15);
    }
    hits_min += tank.energy_j() == p.energy_min_j;
    hits_max += tank.energy_j() == p.energy_max_j;
  }
  // Passivity: what was injected came from the initial level and what was stored.
  EXPECT_NEAR(injected_j, p.energy_initial_j + stored_j - tank.energy_j(), 1e-6);
  EXPECT_GT(hits_min, 0);
  EXPECT_GT(hits_max, 0);
}

TEST(EnergyTank, RejectsUnorderedBoundsAsInternalError) {
  EnergyTankParams p = kTableI;
  p.energy_initial_j = 6.0;
  EXPECT_THROW(EnergyTank{p}, InternalError);
}

}  // namespace
}  // namespace faultbench
