#include "faultbench/controllers/controller_registry.h"

#include <gtest/gtest.h>

#include "faultbench/common/error.h"
#include "test_fixtures.h"

namespace faultbench {
namespace {

TEST(ControllerRegistry, BuiltinNames) {
  EXPECT_EQ(BuiltinControllerNames(),
            (std::vector<std::string>{"cartesian_impedance", "energy_aware_impedance",
                                      "hybrid_force_impedance"}));
}

TEST(ControllerRegistry, EveryBuiltinConstructsAndRuns) {
  RobotState state;
  RobotModel model;
  model.O_J_EE = test::SelectionJacobian();
  model.mass = Matrix7::Identity();
  Reference reference;
  state.O_T_EE = test::Translated(reference.O_T_d, {0.01, 0.0, 0.0});
  for (const std::string& name : BuiltinControllerNames()) {
    std::unique_ptr<Controller> c = MakeController(name, nlohmann::json(), "test");
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->Name(), name);
    c->Reset(state, model);
    const Command cmd = c->Update(state, model, reference, 0.001);
    EXPECT_EQ(cmd.telemetry.size(), c->TelemetryNames().size()) << name;
    EXPECT_EQ(c->TelemetryNames().at(0), "u_spring_j") << name;
    EXPECT_EQ(c->TelemetryNames().at(2), "e_total_j") << name;
    EXPECT_LT(cmd.tau_nm(0), 0.0) << name;  // the spring pulls back along x
  }
}

TEST(ControllerRegistry, ParametersReachTheController) {
  RobotState state;
  RobotModel model;
  model.O_J_EE = test::SelectionJacobian();
  Reference reference;
  state.O_T_EE = test::Translated(reference.O_T_d, {0.01, 0.0, 0.0});
  // The rate stage made inactive, so that τ_0 is the law's −500·0.01 exactly.
  const auto c = MakeController("cartesian_impedance",
                                nlohmann::json{{"stiffness_translational_n_per_m", 500},
                                               {"torque_rate_limit_n_m_per_s", 1e9}},
                                "t");
  EXPECT_NEAR(c->Update(state, model, reference, 0.001).tau_nm(0), -5.0, 1e-12);
}

TEST(ControllerRegistry, UnknownNameListsKnownNames) {
  try {
    MakeController("energy_awere", nlohmann::json(), "cases/a.json");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "cases/a.json: unknown controller \"energy_awere\": known controllers are "
                 "cartesian_impedance, energy_aware_impedance, hybrid_force_impedance, or a "
                 "plugin path ending in \".so\"");
  }
}

TEST(ControllerRegistry, BadParametersNameTheSource) {
  try {
    MakeController("hybrid_force_impedance", nlohmann::json{{"force_p_gain", -1}}, "--param");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--param: /force_p_gain = -1: must be in [0, 10] (1)");
  }
}

TEST(ControllerRegistry, SoPathGoesToTheLoader) {
  try {
    MakeController("/nonexistent/libx.so", nlohmann::json(), "t");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/libx.so: controller plugin not found (no such file)");
  }
}

// The registry entry is the one home of a controller's facts: its factory
// builds a controller of that name, its engage strategy and its promises
// are those of the paper's controllers (Table I parameters).
TEST(ControllerRegistry, EntriesCarryNameFactoryStrategyAndPromises) {
  ASSERT_EQ(BuiltinControllers().size(), 3u);
  for (const BuiltinController& c : BuiltinControllers()) {
    EXPECT_EQ(c.make(nlohmann::json(), "t")->Name(), c.name);
    EXPECT_EQ(FindBuiltinController(c.name), &c);
    EXPECT_EQ(EngageStrategyOf(c.name, "t"), c.strategy);
  }
  EXPECT_EQ(FindBuiltinController("no_such"), nullptr);
  EXPECT_EQ(FindBuiltinController("hybrid_force_impedance")->strategy, EngageStrategy::kForceLoop);
  EXPECT_EQ(FindBuiltinController("cartesian_impedance")->strategy, EngageStrategy::kPoseOffset);
  EXPECT_EQ(FindBuiltinController("energy_aware_impedance")->strategy,
            EngageStrategy::kPoseOffset);
  EXPECT_EQ(EngageStrategyOf("/plugins/libx.so", "t"), EngageStrategy::kPoseOffset);

  const ControllerPromises none = PromisesOf("cartesian_impedance", nlohmann::json(), "t");
  EXPECT_FALSE(none.max_e_total_j || none.tank_min_j || none.tank_max_j || none.tank_initial_j);
  // Defaults of Table I: E_max 0.7 J, tank [0.5, 5] J starting at 3 J.
  const ControllerPromises ea = PromisesOf("energy_aware_impedance", nlohmann::json(), "t");
  EXPECT_EQ(ea.max_e_total_j, 0.7);
  EXPECT_EQ(ea.tank_min_j, 0.5);
  EXPECT_EQ(ea.tank_max_j, 5.0);
  EXPECT_EQ(ea.tank_initial_j, 3.0);
  EXPECT_EQ(ea.source,
            "energy_aware_impedance parameters energy_limit_j and tank_* (paper Table I)");
  // The promises follow the parameters.
  const ControllerPromises hy = PromisesOf(
      "hybrid_force_impedance",
      nlohmann::json{{"tank_energy_max_j", 4.0}, {"tank_energy_initial_j", 2.0}}, "t");
  EXPECT_FALSE(hy.max_e_total_j.has_value());
  EXPECT_EQ(hy.tank_min_j, 0.5);
  EXPECT_EQ(hy.tank_max_j, 4.0);
  EXPECT_EQ(hy.tank_initial_j, 2.0);
  EXPECT_EQ(hy.source, "hybrid_force_impedance parameters tank_* (paper Table I)");
  EXPECT_EQ(PromisesOf("energy_aware_impedance", nlohmann::json{{"energy_limit_j", 0.25}}, "t")
                .max_e_total_j,
            0.25);
  // A plugin's promises come from the plugin itself (plugin_loader_test):
  // asking a missing one is the loader's error.
  EXPECT_THROW(PromisesOf("/plugins/libx.so", nlohmann::json(), "t"), InputError);
  EXPECT_TRUE(none.declared);
  EXPECT_EQ(none.declared_by, "registry entry cartesian_impedance");
}

TEST(ControllerRegistry, StrategyAndPromisesOfAnUnknownNameOrBadParametersAreInputErrors) {
  const std::string unknown =
      "c.json: unknown controller \"nope\": known controllers are cartesian_impedance, "
      "energy_aware_impedance, hybrid_force_impedance, or a plugin path ending in \".so\"";
  try {
    EngageStrategyOf("nope", "c.json");
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), unknown);
  }
  try {
    PromisesOf("nope", nlohmann::json(), "c.json");
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), unknown);
  }
  try {
    PromisesOf("energy_aware_impedance", nlohmann::json{{"energy_limit_j", -1}}, "c.json");
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "c.json: /energy_limit_j = -1: must be in [0.001, 100] (J)");
  }
}

}  // namespace
}  // namespace faultbench
