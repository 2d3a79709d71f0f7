// energy_aware_impedance as a C ABI plugin (see controller_abi.h), with the
// same promises as its built-in twin (fb_controller_promises).
#include <memory>
#include <string>

#include "faultbench/controllers/energy_aware_impedance.h"
#include "faultbench/controllers/plugin_export.h"

namespace {

std::unique_ptr<faultbench::Controller> Create(const nlohmann::json& params,
                                               const std::string& source_label) {
  return std::make_unique<faultbench::EnergyAwareImpedance>(
      faultbench::EnergyAwareImpedanceParams::FromJson(params, source_label));
}

faultbench::ControllerPromises Promises(const nlohmann::json& params,
                                        const std::string& source_label) {
  return faultbench::EnergyAwareImpedancePromises(
      faultbench::EnergyAwareImpedanceParams::FromJson(params, source_label));
}

}  // namespace

FAULTBENCH_DEFINE_CONTROLLER_PLUGIN(Create)
FAULTBENCH_DEFINE_CONTROLLER_PROMISES(Promises)
