// The plugin ABI lives in the plugin SDK (faultbench::plugin_sdk,
// controllers/sdk/include/faultbench/sdk/controller_abi.h); this header
// forwards to it for the code that includes it under its first name.
#pragma once

#include "faultbench/sdk/controller_abi.h"
