// The "model" object of a case file (modelling parameters as case data; the
// keys and what they set: faultbench/task/model_params.h; the format:
// faults/README.md, "model"; faults/cases/case.schema.json).
#pragma once

#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "faultbench/task/model_params.h"
#include "faultbench/task/scenario.h"

namespace faultbench {

/// Reads a case's "model" object. `location` is "<file>: /model";
/// `scenario` is the case read so far (its faults decide which keys may act).
/// Returns pointer below /model -> value for the keys given. Throws
/// InputError "<file>: /model/<pointer> = <value>: <what is allowed>" for a
/// non-object, an unknown key at any level (naming the allowed ones), a
/// value that is not a number or outside its range (naming the range, the
/// unit and why the range is physical), or a key of a body the case does not
/// have (the hand's keys without a human_push fault, the plate hand's
/// without a hand_on_plate).
std::map<std::string, double> ReadModelParams(const nlohmann::json& value,
                                              const std::string& location,
                                              const Scenario& scenario);

}  // namespace faultbench
