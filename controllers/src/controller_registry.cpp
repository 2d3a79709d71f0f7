#include "faultbench/controllers/controller_registry.h"

#include "faultbench/common/error.h"
#include "faultbench/controllers/cartesian_impedance.h"
#include "faultbench/controllers/energy_aware_impedance.h"
#include "faultbench/controllers/hybrid_force_impedance.h"
#include "plugin_loader.h"

namespace faultbench {

std::vector<std::string> BuiltinControllerNames() {
  return {CartesianImpedance::kName, EnergyAwareImpedance::kName, HybridForceImpedance::kName};
}

std::unique_ptr<Controller> MakeController(std::string_view name_or_path,
                                           const nlohmann::json& params,
                                           const std::string& source_label) {
  if (name_or_path.ends_with(".so")) {
    return LoadPluginController(std::string(name_or_path), params, source_label);
  }
  if (name_or_path == CartesianImpedance::kName) {
    return std::make_unique<CartesianImpedance>(
        CartesianImpedanceParams::FromJson(params, source_label));
  }
  if (name_or_path == EnergyAwareImpedance::kName) {
    return std::make_unique<EnergyAwareImpedance>(
        EnergyAwareImpedanceParams::FromJson(params, source_label));
  }
  if (name_or_path == HybridForceImpedance::kName) {
    return std::make_unique<HybridForceImpedance>(
        HybridForceImpedanceParams::FromJson(params, source_label));
  }
  std::string known;
  for (const std::string& n : BuiltinControllerNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError(source_label + ": unknown controller \"" + std::string(name_or_path) +
                   "\": known controllers are " + known +
                   ", or a plugin path ending in \".so\"");
}

}  // namespace faultbench
