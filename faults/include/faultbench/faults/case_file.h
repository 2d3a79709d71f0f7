// Fault case files (faults/cases/*.json): strict loading into a validated
// Scenario. The format is described in faults/README.md and, equivalently,
// by the JSON Schema faults/cases/case.schema.json.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "faultbench/task/scenario.h"
#include "faultbench/task/unscrew_task.h"
#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {

/// Controller names a case may override parameters of (besides plugin
/// labels: any string ending in ".so").
const std::vector<std::string>& OverridableControllerNames();

/// Contact channels a case may assign an ISO/TS 15066 body area to.
const std::vector<std::string>& RegionChannelNames();

/// Loads and validates a case file. Every fault's parameters are checked
/// by building its injector once through `registry` (then discarded); the
/// runner creates fresh injectors per run with registry.Create(spec, where)
/// where `where` = "<file>: <spec.pointer>". `cell` and `task` bound the
/// triggers (a screw-rise trigger must lie below the rise at which the task
/// stops the drill). Throws InputError "<file>: <json pointer> = <value>:
/// <what is allowed>" for anything not in the format: unreadable file,
/// unparsable JSON, unknown key at any level, wrong type, out-of-range
/// value, missing required key, unknown fault type, a trigger that can
/// never fire. The optional expected_failures (controller -> distinct check
/// names of [a-z0-9_]) and golden_tolerances (signal -> {abs, rel, shift_s},
/// each >= 0) are validated in structure; the check and signal names
/// themselves are judged by the verdict and the golden comparison.
Scenario LoadScenario(const std::filesystem::path& file, const FaultRegistry& registry,
                      const CellParams& cell, const TaskParams& task);

/// As LoadScenario, from the file's text; `file` only names it in messages
/// and Scenario::source.
Scenario ParseScenario(const std::string& text, const std::filesystem::path& file,
                       const FaultRegistry& registry, const CellParams& cell,
                       const TaskParams& task);

/// As ParseScenario, from the parsed document (the sweep expander,
/// sweep.h, loads each variant's document through it). A document with a
/// "sweep" key is bad input here: expand it with LoadCaseFile.
Scenario ScenarioFromDocument(const nlohmann::json& doc, const std::filesystem::path& file,
                              const FaultRegistry& registry, const CellParams& cell,
                              const TaskParams& task);

/// Directory of the shipped cases: DataFile("faults/cases").
std::filesystem::path DefaultCasesDir();

/// The default suite's cases in suite order, as listed (one name per line,
/// `#` comment lines) in faults/cases/default_suite.txt: nominal,
/// broken_shaft, stripped_head, bit_slip, human_push, paper_protocol.
/// Throws InputError naming the file and line for an unreadable list or a
/// malformed name.
std::vector<std::filesystem::path> DefaultCaseFiles();

}  // namespace faultbench
