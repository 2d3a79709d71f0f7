// The built-in fault types of faults/ and the registry the runner uses.
#pragma once

#include <string>
#include <vector>

#include "faultbench/faults/fault_params.h"
#include "faultbench/task/scenario.h"

namespace faultbench {

/// Every built-in fault type in registration order, with its parameter
/// table (broken_shaft, stripped_head, bit_slip, human_push).
const std::vector<FaultType>& BuiltinFaultTypes();

/// The type's entry in BuiltinFaultTypes(), or nullptr if it is not built in.
const FaultType* FindBuiltinFaultType(const std::string& type);

/// A registry holding every built-in fault type (built once).
const FaultRegistry& BuiltinFaults();

}  // namespace faultbench
