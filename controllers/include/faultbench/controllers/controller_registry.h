// Construction of a controller by name (built-in) or by path (plugin .so).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "faultbench/model/controller.h"

namespace faultbench {

/// Names of the built-in controllers, sorted: "cartesian_impedance",
/// "energy_aware_impedance", "hybrid_force_impedance".
std::vector<std::string> BuiltinControllerNames();

/// A built-in controller by name, or a plugin when `name_or_path` ends in
/// ".so" (see LoadPluginController). `params` is the controller's parameter
/// object (null = all defaults), validated strictly; `source_label` names
/// where it came from in error messages (a case file path, "--param", ...).
/// Throws InputError for an unknown name (listing the known ones), bad
/// parameters, or a plugin that cannot be loaded.
std::unique_ptr<Controller> MakeController(std::string_view name_or_path,
                                           const nlohmann::json& params,
                                           const std::string& source_label);

}  // namespace faultbench
