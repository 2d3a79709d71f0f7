// Loads a controller plugin (.so implementing controller_abi.h) with dlopen
// and wraps it as a faultbench::Controller.
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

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

}  // namespace faultbench
