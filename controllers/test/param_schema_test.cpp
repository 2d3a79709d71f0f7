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

// Every parameter of each params struct by key, read member by member (the
// test's own mapping, independent of the controllers' field tables).
// The keys all three structs have.
template <class Params>
json SpringMembers(const Params& p) {
  return {{"stiffness_translational_n_per_m", p.stiffness_translational_n_per_m},
          {"stiffness_rotational_n_m_per_rad", p.stiffness_rotational_n_m_per_rad},
          {"stiffness_coupling_n_per_rad", p.stiffness_coupling_n_per_rad},
          {"joint_damping_n_m_s_per_rad", p.joint_damping_n_m_s_per_rad},
          {"torque_rate_limit_n_m_per_s", p.torque_rate_limit_n_m_per_s}};
}

json Members(const CartesianImpedanceParams& p) { return SpringMembers(p); }

json TankMembers(const EnergyTankParams& t) {
  return {{"tank_energy_max_j", t.energy_max_j},
          {"tank_energy_min_j", t.energy_min_j},
          {"tank_energy_initial_j", t.energy_initial_j},
          {"tank_power_min_w", t.power_min_w}};
}

json Members(const EnergyAwareImpedanceParams& p) {
  json j = SpringMembers(p);
  j.update({{"energy_limit_j", p.energy_limit_j}, {"motion_power_limit_w", p.motion_power_limit_w}});
  j.update(TankMembers(p.tank));
  return j;
}

json Members(const HybridForceImpedanceParams& p) {
  json j = SpringMembers(p);
  j.update({{"force_p_gain", p.force_p_gain},
            {"force_i_gain_per_s", p.force_i_gain_per_s},
            {"force_integral_limit_n", p.force_integral_limit_n},
            {"force_filter_time_constant_s", p.force_filter_time_constant_s}});
  j.update(TankMembers(p.tank));
  return j;
}

// The documented defaults (controllers/README.md): paper Table I for the
// stiffness, damping, energy and power bounds and the tank; 999 N·m/s rate
// limit and the hybrid force-loop gains are the bench's own.
const json kTankDefaults = {{"tank_energy_max_j", 5.0},
                            {"tank_energy_min_j", 0.5},
                            {"tank_energy_initial_j", 3.0},
                            {"tank_power_min_w", -0.175}};

json CartesianDefaults() {
  return {{"stiffness_translational_n_per_m", 900.0},
          {"stiffness_rotational_n_m_per_rad", 40.0},
          {"stiffness_coupling_n_per_rad", 0.0},
          {"joint_damping_n_m_s_per_rad", 5.0},
          {"torque_rate_limit_n_m_per_s", 999.0}};
}

json EnergyAwareDefaults() {
  json j = CartesianDefaults();
  j["energy_limit_j"] = 0.7;
  j["motion_power_limit_w"] = 0.5;
  j.update(kTankDefaults);
  return j;
}

json HybridDefaults() {
  json j = CartesianDefaults();
  j["stiffness_translational_n_per_m"] = 100.0;
  j["stiffness_rotational_n_m_per_rad"] = 10.0;
  j["force_p_gain"] = 0.2;
  j["force_i_gain_per_s"] = 5.0;
  j["force_integral_limit_n"] = 10.0;
  j["force_filter_time_constant_s"] = 0.005;
  j.update(kTankDefaults);
  return j;
}

// Valid values that differ from every default (and from each other).
json Other(const json& defaults) {
  const json all = {{"stiffness_translational_n_per_m", 800.0},
                    {"stiffness_rotational_n_m_per_rad", 30.0},
                    {"stiffness_coupling_n_per_rad", 1.0},
                    {"joint_damping_n_m_s_per_rad", 4.0},
                    {"torque_rate_limit_n_m_per_s", 500.0},
                    {"energy_limit_j", 0.6},
                    {"motion_power_limit_w", 0.4},
                    {"force_p_gain", 0.3},
                    {"force_i_gain_per_s", 4.5},
                    {"force_integral_limit_n", 9.0},
                    {"force_filter_time_constant_s", 0.004},
                    {"tank_energy_max_j", 6.0},
                    {"tank_energy_min_j", 0.4},
                    {"tank_energy_initial_j", 2.0},
                    {"tank_power_min_w", -0.2}};
  json j;
  for (const auto& [key, value] : defaults.items()) j[key] = all.at(key);
  return j;
}

// The default-constructed struct (what Controller(params = {}) uses), the
// schema's defaults, and FromJson(null) all equal the documented defaults;
// and every key is read into its own member.
template <class Params>
void ExpectDefaultsAndKeys(const json& documented) {
  EXPECT_EQ(Members(Params{}), documented) << "default-constructed struct";
  EXPECT_EQ(Params::Schema().Defaults(), documented) << "schema defaults";
  EXPECT_EQ(Members(Params::FromJson(json(), "d")), documented) << "FromJson(null)";
  const json other = Other(documented);
  EXPECT_EQ(Members(Params::FromJson(other, "d")), other) << "FromJson(every key set)";
}

TEST(ParamSchema, CartesianImpedanceDefaultsAreTheDocumentedOnes) {
  ExpectDefaultsAndKeys<CartesianImpedanceParams>(CartesianDefaults());
}

TEST(ParamSchema, EnergyAwareImpedanceDefaultsAreTheDocumentedOnes) {
  ExpectDefaultsAndKeys<EnergyAwareImpedanceParams>(EnergyAwareDefaults());
}

TEST(ParamSchema, HybridForceImpedanceDefaultsAreTheDocumentedOnes) {
  ExpectDefaultsAndKeys<HybridForceImpedanceParams>(HybridDefaults());
}

}  // namespace
}  // namespace faultbench
