// Modelling parameters as case data: the world and cell parameters that
// decide the physics of a run (contact stiffness and damping per body, the
// external-force estimator's bandwidth, the human's tissue and arm, the
// task's engagement), one table of keys under a case's "model" object
// (faults/README.md, "model"; faults/cases/case.schema.json). Each key is a
// JSON number at a JSON pointer below /model, e.g.
// /model/contact/plate/stiffness_n_per_m, and defaults to the bench's value
// (the value of the default WorldConfig / CellParams / TaskParams, or, for
// the human's tissue, of the case's ISO/TS 15066 body region), so a case
// without "model" runs exactly as before.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "faultbench/common/strict_json.h"
#include "faultbench/sim/world.h"
#include "faultbench/task/scenario.h"
#include "faultbench/task/unscrew_task.h"
#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {

/// What a model key sets: the configuration of one run, before the world,
/// the cell and the task are built. `world.boxes` holds the workbench
/// (Workbench(), channel "bench").
struct ModelTargets {
  WorldConfig& world;
  CellParams& cell;
  TaskParams& task;
};

/// One key of the "model" object.
struct ModelParamSpec {
  /// JSON pointer below /model, e.g. "/contact/plate/stiffness_n_per_m".
  std::string pointer;
  /// Unit symbol for messages and docs ("N/m", "N·s/m", "1/s", "kg", ...).
  std::string unit;
  /// Allowed values.
  Interval range;
  /// Why the bounds are where they are (physics, one sentence).
  std::string why;
  /// What it means and what it defaults to (one sentence).
  std::string meaning;
  /// The fault type a case must have for the key to act ("" = always): the
  /// hand's keys need a human_push, the body part on the plate's a
  /// hand_on_plate. Such keys in a case without the fault are bad input,
  /// and their effective value is null in the run's record.
  std::string requires_fault;
  /// The field the key sets.
  std::function<double&(ModelTargets&)> field;
  /// Only whole numbers are allowed (a count).
  bool integer = false;
};

/// Every key, in document order (contact bodies, estimator, task, push).
const std::vector<ModelParamSpec>& ModelParamSpecs();

/// The key at `pointer`, or nullptr.
const ModelParamSpec* FindModelParam(const std::string& pointer);

/// Sets every key of `values` (pointer -> value, as Scenario::model holds
/// them; already validated) on `targets`. Keys not in `values` keep the
/// targets' values (the defaults). Throws InternalError for an unknown key.
void ApplyModelParams(const std::map<std::string, double>& values, ModelTargets targets);

/// The effective values of every key in `targets` as the nested JSON
/// object of the case format ({"contact": {"plate": {...}}, ...}); a key
/// whose required fault `scenario` does not have is null (its body is not in
/// the run).
nlohmann::json EffectiveModelJson(ModelTargets targets, const Scenario& scenario);

}  // namespace faultbench
