#include "plugin_loader.h"

#include <gtest/gtest.h>

#include "faultbench/common/error.h"
#include "faultbench/controllers/controller_abi.h"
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

namespace faultbench {
namespace {

TEST(PluginPromises, ExamplePluginDeclaresWhatItsBuiltinTwinDeclares) {
  const nlohmann::json params = {{"energy_limit_j", 0.65},
                                 {"motion_power_limit_w", 0.4},
                                 {"stiffness_translational_n_per_m", 800}};
  const ControllerPromises plugin = PromisesOf(FB_ENERGY_AWARE_PLUGIN, params, "t");
  const ControllerPromises builtin = PromisesOf("energy_aware_impedance", params, "t");
  EXPECT_TRUE(plugin.declared);
  EXPECT_EQ(plugin.declared_by, std::string(FB_ENERGY_AWARE_PLUGIN) + ": fb_controller_promises v2");
  EXPECT_EQ(builtin.declared_by, "registry entry energy_aware_impedance");
  // The values the parameters give (an oracle written out, not the shared function).
  EXPECT_EQ(plugin.max_e_total_j, 0.65);
  EXPECT_EQ(plugin.max_power_w, 0.4);
  EXPECT_EQ(plugin.tank_min_j, 0.5);
  EXPECT_EQ(plugin.tank_max_j, 5.0);
  EXPECT_EQ(plugin.tank_initial_j, 3.0);
  EXPECT_EQ(plugin.stiffness_translational_n_per_m, 800.0);
  EXPECT_EQ(plugin.stiffness_rotational_nm_per_rad, 40.0);
  EXPECT_EQ(plugin.tank_power_min_w, -0.175);
  EXPECT_TRUE(plugin.tank_powers_all);
  EXPECT_EQ(builtin.tank_powers_all, plugin.tank_powers_all);
  EXPECT_EQ(builtin.tank_power_min_w, plugin.tank_power_min_w);
  for (const ControllerPromises* p : {&builtin}) {
    EXPECT_EQ(p->max_e_total_j, plugin.max_e_total_j);
    EXPECT_EQ(p->max_power_w, plugin.max_power_w);
    EXPECT_EQ(p->tank_min_j, plugin.tank_min_j);
    EXPECT_EQ(p->tank_max_j, plugin.tank_max_j);
    EXPECT_EQ(p->tank_initial_j, plugin.tank_initial_j);
    EXPECT_EQ(p->stiffness_translational_n_per_m, plugin.stiffness_translational_n_per_m);
    EXPECT_EQ(p->stiffness_rotational_nm_per_rad, plugin.stiffness_rotational_nm_per_rad);
  }
  // A coupled spring is not isotropic per part: no stiffness declared.
  const ControllerPromises coupled =
      PromisesOf(FB_ENERGY_AWARE_PLUGIN, {{"stiffness_coupling_n_per_rad", 1.0}}, "t");
  EXPECT_FALSE(coupled.stiffness_translational_n_per_m);
  // Bad parameters are the plugin's own InputError-turned-message.
  EXPECT_THROW(PromisesOf(FB_ENERGY_AWARE_PLUGIN, {{"energy_limit_j", -1}}, "t"), InputError);
}

TEST(PluginPromises, APluginOfTheFirstAbiLoadsAndDeclaresNothing) {
  // The NaN-torque test plugin is a complete ABI-1 plugin without the symbol.
  const ControllerPromises p = PromisesOf(FB_TEST_PLUGIN_NAN_TORQUE, {}, "t");
  EXPECT_FALSE(p.declared);
  EXPECT_EQ(p.declared_by, std::string(FB_TEST_PLUGIN_NAN_TORQUE) +
                               ": no promises declared (the plugin exports no "
                               "fb_controller_promises)");
  EXPECT_FALSE(p.max_e_total_j);
  EXPECT_FALSE(p.tank_initial_j);
  EXPECT_NO_THROW(LoadPluginController(FB_TEST_PLUGIN_NAN_TORQUE, {}, "t"));
}

TEST(PluginPromises, BuiltinsDeclareThroughTheirRegistryEntry) {
  const ControllerPromises c = PromisesOf("cartesian_impedance", {}, "t");
  EXPECT_TRUE(c.declared);
  EXPECT_EQ(c.declared_by, "registry entry cartesian_impedance");
  EXPECT_FALSE(c.max_e_total_j);
  const ControllerPromises h = PromisesOf("hybrid_force_impedance", {}, "t");
  EXPECT_TRUE(h.declared);
  EXPECT_EQ(h.tank_initial_j, 3.0);
  EXPECT_EQ(h.tank_power_min_w, -0.175);
  // Its tank powers only the force loop, not the constant-stiffness spring.
  EXPECT_FALSE(h.tank_powers_all);
  EXPECT_FALSE(c.tank_powers_all);
  EXPECT_TRUE(PromisesOf("energy_aware_impedance", {}, "t").tank_powers_all);
}

}  // namespace
}  // namespace faultbench

namespace faultbench {
namespace {

std::string PromiseErrorOf(const std::string& fault) {
  try {
    PluginPromises(FB_TEST_PLUGIN_BAD_PROMISES, {{"fault", fault}}, "t");
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

TEST(PluginPromises, BadDeclarationsAreInputErrorsNamingThePlugin) {
  const std::string where = std::string(FB_TEST_PLUGIN_BAD_PROMISES) + ": fb_controller_promises";
  const ControllerPromises ok = PluginPromises(FB_TEST_PLUGIN_BAD_PROMISES, {{"fault", "none"}}, "t");
  EXPECT_TRUE(ok.declared);
  EXPECT_EQ(ok.max_e_total_j, 0.7);
  EXPECT_FALSE(ok.max_power_w);  // no bit, no promise
  EXPECT_EQ(PromiseErrorOf("fails"), where + " failed: cannot tell");
  // Version 2: the tank's power limit and "the tank powers all of it".
  const ControllerPromises v2 = PluginPromises(FB_TEST_PLUGIN_BAD_PROMISES, {{"fault", "v2"}}, "t");
  EXPECT_TRUE(v2.tank_powers_all);
  EXPECT_EQ(v2.tank_power_min_w, -0.175);
  EXPECT_EQ(v2.declared_by, std::string(FB_TEST_PLUGIN_BAD_PROMISES) + ": fb_controller_promises v2");
  // A plugin built against version 1 still loads, with its version-1 promises.
  const ControllerPromises v1 = PluginPromises(FB_TEST_PLUGIN_BAD_PROMISES, {{"fault", "v1_ok"}}, "t");
  EXPECT_EQ(v1.declared_by, std::string(FB_TEST_PLUGIN_BAD_PROMISES) + ": fb_controller_promises v1");
  EXPECT_EQ(v1.max_e_total_j, 0.7);
  EXPECT_EQ(v1.tank_initial_j, 3.0);
  EXPECT_FALSE(v1.tank_powers_all);
  EXPECT_FALSE(ok.tank_powers_all);
  EXPECT_FALSE(ok.tank_power_min_w);
  EXPECT_EQ(PromiseErrorOf("version"),
            where + ": version = 7: this faultbench knows promises versions 1 to 2");
  EXPECT_EQ(PromiseErrorOf("bits"),
            where + ": declared = 0x21d: unknown bits 0x200 (known in version 2: 0xff)");
  EXPECT_EQ(PromiseErrorOf("v1_new_bit"),
            where + ": declared = 0x9d: unknown bits 0x80 (known in version 1: 0x3f)");
  EXPECT_EQ(PromiseErrorOf("pmin_positive"),
            where + ": tank_power_min_w = 0.100000 W: must be <= 0 (the most negative tank "
                    "flow, P_tank lower limit)");
  EXPECT_EQ(PromiseErrorOf("all_without_tank"),
            where + ": declared = 0x99: FB_PROMISE_TANK_POWERS_ALL needs FB_PROMISE_TANK_MIN "
                    "and FB_PROMISE_PASSIVITY (the bound E_tank(0) - tank_min_j)");
  EXPECT_EQ(PromiseErrorOf("size"), where + ": struct_size = 8: must stay " +
                                        std::to_string(sizeof(fb_promises)) +
                                        " (the size the bench wrote)");
  EXPECT_EQ(PromiseErrorOf("nan"), where + ": max_e_total_j = nan: a declared promise must be finite");
  EXPECT_EQ(PromiseErrorOf("order"), where + ": tank_min_j, tank_initial_j, tank_max_j = 0.500000, "
                                             "6.000000, 5.000000 J: must be ordered min <= initial <= max");
}

}  // namespace
}  // namespace faultbench
