// The suite: cases × controllers, each run in its own child process (so a
// crashing plugin ends only its own run), up to `jobs` at a time, with the
// per-run files and one suite summary.
#pragma once

#include <csignal>
#include <cstdio>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

#include "faultbench/common/file_io.h"
#include "faultbench/gate/golden.h"
#include "faultbench/gate/run_result.h"
#include "faultbench/gate/safety.h"
#include "faultbench/run/runner.h"

namespace faultbench {

/// Default wall-clock limit of one run, s (`--run-timeout`). Measured with
/// the default suite (RelWithDebInfo, --jobs 2, 2 cores): the longest of the
/// 18 runs took 1.8 s on an idle machine and 21 s with the machine loaded
/// about 6-fold by other builds; 300 s leaves a margin of 14x over the loaded
/// figure (and room for slower sanitizer builds) while a hung plugin still
/// ends long before a CI job's own time-out.
constexpr double kDefaultRunTimeout_s = 300.0;
/// Size limit of a run's captured stdout + stderr (OUT/<case>/<controller>/run.log),
/// bytes; what comes after it is discarded and a "[truncated]" line marks the cut.
constexpr std::size_t kRunLogCapBytes = 1024 * 1024;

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
  /// Set for a variant of a sweep (faults/README.md, "Sweeps"): recorded in
  /// the run's summary; its golden is optional (a missing one is not a
  /// failure, the run's notes say "no golden: sweep variant").
  std::optional<RunSweepValues> sweep;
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
  /// Wall-clock limit of one run, s: a run still going after it is killed and
  /// recorded as `error` "timed out after ... s at simulated t = ... s".
  double run_timeout_s = kDefaultRunTimeout_s;
  /// Cap of each run.log, bytes.
  std::size_t run_log_cap_bytes = kRunLogCapBytes;
  /// Which runs write trace.csv (`--trace`): the checks, the golden
  /// comparison (and bless) and plot.csv are computed from the samples in
  /// memory whatever the mode; only the full-rate CSV depends on it.
  TraceMode trace = TraceMode::kFailed;
  /// Which runs write plot.csv (`--plot`; the report draws a run's figures
  /// from it and lists the checks of a run without one): every run (the
  /// default), only those that fail or error (a sweep of a thousand runs),
  /// or none.
  TraceMode plot = TraceMode::kAll;
  /// Where RunSuite prints one line per run as it finishes ("[k/N]
  /// <case>/<controller>: <verdict> (...)"); nullptr: nowhere.
  std::FILE* progress = nullptr;
};

/// Whether a run with `verdict` writes trace.csv under `mode`; empty when
/// it does, else why not (recorded as the run's trace_not_written).
std::string TraceNotWrittenReason(TraceMode mode, Verdict verdict);
/// The same for plot.csv under `--plot` (recorded as plot_not_written).
std::string PlotNotWrittenReason(TraceMode mode, Verdict verdict);

/// Folder of a run's files below the output folder: <case>/<controller>.
std::filesystem::path RunFolder(const SuiteItem& item);

/// The result of a finished run before it is judged: status, message,
/// violation, durations (trace rows × `control_dt_s`), trace file and hash,
/// events, fault times, metrics; verdict pass, no checks, no golden.
RunResult ResultOfRun(const RunRecord& record, const std::string& trace_sha256,
                      const std::string& trace_file, double control_dt_s);

/// Runs every item, each in a fresh child process, `jobs` at a time, and
/// writes OUT/<case>/<controller>/{plot.csv,summary.json,run.log} and, as
/// `options.trace` says, trace.csv. The child judges the run from its
/// samples in memory first, then writes the trace only if it is to be kept.
/// Returns the run results (read back from the per-run summary.json) in item
/// order. Each child publishes its simulated time through a shared anonymous
/// mapping made before the fork (a plain store per tick, no syscall), dies
/// with the bench (PR_SET_PDEATHSIG), and has its stdout and stderr captured
/// into run.log (capped at `run_log_cap_bytes`). A child that crashes, exits
/// without a summary or runs longer than `run_timeout_s` yields an `error`
/// record naming the signal, exit code or limit and the simulated time it
/// reached. If `*stop_signal` turns non-zero (the number of a SIGINT, SIGTERM
/// or SIGHUP caught by the caller), no new run starts, the running ones are
/// killed, and records are returned for those completed (the others are
/// marked `error: interrupted`). Throws IoError when the bench cannot fork or
/// write its files.
std::vector<RunResult> RunSuite(const std::vector<SuiteItem>& items, const SuiteOptions& options,
                                const ControllerFactory& make_controller,
                                const FaultRegistry& faults, const RunSettings& settings,
                                const volatile std::sig_atomic_t* stop_signal);

/// The files the suite writes below `out` for the runs `case_controllers`
/// (case name, controller label) and OUT/summary.json, junit.xml and the
/// report files: removed at the start of a run so that no earlier result can
/// be read as this run's. Nothing else in `out` is touched. Throws IoError.
void RemoveEarlierResults(
    const std::filesystem::path& out,
    const std::vector<std::pair<std::string, std::string>>& case_controllers);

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

/// How a run's child process ended, as the suite classifies it after
/// waitpid: what the suite records for the run.
enum class RunEnd {
  kResult,               ///< its summary.json is the run's result
  kTimedOut,             ///< killed on --run-timeout
  kInterrupted,          ///< killed because the bench was interrupted
  kCrashed,              ///< ended by a signal of its own
  kCouldNotWrite,        ///< reported that it could not write its results
  kExitedWithoutResult,  ///< exited with a non-zero code and no result
};

/// `wait_status` is waitpid's status; `timed_out`: the suite killed it on its
/// time limit; `stopping`: the bench is being interrupted (and kills its
/// children); `result_written`: the child finished writing its summary.json
/// (it sets this in shared memory after the file is complete, before it
/// exits); `summary_present`: OUT/<run>/summary.json exists; `failure_reported`:
/// the child left a reason it could not write its results. A run that
/// finished writing its result before an interrupt killed it keeps the
/// result: the interrupt can reach the bench between the child's last write
/// and its exit.
RunEnd ClassifyRunEnd(int wait_status, bool timed_out, bool stopping, bool result_written,
                      bool summary_present, bool failure_reported);

/// Writes `summary` as OUT/summary.json (atomically: temp file + rename;
/// throws IoError).
void WriteSuiteSummary(const std::filesystem::path& out, const SuiteSummary& summary);

}  // namespace faultbench
