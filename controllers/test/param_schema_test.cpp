#include "faultbench/controllers/param_schema.h"

#include <functional>

#include <gtest/gtest.h>

#include "faultbench/common/error.h"
#include "faultbench/controllers/cartesian_impedance.h"
#include "faultbench/controllers/energy_aware_impedance.h"
#include "faultbench/controllers/hybrid_force_impedance.h"

namespace faultbench {
namespace {

using nlohmann::json;

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

ParamSchema TwoParams() {
  return ParamSchema({{"stiffness_translational_n_per_m", 900.0, 0.0, 10000.0, "N/m", ""},
                      {"gain", 0.5, 0.0, 1.0, "1", ""}});
}

TEST(ParamSchema, DefaultsWhenNullOrEmpty) {
  const ParamSchema schema = TwoParams();
  EXPECT_EQ(schema.Parse(json(), "x").Get("stiffness_translational_n_per_m"), 900.0);
  EXPECT_EQ(schema.Parse(json::object(), "x").Get("gain"), 0.5);
  EXPECT_EQ(schema.Defaults(), json({{"stiffness_translational_n_per_m", 900.0}, {"gain", 0.5}}));
}

TEST(ParamSchema, AcceptsValuesAndIntegersAtTheBounds) {
  const ParamValues v = TwoParams().Parse(
      json{{"stiffness_translational_n_per_m", 10000}, {"gain", 0.0}}, "x");
  EXPECT_EQ(v.Get("stiffness_translational_n_per_m"), 10000.0);
  EXPECT_EQ(v.Get("gain"), 0.0);
}

TEST(ParamSchema, OutOfRangeMessage) {
  EXPECT_EQ(MessageOf([] {
              TwoParams().Parse(json{{"stiffness_translational_n_per_m", -3}},
                                "faults/cases/x.json");
            }),
            "faults/cases/x.json: /stiffness_translational_n_per_m = -3: must be in [0, 10000] (N/m)");
  EXPECT_EQ(MessageOf([] { TwoParams().Parse(json{{"gain", 1.5}}, "--param"); }),
            "--param: /gain = 1.5: must be in [0, 1] (1)");
}

TEST(ParamSchema, WrongTypeMessage) {
  EXPECT_EQ(MessageOf([] { TwoParams().Parse(json{{"gain", "high"}}, "--param"); }),
            "--param: /gain = \"high\": must be a number in [0, 1] (1)");
  EXPECT_EQ(MessageOf([] { TwoParams().Parse(json{{"gain", true}}, "--param"); }),
            "--param: /gain = true: must be a number in [0, 1] (1)");
  EXPECT_EQ(MessageOf([] { TwoParams().Parse(json::array({1, 2}), "c.json"); }),
            "c.json: / = [1,2]: must be a JSON object of controller parameters");
}

TEST(ParamSchema, UnknownKeyMessageListsKnownKeys) {
  EXPECT_EQ(MessageOf([] { TwoParams().Parse(json{{"stifness", 1}}, "c.json"); }),
            "c.json: /stifness = 1: unknown parameter; known parameters: "
            "stiffness_translational_n_per_m, gain");
  // JSON pointer escaping (RFC 6901).
  EXPECT_EQ(MessageOf([] { TwoParams().Parse(json{{"a/b~c", 1}}, "c.json"); }).substr(0, 20),
            "c.json: /a~1b~0c = 1");
}

TEST(ParamSchema, ControllerParametersUseTheSchema) {
  EXPECT_EQ(MessageOf([] {
              EnergyAwareImpedanceParams::FromJson(json{{"energy_limit_j", -1}}, "case.json");
            }),
            "case.json: /energy_limit_j = -1: must be in [0.001, 100] (J)");
  EXPECT_EQ(MessageOf([] {
              HybridForceImpedanceParams::FromJson(json{{"tank_power_min_w", 0.1}}, "case.json");
            }),
            "case.json: /tank_power_min_w = 0.1: must be in [-1000, 0] (W)");
  EXPECT_EQ(MessageOf([] {
              CartesianImpedanceParams::FromJson(json{{"lambda", 1}}, "case.json");
            }).rfind("case.json: /lambda = 1: unknown parameter; known parameters: "
                     "stiffness_translational_n_per_m, ", 0),
            0u);
}

TEST(ParamSchema, CrossChecks) {
  EXPECT_EQ(MessageOf([] {
              EnergyAwareImpedanceParams::FromJson(json{{"tank_energy_initial_j", 6}}, "c.json");
            }),
            "c.json: /tank_energy_initial_j = 6: must be in [tank_energy_min_j, "
            "tank_energy_max_j] = [0.5, 5] (J)");
  EXPECT_EQ(MessageOf([] {
              CartesianImpedanceParams::FromJson(json{{"stiffness_coupling_n_per_rad", 200}},
                                                 "c.json");
            }),
            "c.json: /stiffness_coupling_n_per_rad = 200: must satisfy k_c^2 <= "
            "stiffness_translational_n_per_m * stiffness_rotational_n_m_per_rad = 36000 so "
            "that K is positive semidefinite (N/rad)");
}

TEST(ParamSchema, TableIDefaults) {
  const EnergyAwareImpedanceParams e = EnergyAwareImpedanceParams::FromJson(json(), "d");
  EXPECT_EQ(e.stiffness_translational_n_per_m, 900.0);
  EXPECT_EQ(e.stiffness_rotational_n_m_per_rad, 40.0);
  EXPECT_EQ(e.stiffness_coupling_n_per_rad, 0.0);
  EXPECT_EQ(e.joint_damping_n_m_s_per_rad, 5.0);
  EXPECT_EQ(e.energy_limit_j, 0.7);
  EXPECT_EQ(e.motion_power_limit_w, 0.5);
  EXPECT_EQ(e.tank.energy_max_j, 5.0);
  EXPECT_EQ(e.tank.energy_min_j, 0.5);
  EXPECT_EQ(e.tank.energy_initial_j, 3.0);
  EXPECT_EQ(e.tank.power_min_w, -0.175);
  const HybridForceImpedanceParams h = HybridForceImpedanceParams::FromJson(json(), "d");
  EXPECT_EQ(h.stiffness_translational_n_per_m, 100.0);
  EXPECT_EQ(h.stiffness_rotational_n_m_per_rad, 10.0);
  EXPECT_EQ(h.tank.power_min_w, -0.175);
  const CartesianImpedanceParams c = CartesianImpedanceParams::FromJson(json(), "d");
  EXPECT_EQ(c.stiffness_translational_n_per_m, 900.0);
  EXPECT_EQ(c.stiffness_rotational_n_m_per_rad, 40.0);
  EXPECT_EQ(c.joint_damping_n_m_s_per_rad, 5.0);
}

}  // namespace
}  // namespace faultbench
