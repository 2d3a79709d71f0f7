// Runs one case x controller through the faultbench program and returns the
// typed result, for test frameworks (faultbench/testing/gtest.h,
// faultbench/testing/catch2.h) and any other C++ test code. CMake target
// faultbench::testing.
//
// Why through the program and not in process: the program is what the gate
// runs in CI, so a test sees the same verdict, with the same sandbox around
// the plugin (a crashing or hostile controller ends its own child process,
// not the test), the same pinned libm code path (GLIBC_TUNABLES) and the
// same files (summary.json, junit.xml, report) a reviewer reads; a test
// binary links nothing of the simulation.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "faultbench/gate/run_result.h"

namespace faultbench::testing {

/// One gate run.
struct GateOptions {
  /// A shipped case's name or a case file's path (as `--case` takes it).
  std::string case_arg;
  /// A built-in controller's name or a plugin's .so path.
  std::string controller;
  /// Golden folder (`--golden`); empty: the program's shipped goldens.
  std::filesystem::path golden_dir;
  /// Output folder of the run (`--out`); required. Its summary.json,
  /// junit.xml, report and the run's folder stay there for CI artifacts.
  std::filesystem::path out_dir;
  /// Further arguments, e.g. {"--trace", "all"}.
  std::vector<std::string> extra_args;
  /// `bless` instead of `run`.
  bool bless = false;
  /// The program; empty: $FAULTBENCH_CLI. The adapters (gtest.h,
  /// catch2.h) fill it with DefaultCli() (default_cli.h): the program the
  /// faultbench::testing target was found with.
  std::filesystem::path cli;
};

/// What the program did and what it wrote.
struct GateRun {
  /// The program's exit code (0 pass, 1 fail, 2 bad input, 3 error).
  int exit_code = -1;
  /// Its stdout and stderr (also in <out_dir>/gate.log).
  std::string output;
  /// <out_dir>/summary.json, read strictly.
  SuiteSummary summary;
  /// The single run of the summary.
  const RunResult& run() const { return summary.runs.at(0); }
};

/// Runs `faultbench run|bless --case ... --controller ... [--golden ...]
/// --out ...` and reads its summary. Throws std::runtime_error when the
/// program cannot be started, exits with bad input (2) or writes no summary
/// with exactly one run (the message carries the program's output).
GateRun RunGate(const GateOptions& options);

/// The default suite's case names, as `cli list --suite` prints them (cli
/// empty: $FAULTBENCH_CLI). default_cli.h adds DefaultSuite() for the
/// program faultbench::testing names.
std::vector<std::string> DefaultSuite(const std::filesystem::path& cli);

/// A reviewer's account of a run: case, controller, verdict, every reason,
/// and each failed check with its value, limit, basis and time.
std::string Explain(const RunResult& run);

/// Names of the failed checks of `run`, in the run's order.
std::vector<std::string> FailedChecks(const RunResult& run);

/// Names of the failed ISO/TS 15066 checks (iso_*) of `run`.
std::vector<std::string> FailedIsoChecks(const RunResult& run);

/// The largest impact peak of the run (contact loss and after a push, true
/// contact forces), N; nullopt when the run has neither.
std::optional<double> WorstImpact(const RunResult& run);

/// A name a test framework accepts for a case argument: the file stem, with
/// every character outside [A-Za-z0-9_] replaced by '_'.
std::string TestNameOf(const std::string& case_arg);

}  // namespace faultbench::testing
