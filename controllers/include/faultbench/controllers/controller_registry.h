// The built-in controllers, one entry each with every fact the bench needs
// about them (name, engage strategy, energy promises, factory), and
// construction by name (built-in) or by path (plugin .so). The CLI, the
// suite acceptance tests and the case loader's list of overridable
// controllers read this one table.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "faultbench/common/controller_promises.h"
#include "faultbench/model/controller.h"
#include "faultbench/model/engage_strategy.h"

namespace faultbench {

/// One built-in controller.
struct BuiltinController {
  std::string name;
  /// How the unscrewing task engages with it.
  EngageStrategy strategy = EngageStrategy::kPoseOffset;
  /// Builds it from its parameter object (null = all defaults), validated
  /// strictly; `source` names where the parameters came from in messages.
  std::function<std::unique_ptr<Controller>(const nlohmann::json& params,
                                            const std::string& source)>
      make;
  /// What it promises about its energy with these parameters (checked on
  /// the physics by the gate); throws InputError for bad parameters.
  std::function<ControllerPromises(const nlohmann::json& params, const std::string& source)>
      promises;
};

/// The built-in controllers, sorted by name.
const std::vector<BuiltinController>& BuiltinControllers();

/// The entry named `name`, or nullptr.
const BuiltinController* FindBuiltinController(std::string_view name);

/// Names of the built-in controllers, sorted: "cartesian_impedance",
/// "energy_aware_impedance", "hybrid_force_impedance".
std::vector<std::string> BuiltinControllerNames();

/// The engage strategy of a built-in controller; a plugin (".so") engages
/// by the pose offset. Throws InputError for an unknown name.
EngageStrategy EngageStrategyOf(std::string_view name_or_path, const std::string& source_label);

/// The promises of a controller with `params`, declared = true: a built-in's
/// from its registry entry (declared_by "registry entry <name>"), a plugin's
/// from its optional fb_controller_promises (PluginPromises: declared false,
/// "no promises declared", when it has none). Throws InputError for an
/// unknown name, bad parameters or a bad plugin declaration.
ControllerPromises PromisesOf(std::string_view name_or_path, const nlohmann::json& params,
                              const std::string& source_label);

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
