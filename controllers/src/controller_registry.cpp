#include "faultbench/controllers/controller_registry.h"

#include "faultbench/common/error.h"
#include "faultbench/controllers/cartesian_impedance.h"
#include "faultbench/controllers/energy_aware_impedance.h"
#include "faultbench/controllers/hybrid_force_impedance.h"
#include "plugin_loader.h"

namespace faultbench {
namespace {

void TankPromises(const EnergyTankParams& t, ControllerPromises* p) {
  p->tank_min_j = t.energy_min_j;
  p->tank_max_j = t.energy_max_j;
  p->tank_initial_j = t.energy_initial_j;
  p->tank_power_min_w = t.power_min_w;
}

std::vector<BuiltinController> MakeTable() {
  std::vector<BuiltinController> table;
  // The impedance controller promises nothing about its energy.
  table.push_back({CartesianImpedance::kName, EngageStrategy::kPoseOffset,
                   [](const nlohmann::json& params, const std::string& source) {
                     return std::make_unique<CartesianImpedance>(
                         CartesianImpedanceParams::FromJson(params, source));
                   },
                   [](const nlohmann::json& params, const std::string& source) {
                     CartesianImpedanceParams::FromJson(params, source);  // validates
                     return ControllerPromises{};
                   }});
  table.push_back({EnergyAwareImpedance::kName, EngageStrategy::kPoseOffset,
                   [](const nlohmann::json& params, const std::string& source) {
                     return std::make_unique<EnergyAwareImpedance>(
                         EnergyAwareImpedanceParams::FromJson(params, source));
                   },
                   [](const nlohmann::json& params, const std::string& source) {
                     ControllerPromises out = EnergyAwareImpedancePromises(
                         EnergyAwareImpedanceParams::FromJson(params, source));
                     out.source =
                         "energy_aware_impedance parameters energy_limit_j and tank_* (paper "
                         "Table I)";
                     return out;
                   }});
  // The hybrid controller engages with its own force loop.
  table.push_back({HybridForceImpedance::kName, EngageStrategy::kForceLoop,
                   [](const nlohmann::json& params, const std::string& source) {
                     return std::make_unique<HybridForceImpedance>(
                         HybridForceImpedanceParams::FromJson(params, source));
                   },
                   [](const nlohmann::json& params, const std::string& source) {
                     ControllerPromises out;
                     TankPromises(HybridForceImpedanceParams::FromJson(params, source).tank, &out);
                     // The tank powers only the force loop; the constant-stiffness
                     // spring is not tank-powered: tank_powers_all stays false.
                     out.source = "hybrid_force_impedance parameters tank_* (paper Table I)";
                     return out;
                   }});
  return table;
}

[[noreturn]] void ThrowUnknown(std::string_view name, const std::string& source_label) {
  std::string known;
  for (const std::string& n : BuiltinControllerNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError(source_label + ": unknown controller \"" + std::string(name) +
                   "\": known controllers are " + known + ", or a plugin path ending in \".so\"");
}

}  // namespace

const std::vector<BuiltinController>& BuiltinControllers() {
  static const std::vector<BuiltinController> table = MakeTable();
  return table;
}

const BuiltinController* FindBuiltinController(std::string_view name) {
  for (const BuiltinController& c : BuiltinControllers()) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

std::vector<std::string> BuiltinControllerNames() {
  std::vector<std::string> names;
  for (const BuiltinController& c : BuiltinControllers()) names.push_back(c.name);
  return names;
}

EngageStrategy EngageStrategyOf(std::string_view name_or_path, const std::string& source_label) {
  if (name_or_path.ends_with(".so")) return EngageStrategy::kPoseOffset;
  const BuiltinController* c = FindBuiltinController(name_or_path);
  if (c == nullptr) ThrowUnknown(name_or_path, source_label);
  return c->strategy;
}

ControllerPromises PromisesOf(std::string_view name_or_path, const nlohmann::json& params,
                              const std::string& source_label) {
  if (name_or_path.ends_with(".so")) {
    return PluginPromises(std::string(name_or_path), params, source_label);
  }
  const BuiltinController* c = FindBuiltinController(name_or_path);
  if (c == nullptr) ThrowUnknown(name_or_path, source_label);
  ControllerPromises p = c->promises(params, source_label);
  p.declared = true;
  p.declared_by = "registry entry " + c->name;
  return p;
}

std::unique_ptr<Controller> MakeController(std::string_view name_or_path,
                                           const nlohmann::json& params,
                                           const std::string& source_label) {
  if (name_or_path.ends_with(".so")) {
    return LoadPluginController(std::string(name_or_path), params, source_label);
  }
  const BuiltinController* c = FindBuiltinController(name_or_path);
  if (c == nullptr) ThrowUnknown(name_or_path, source_label);
  return c->make(params, source_label);
}

}  // namespace faultbench
