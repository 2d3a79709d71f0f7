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

}  // namespace
}  // namespace faultbench
