// Loads a controller plugin (.so implementing controller_abi.h) with dlopen
// and wraps it as a faultbench::Controller.
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "faultbench/common/controller_promises.h"
#include "faultbench/model/controller.h"

namespace faultbench {

/// Opens the plugin at `path`, checks its ABI version, and creates an instance
/// from `params` (serialised to JSON text; null = defaults). A path without a
/// '/' is taken relative to the working directory (never searched on the
/// library path).
///
/// Throws InputError, naming the path, when: the file does not exist; dlopen
/// fails (with dlerror's text); a symbol is missing (named); the plugin's ABI
/// version differs from FB_CONTROLLER_ABI_VERSION (both numbers); create
/// fails (with the plugin's own message, which names `source_label`); a
/// telemetry name is missing.
///
/// The returned controller throws ControllerFault (naming the path, the joint
/// and the tick time) when the plugin returns a non-finite torque or
/// telemetry value or reports an update/reset failure. Name() is the path.
std::unique_ptr<Controller> LoadPluginController(const std::string& path,
                                                 const nlohmann::json& params,
                                                 const std::string& source_label);

/// What the plugin at `path` promises for `params` (controller_abi.h,
/// fb_controller_promises): loads it, creates an instance, asks it, and
/// destroys it. A plugin without the symbol: declared false, declared_by
/// "<path>: no promises declared (the plugin exports no
/// fb_controller_promises)". Throws InputError (naming the path) as
/// LoadPluginController, and when the call fails (with the plugin's
/// message), the version or struct_size is not one the bench wrote or knows,
/// `declared` has unknown bits, a declared value is not finite, or the tank
/// bounds are not ordered (min ≤ initial ≤ max where declared).
ControllerPromises PluginPromises(const std::string& path, const nlohmann::json& params,
                                  const std::string& source_label);

}  // namespace faultbench
