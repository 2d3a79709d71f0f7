// Sweeps as data: a case file may carry
//   "sweep": {"<JSON pointer into this case>": [value, ...], ...}
// and then stands for the grid of its variants (the cartesian product of the
// value lists), each one an ordinary case validated by the case loader. The
// format, the order and the naming are described in faults/README.md,
// "Sweeps".
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "faultbench/task/scenario.h"
#include "faultbench/task/unscrew_task.h"
#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {

/// Most variants one sweep may expand into (the product of its value
/// lists): 10,000 variants are 30,000 runs with the three built-in
/// controllers, some 5 hours on 2 cores.
inline constexpr std::size_t kMaxSweepVariants = 10000;

/// One swept parameter: where it is in the case and the values it takes, in
/// the order the file lists them.
struct SweepParameter {
  /// RFC 6901 pointer into the case document, e.g.
  /// "/faults/0/params/length_deficit_mm".
  std::string pointer;
  /// The label that stands for the parameter in variant names (its last
  /// pointer token, or the whole pointer when two parameters share it).
  std::string label;
  std::vector<nlohmann::json> values;
};

/// One point of the grid.
struct SweepVariant {
  /// The variant's case name: "<base>__<label>_<value>__<label>_<value>..."
  /// (README "Sweeps": how values are spelled).
  std::string name;
  /// The value of each parameter, in SweepExpansion::parameters order.
  std::vector<nlohmann::json> values;
  /// The case document of this variant: the file's document without
  /// "sweep", each pointer set to its value, "name" set to `name`.
  nlohmann::json document;
};

/// A sweep expanded on the JSON document.
struct SweepExpansion {
  /// The case's own "name" (the sweep's name).
  std::string base_name;
  /// Parameters in lexicographic (byte) order of their pointers: nlohmann's
  /// objects keep keys sorted, so this is the one order a file can define.
  std::vector<SweepParameter> parameters;
  /// The grid in row-major order: the first parameter varies slowest, the
  /// last fastest (as nested loops in parameter order).
  std::vector<SweepVariant> variants;
};

/// Whether a case document carries a sweep (an object with key "sweep").
bool HasSweep(const nlohmann::json& doc);

/// Expands the sweep of a case document. `file` names it in messages.
/// Throws InputError "<file>: /sweep<...>: <what>" for: a "sweep" that is
/// not a non-empty object; a key that is not a JSON pointer, does not
/// resolve in the case, points at the whole case, at /name or /sweep (or
/// inside them), or overlaps another key (one inside the other); a value
/// list that is not an array, is empty or has duplicate values; more than
/// kMaxSweepVariants variants; a variant name longer than the 64 characters
/// of a case name (or not a valid case name), or two variants with one name.
/// The variants themselves are not validated as cases (LoadCaseFile does).
SweepExpansion ExpandSweep(const nlohmann::json& doc, const std::string& file);

/// Where a case of a case file comes from when the file is a sweep.
struct SweepOrigin {
  /// The sweep's name (the file's "name") and file.
  std::string sweep_name;
  std::filesystem::path file;
  /// The swept pointers and this variant's values, in parameter order.
  std::vector<std::string> pointers;
  std::vector<nlohmann::json> values;
};

/// One case of a case file.
struct LoadedCase {
  Scenario scenario;
  /// Set for a variant of a sweep.
  std::optional<SweepOrigin> origin;
};

/// A loaded case file: one case, or the variants of a sweep.
struct LoadedCaseFile {
  std::vector<LoadedCase> cases;
  /// Set when the file is a sweep.
  std::optional<SweepExpansion> sweep;
};

/// Loads a case file that may carry a sweep: without one, exactly
/// LoadScenario; with one, ExpandSweep and then every variant through the
/// case loader, so a variant is validated exactly like a hand-written case.
/// A variant's error is the loader's message followed by
/// "; in sweep variant \"<name>\" (<pointer> = <value>, ...)". Throws
/// InputError.
LoadedCaseFile LoadCaseFile(const std::filesystem::path& file, const FaultRegistry& registry,
                            const CellParams& cell, const TaskParams& task);

/// As LoadCaseFile, from the document (`file` names it in messages and is
/// each Scenario's source).
LoadedCaseFile CasesFromDocument(const nlohmann::json& doc, const std::filesystem::path& file,
                                 const FaultRegistry& registry, const CellParams& cell,
                                 const TaskParams& task);

/// The spelling of `value` in a variant name: numbers as JSON writes them
/// with '-' -> 'm', '.' -> 'p', '+' dropped (12 -> "12", -2.5 -> "m2p5",
/// 1e-05 -> "1em05"); a string of [a-z0-9_] as itself; true/false/null as
/// such; any other value (other strings, arrays, objects) as "v<k>", its
/// 1-based position in the parameter's value list.
std::string SweepValueSpelling(const nlohmann::json& value, std::size_t position);

}  // namespace faultbench
