// The suite: cases × controllers, each run in its own child process (so a
// crashing plugin ends only its own run), up to `jobs` at a time, with the
// per-run files and one suite summary.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "faultbench/gate/golden.h"
#include "faultbench/gate/run_result.h"
#include "faultbench/gate/safety.h"
#include "faultbench/run/runner.h"

namespace faultbench {

/// One run of the suite.
struct SuiteItem {
  Scenario scenario;
  ControllerEntry controller;
  /// Folder name of the controller (its name, or a plugin's file stem).
  std::string controller_label;
  /// What the controller promises about its energy (checked on the physics).
  ControllerPromises promises;
  /// SHA-256 of the case file's bytes and of the controller's parameters
  /// (merged with the case's overrides), for the golden's metadata.
  std::string case_sha256;
  std::string params_sha256;
};

/// How the suite judges its runs.
struct SuiteOptions {
  int jobs = 1;
  std::filesystem::path out;
  /// Golden folder; runs are compared with GoldenPath(golden_dir, ...).
  std::filesystem::path golden_dir;
  /// Write goldens instead of comparing (the `bless` command).
  bool bless = false;
  /// The ISO/TS 15066 table the checks use.
  std::filesystem::path iso_table;
  /// Contact area per channel for pressures, cm².
  std::map<std::string, double> contact_area_cm2;
  /// Provenance for golden metadata.
  std::string faultbench_version, git_commit, bullet_version, compiler;
};

/// Folder of a run's files below the output folder: <case>/<controller>.
std::filesystem::path RunFolder(const SuiteItem& item);

/// The result of a finished run before it is judged: status, message,
/// violation, durations (trace rows × `control_dt_s`), trace file and hash,
/// events, fault times, metrics; verdict pass, no checks, no golden.
RunResult ResultOfRun(const RunRecord& record, const std::string& trace_sha256,
                      const std::string& trace_file, double control_dt_s);

/// Runs every item, each in a fresh child process, `jobs` at a time, and
/// writes OUT/<case>/<controller>/{trace.csv,summary.json}. Returns the run
/// results (read back from the per-run summary.json) in item order. A child that
/// crashes or writes no summary yields an `error` record naming the signal or
/// exit code. If `interrupted` turns true (SIGINT), no new run starts, the
/// running ones are stopped, and records are returned for those completed
/// (the others are marked `error: interrupted`).
std::vector<RunResult> RunSuite(const std::vector<SuiteItem>& items, const SuiteOptions& options,
                                const ControllerFactory& make_controller,
                                const FaultRegistry& faults, const RunSettings& settings,
                                const volatile bool* interrupted);

/// Judges one finished run: safety and task-outcome checks, golden
/// comparison (or bless), verdict. Returns the run's result with its
/// verdict, reasons, checks, notes, golden (and bless text when blessing).
/// bless writes no golden when the checks fail (other than expected
/// failures) or the run is nondeterministic: the verdict is fail and the
/// last reason says "not blessed: ...". `nondeterminism` (a re-run's
/// difference, determinism.h) fails the run with the first reason
/// "nondeterministic: ...".
RunResult EvaluateRun(const SuiteItem& item, const RunRecord& record,
                      const std::string& trace_sha256, const SuiteOptions& options,
                      const RunSettings& settings,
                      const std::optional<std::string>& nondeterminism = std::nullopt);

/// Writes `summary` as OUT/summary.json (atomically: temp file + rename).
void WriteSuiteSummary(const std::filesystem::path& out, const SuiteSummary& summary);

}  // namespace faultbench
