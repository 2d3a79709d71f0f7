// The report's one reader of summary.json: it takes only what the report
// needs into plain records and fails with a clear message (file, JSON
// pointer, what was expected) when a field is missing or has the wrong type.
// The only place to change when the summary becomes typed structs.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "faultbench/gate/run_result.h"

namespace faultbench::report {

struct CheckView {
  std::string name, unit, limit_source, detail;
  bool passed = true, lower_bound = false;
  /// "measured", "reported" or "mixed" (CheckResult::basis).
  std::string basis;
  double value = 0.0, limit = 0.0;
  std::optional<double> first_violation_s;
};

struct GoldenView {
  /// False when the run has no golden record (error runs, blessing).
  bool present = false;
  bool pass = false;
  bool blessed = false;
  std::string file, provenance, unapproved;
  std::vector<std::string> failures;
};

/// One entry of a run's event_metrics: a fault that fired or an event of
/// the task, cell or hand, with the peaks over its window.
struct EventView {
  std::string kind, name, label;
  std::optional<int> fault_index;
  double time_s = 0.0;
  std::optional<double> until_s;
  double impact_force_n = 0.0, impact_f_ext_n = 0.0;
  std::optional<double> peak_human_force_n;
};

struct RunView {
  std::string case_name, controller, status, message, verdict;
  std::vector<std::string> reasons;
  double wall_s = 0.0;
  /// False for an error record (bad input, crash, interrupt): only case,
  /// controller, status, message, verdict and reasons are known.
  bool full = false;
  bool input_error = false;
  /// The sweep file of a sweep variant's run (its "sweep" record); empty
  /// for a run of a plain case.
  std::string sweep_file;
  double duration_s = 0.0;
  /// trace.csv's name in the run folder; empty when the run wrote none,
  /// then `trace_not_written` says why.
  std::string trace_file, trace_not_written;
  /// Whether the run folder has plot.csv (--plot); when not, why not.
  bool plot_written = false;
  std::string plot_not_written;
  /// The fingerprint: SHA-256 over the samples (not of trace.csv).
  std::string trace_sha256;
  std::vector<CheckView> checks;
  std::vector<std::string> notes, expected_failures;
  /// Metric name -> value (null where not applicable).
  nlohmann::json metrics;
  /// Event name -> time, in the summary's order.
  std::vector<std::pair<std::string, std::optional<double>>> events;
  std::vector<std::optional<double>> fault_times_s;
  /// The run's event_metrics, in time order.
  std::vector<EventView> event_metrics;
  std::optional<std::string> violation;
  GoldenView golden;
  /// Where this record came from, as "<file>#/runs/<i>".
  std::string where;
};

struct SuiteView {
  std::filesystem::path file;
  std::string faultbench_version, git_commit, bullet_version, compiler;
  std::string iso_table, iso_edition_note, golden_dir;
  bool blessed = false, interrupted = false;
  int jobs = 0, physics_substeps = 0;
  double wall_s = 0.0, control_dt_s = 0.0;
  std::vector<RunView> runs;
  /// The sweeps with their envelope tables (absent: none).
  std::vector<SweepSummary> sweeps;
};

/// Reads OUT/summary.json and checks each completed run's record against its
/// OUT/<case>/<controller>/summary.json. Throws InputError "<file>: <pointer>:
/// <what>" for a missing or mistyped field, and "<per-run file>: differs from
/// <suite file> <pointer>" when the two records disagree.
SuiteView ReadSuite(const std::filesystem::path& out);

}  // namespace faultbench::report
