#include "plugin_loader.h"

#include <gtest/gtest.h>

#include "faultbench/common/error.h"
#include "faultbench/controllers/controller_fault.h"
#include "faultbench/controllers/controller_registry.h"
#include "faultbench/controllers/energy_aware_impedance.h"
#include "test_fixtures.h"

namespace faultbench {
namespace {

std::string InputErrorOf(const std::string& path, const nlohmann::json& params = {}) {
  try {
    LoadPluginController(path, params, "cases/p.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

TEST(PluginLoader, ExamplePluginIsBitIdenticalToTheBuiltin) {
  const nlohmann::json params = {{"stiffness_translational_n_per_m", 800},
                                 {"motion_power_limit_w", 0.4}};
  std::unique_ptr<Controller> plugin = MakeController(FB_ENERGY_AWARE_PLUGIN, params, "t");
  EnergyAwareImpedance builtin(EnergyAwareImpedanceParams::FromJson(params, "t"));
  EXPECT_EQ(plugin->Name(), FB_ENERGY_AWARE_PLUGIN);
  EXPECT_EQ(plugin->TelemetryNames(), builtin.TelemetryNames());

  // Closed loop on the linear arm driven by the built-in, with varied inputs
  // (random reference jumps, pushes, force flags); the plugin sees the same.
  std::mt19937_64 rng(test::TestSeed());
  test::LinearArm arm;
  arm.mass = test::RandomMass(rng);
  arm.jacobian = test::RandomJacobian(rng);
  Reference reference;
  reference.O_T_d = test::Translated(arm.O_T_EE0, {0.2, 0.0, -0.1});
  plugin->Reset(arm.State(), arm.Model());
  builtin.Reset(arm.State(), arm.Model());
  const int ticks = static_cast<int>(test::TestCount(3000));
  for (int tick = 0; tick < ticks; ++tick) {
    if (tick % 500 == 0) reference.O_T_d = arm.O_T_EE0 * test::RandomPose(rng, 0.5, 0.2);
    reference.force_control = (tick / 250) % 2 == 1;
    reference.O_F_d << test::RandomVector3(rng, 15.0), test::RandomVector3(rng, 1.0);
    reference.phase = static_cast<TaskPhase>(tick % 5);
    RobotState state = arm.State();
    state.O_F_ext << test::RandomVector3(rng, 20.0), test::RandomVector3(rng, 2.0);
    state.tau_j = test::RandomJacobian(rng).row(0).transpose();
    const RobotModel model = arm.Model();
    const double dt = tick % 7 == 0 ? 0.0005 : 0.001;
    const Command a = plugin->Update(state, model, reference, dt);
    const Command b = builtin.Update(state, model, reference, dt);
    for (int j = 0; j < 7; ++j) ASSERT_EQ(a.tau_nm(j), b.tau_nm(j)) << "tick " << tick;
    ASSERT_EQ(a.telemetry.size(), b.telemetry.size());
    for (size_t k = 0; k < a.telemetry.size(); ++k) {
      ASSERT_EQ(a.telemetry[k], b.telemetry[k]) << "tick " << tick << " telemetry " << k;
    }
    Vector6 push = Vector6::Zero();
    if (tick % 1000 > 800) push.head<3>() = test::RandomVector3(rng, 10.0);
    arm.Step(b.tau_nm, push, dt);
  }
}

TEST(PluginLoader, PluginReportsItsOwnParameterErrors) {
  EXPECT_EQ(InputErrorOf(FB_ENERGY_AWARE_PLUGIN, {{"energy_limit_j", 1000}}),
            std::string(FB_ENERGY_AWARE_PLUGIN) +
                ": controller plugin failed to create an instance: cases/p.json: "
                "/energy_limit_j = 1000: must be in [0.001, 100] (J)");
}

TEST(PluginLoader, MissingFile) {
  EXPECT_EQ(InputErrorOf("/no/such/dir/libctl.so"),
            "/no/such/dir/libctl.so: controller plugin not found (no such file)");
}

TEST(PluginLoader, NotASharedLibrary) {
  const std::string path = std::string(FAULTBENCH_SOURCE_DIR) + "/controllers/CMakeLists.txt";
  EXPECT_EQ(InputErrorOf(path).rfind(path + ": cannot load controller plugin: ", 0), 0u);
}

TEST(PluginLoader, MissingSymbol) {
  EXPECT_EQ(InputErrorOf(FB_TEST_PLUGIN_MISSING_SYMBOL),
            std::string(FB_TEST_PLUGIN_MISSING_SYMBOL) +
                ": controller plugin lacks the symbol 'fb_controller_update'");
}

TEST(PluginLoader, AbiVersionMismatch) {
  EXPECT_EQ(InputErrorOf(FB_TEST_PLUGIN_WRONG_ABI),
            std::string(FB_TEST_PLUGIN_WRONG_ABI) +
                ": controller plugin has ABI version 999, but this faultbench implements "
                "ABI version 1");
}

TEST(PluginLoader, CreateFailureCarriesThePluginMessage) {
  EXPECT_EQ(InputErrorOf(FB_TEST_PLUGIN_CREATE_FAILS),
            std::string(FB_TEST_PLUGIN_CREATE_FAILS) +
                ": controller plugin failed to create an instance: gain out of range: "
                "force_gain = 1e9");
}

TEST(PluginLoader, NonFiniteTorqueIsAControllerFault) {
  std::unique_ptr<Controller> c = LoadPluginController(FB_TEST_PLUGIN_NAN_TORQUE, {}, "t");
  EXPECT_EQ(c->TelemetryNames(), std::vector<std::string>{"ticks_1"});
  RobotState state;
  RobotModel model;
  Reference reference;
  c->Reset(state, model);
  const Command first = c->Update(state, model, reference, 0.001);
  EXPECT_EQ(first.telemetry, std::vector<double>{0.0});
  state.time_s = 0.001;
  try {
    c->Update(state, model, reference, 0.001);
    FAIL() << "no throw";
  } catch (const ControllerFault& e) {
    EXPECT_EQ(std::string(e.what()), std::string(FB_TEST_PLUGIN_NAN_TORQUE) +
                                         ": non-finite torque tau_nm[3] = nan at t = 0.001 s");
  }
}

}  // namespace
}  // namespace faultbench
