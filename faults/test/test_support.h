// Helpers shared by the faults/ tests: a valid case to mutate, and loading
// a case from JSON text with the built-in registry and default parameters.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "faultbench/common/error.h"
#include "faultbench/faults/builtin_faults.h"
#include "faultbench/faults/case_file.h"

namespace faultbench::test {

/// A valid case using one fault of every built-in type.
inline nlohmann::json ValidCase() {
  return nlohmann::json::parse(R"({
    "name": "all_faults",
    "description": "every fault once",
    "duration_s": 40,
    "faults": [
      { "type": "broken_shaft", "trigger": { "time_s": 0 }, "params": { "length_deficit_mm": 10 } },
      { "type": "stripped_head", "trigger": { "screw_rise_mm": 8 }, "params": {} },
      { "type": "bit_slip", "trigger": { "screw_rise_mm": 12 } },
      { "type": "human_push", "trigger": { "phase": "interaction", "delay_s": 2 } }
    ],
    "body_regions": { "human": 22 }
  })");
}

inline Scenario Parse(const std::string& text) {
  return ParseScenario(text, "x.json", BuiltinFaults(), CellParams{}, TaskParams{});
}

/// The InputError message of loading `doc` (as text), or "no error".
inline std::string LoadError(const std::string& text) {
  try {
    Parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}
inline std::string LoadError(const nlohmann::json& doc) { return LoadError(doc.dump()); }

}  // namespace faultbench::test
