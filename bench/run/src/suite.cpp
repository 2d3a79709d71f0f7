#include "faultbench/run/suite.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>

#include "faultbench/common/error.h"
#include "faultbench/common/format.h"
#include "faultbench/gate/determinism.h"
#include "faultbench/gate/task_outcome.h"
#include "faultbench/report/plot_file.h"

namespace faultbench {
namespace {

RunStatus StatusOf(RunOutcome::Status status) {
  switch (status) {
    case RunOutcome::Status::kCompleted: return RunStatus::kCompleted;
    case RunOutcome::Status::kReflexStop: return RunStatus::kReflexStop;
    case RunOutcome::Status::kError: return RunStatus::kError;
  }
  return RunStatus::kError;
}

void WriteJsonFile(const std::filesystem::path& path, const nlohmann::json& value) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << value.dump(2) << "\n";
    if (!out) throw InputError(tmp.string() + ": cannot write");
  }
  std::filesystem::rename(tmp, path);
}

RunResult ErrorResult(const SuiteItem& item, const std::string& message) {
  return RunResult::Error(item.scenario.name, item.controller_label, message, "run error: ",
                          false);
}

// Re-runs the first kDeterminismPrefix_s of the run (a fresh world and
// controller) and compares it with the full run's first rows
// (determinism.h). Empty when they agree or the run errored.
std::optional<std::string> PrefixRerunDifference(const SuiteItem& item, const RunRecord& record,
                                                 const ControllerFactory& make_controller,
                                                 const FaultRegistry& faults,
                                                 const RunSettings& settings) {
  if (record.outcome.status == RunOutcome::Status::kError) return std::nullopt;
  Scenario prefix = item.scenario;
  prefix.duration_s = std::min(prefix.duration_s, kDeterminismPrefix_s);
  const RunRecord again = RunCase(prefix, item.controller, make_controller, faults, settings);
  const size_t rows = std::min(again.outcome.trace.num_rows(), record.outcome.trace.num_rows());
  if (again.outcome.status == RunOutcome::Status::kError) {
    return "a re-run of the first " + FormatNumber(prefix.duration_s) +
           " s ended in an error the run did not have: " + again.outcome.message;
  }
  const std::optional<std::string> d =
      FirstTraceDifference(record.outcome.trace, again.outcome.trace, rows);
  if (!d) return std::nullopt;
  return "a re-run of the first " + FormatNumber(prefix.duration_s) +
         " s (same case, controller, parameters and settings) differs from the run at " + *d;
}

// Child: run, write files, exit. Never returns.
[[noreturn]] void RunChild(const SuiteItem& item, const std::filesystem::path& folder,
                           const SuiteOptions& options, const ControllerFactory& make_controller,
                           const FaultRegistry& faults, const RunSettings& settings) {
  int code = 0;
  try {
    RunRecord record = RunCase(item.scenario, item.controller, make_controller, faults, settings);
    record.controller = item.controller_label;
    const std::optional<std::string> nondeterminism =
        PrefixRerunDifference(item, record, make_controller, faults, settings);
    const std::string sha = record.outcome.trace.WriteCsv(folder / "trace.csv");
    WritePlotFile(record.outcome.trace, folder / "plot.csv");
    WriteJsonFile(folder / "summary.json",
                  EvaluateRun(item, record, sha, options, settings, nondeterminism).ToJson());
  } catch (const std::exception& e) {
    // Bad input was checked before the suite started; anything here is a
    // failure of this run, recorded as its error.
    try {
      WriteJsonFile(folder / "summary.json", ErrorResult(item, e.what()).ToJson());
    } catch (...) {
      code = 3;
    }
  }
  std::fflush(nullptr);
  _exit(code);
}

// The case's resolved task expectation `key` (the case loader sets all four).
TaskExpectationItem ExpectationOf(const Scenario& scenario, const std::string& key) {
  const auto it = scenario.task_expectations.find(key);
  FB_CHECK(it != scenario.task_expectations.end(),
           "case " << scenario.name << " has no task expectation \"" << key
                   << "\" (cases are made by the case loader, which resolves them)");
  const std::string& e = it->second.expect;
  TaskExpectationItem item;
  item.source = it->second.source;
  if (e == "required") item.expect = Expectation::kRequired;
  else if (e == "forbidden") item.expect = Expectation::kForbidden;
  else if (e == "not_checked") item.expect = Expectation::kNotChecked;
  else FB_CHECK(false, "case " << scenario.name << ": task expectation " << key << " = " << e);
  return item;
}

// The task_* checks of a finished run (task_outcome.h).
std::vector<CheckResult> TaskChecks(const SuiteItem& item, const RunRecord& record,
                                    const RunSettings& settings, std::vector<std::string>& notes) {
  const Scenario& sc = item.scenario;
  TaskOutcomeInputs in{record.outcome.trace};
  in.control_dt_s = settings.control_dt_s;
  in.first_event_s = settings.task.settle_s;
  FB_CHECK(record.fault_times_s.size() == sc.faults.size(),
           "run " << sc.name << ": " << record.fault_times_s.size() << " fault times for "
                  << sc.faults.size() << " faults");
  for (size_t i = 0; i < sc.faults.size(); ++i) {
    in.faults.push_back({sc.faults[i].type, sc.faults[i].pointer, record.fault_times_s[i]});
  }
  in.screw_end_s = record.events.screw_end_s;
  in.contact_loss_s = record.events.contact_loss_s;
  in.screw_rise_m = record.metrics.screw_rise_m;
  in.screw_end_rise_m = settings.cell.planned_length_m - settings.task.end_margin_m;
  in.screw_removed = ExpectationOf(sc, "screw_removed");
  in.contact_loss_detected = ExpectationOf(sc, "contact_loss_detected");
  in.ends_at_rest = ExpectationOf(sc, "ends_at_rest");
  in.ends_clear_of_human = ExpectationOf(sc, "ends_clear_of_human");
  return TaskOutcomeChecks(in, notes);
}

}  // namespace

std::filesystem::path RunFolder(const SuiteItem& item) {
  return std::filesystem::path(item.scenario.name) / item.controller_label;
}

RunResult ResultOfRun(const RunRecord& r, const std::string& trace_sha256,
                      const std::string& trace_file, double control_dt_s) {
  RunResult out;
  out.case_name = r.case_name;
  out.controller = r.controller;
  out.status = StatusOf(r.outcome.status);
  out.message = r.outcome.message;
  out.verdict = Verdict::kPass;
  out.wall_s = r.wall_s;
  out.trace_sha256 = trace_sha256;
  out.metrics = r.metrics;
  RunDetails& d = out.details.emplace();
  d.violation = r.outcome.violation;
  d.duration_s = static_cast<double>(r.outcome.trace.num_rows()) * control_dt_s;
  d.simulated_s = r.outcome.simulated_s;
  d.trace_file = trace_file;
  d.events = {r.events.engage_start_s, r.events.unscrew_start_s, r.events.contact_loss_s,
              r.events.screw_end_s,    r.events.release_s,       r.events.interaction_start_s};
  d.fault_fired_at_s = r.fault_times_s;
  return out;
}

RunResult EvaluateRun(const SuiteItem& item, const RunRecord& record,
                      const std::string& trace_sha256, const SuiteOptions& options,
                      const RunSettings& settings,
                      const std::optional<std::string>& nondeterminism) {
  RunResult result = ResultOfRun(record, trace_sha256, "trace.csv", settings.control_dt_s);
  RunDetails& details = *result.details;
  const bool errored = record.outcome.status == RunOutcome::Status::kError;
  const Trace& trace = record.outcome.trace;
  const nlohmann::json metrics = MetricsToJson(record.metrics);
  // Safety checks (independent of the golden).
  if (trace.num_rows() > 0) {
    const IsoTable iso = IsoTable::Load(options.iso_table);
    SafetyInputs inputs{trace, item.scenario.regions, iso, options.contact_area_cm2,
                        record.outcome.violation, item.promises, settings.control_dt_s};
    SafetyReport report = EvaluateSafety(inputs);
    details.checks = std::move(report.checks);
    details.notes = std::move(report.notes);
  }
  // Task outcome (the same list, so expected_failures can name task_* checks).
  if (!errored) {
    std::vector<CheckResult> task = TaskChecks(item, record, settings, details.notes);
    details.checks.insert(details.checks.end(), task.begin(), task.end());
  }
  std::vector<std::string> expected;
  if (auto it = item.scenario.expected_failures.find(item.controller.name);
      it != item.scenario.expected_failures.end()) {
    expected = it->second;
  }
  // The verdict of the checks alone: bless writes no golden unless it passes.
  const VerdictResult checks_verdict =
      DecideVerdict(errored, record.outcome.message, details.checks, expected, true, {});
  bool bless_refused = false;
  // Golden: compare, or write it when blessing.
  GoldenMetadata meta;
  meta.case_name = item.scenario.name;
  meta.controller = item.controller_label;
  meta.faultbench_version = options.faultbench_version;
  meta.git_commit = options.git_commit;
  meta.bullet_version = options.bullet_version;
  meta.compiler = options.compiler;
  meta.control_dt_s = settings.control_dt_s;
  meta.physics_substeps = settings.physics_substeps;
  meta.case_sha256 = item.case_sha256;
  meta.controller_params_sha256 = item.params_sha256;
  meta.trace_rows = trace.num_rows();
  const std::filesystem::path golden_file =
      GoldenPath(options.golden_dir, item.scenario.name, item.controller_label);
  bool golden_passed = true;
  std::vector<std::string> golden_failures;
  if (errored || trace.num_rows() == 0) {
    details.golden.reset();
  } else if (options.bless && (!checks_verdict.reasons.empty() || nondeterminism)) {
    // bless refuses a run whose checks fail (other than expected failures).
    GoldenOutcome& g = details.golden.emplace();
    g.file = golden_file.string();
    g.blessed = false;
    details.bless = std::string("not blessed: ") +
                    (checks_verdict.reasons.empty() ? "the run is nondeterministic"
                                                    : "the run's checks fail (" +
                                                          std::to_string(checks_verdict.reasons.size()) +
                                                          " reason(s) above)") +
                    "; no golden written to " + golden_file.string() +
                    "; fix the controller or declare the failing checks in the case's "
                    "expected_failures";
    bless_refused = true;
  } else if (options.bless) {
    std::string ignored;
    const std::optional<Golden> before = ReadGolden(golden_file, &ignored);
    const Golden after = MakeGolden(trace, metrics, meta, item.scenario.golden_tolerances);
    WriteGolden(golden_file, after);
    std::filesystem::remove(UnapprovedPath(options.golden_dir, item.scenario.name,
                                           item.controller_label));
    GoldenOutcome& g = details.golden.emplace();
    g.file = golden_file.string();
    g.blessed = true;
    details.bless = DescribeBlessChange(before, after);
  } else {
    std::string error;
    const std::optional<Golden> golden = ReadGolden(golden_file, &error);
    GoldenOutcome& g = details.golden.emplace();
    g.file = golden_file.string();
    if (!golden) {
      g.comparison.pass = false;
      g.comparison.failures = {error};
    } else {
      g.comparison =
          CompareToGolden(*golden, trace, metrics, meta, item.scenario.golden_tolerances);
    }
    golden_passed = g.comparison.pass;
    golden_failures = g.comparison.failures;
    if (!g.comparison.pass && golden) {
      // The new trace's golden beside the approved one, for review.
      const std::filesystem::path unapproved =
          UnapprovedPath(options.golden_dir, item.scenario.name, item.controller_label);
      WriteGolden(unapproved, MakeGolden(trace, metrics, meta, item.scenario.golden_tolerances));
      g.unapproved = unapproved.string();
    }
  }
  VerdictResult verdict = DecideVerdict(errored, record.outcome.message, details.checks, expected,
                                        golden_passed, golden_failures);
  if (nondeterminism && verdict.verdict != Verdict::kError) {
    verdict.verdict = Verdict::kFail;
    verdict.reasons.insert(verdict.reasons.begin(), "nondeterministic: " + *nondeterminism);
  }
  if (bless_refused) verdict.reasons.push_back(*details.bless);
  result.verdict = verdict.verdict;
  result.reasons = verdict.reasons;
  details.expected_failures = expected;
  return result;
}

std::vector<RunResult> RunSuite(const std::vector<SuiteItem>& items, const SuiteOptions& options,
                                const ControllerFactory& make_controller,
                                const FaultRegistry& faults, const RunSettings& settings,
                                const volatile bool* interrupted) {
  const int jobs = options.jobs;
  const std::filesystem::path& out = options.out;
  FB_CHECK(jobs >= 1, "jobs must be >= 1");
  std::vector<RunResult> records(items.size());
  std::vector<bool> done(items.size(), false);
  std::map<pid_t, size_t> running;
  size_t next = 0;
  auto collect = [&](pid_t pid, int status) {
    const size_t i = running.at(pid);
    running.erase(pid);
    const std::filesystem::path summary = out / RunFolder(items[i]) / "summary.json";
    std::ifstream in(summary);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && in) {
      try {
        records[i] = RunResult::FromJson(nlohmann::json::parse(in), summary.string());
      } catch (const std::exception& e) {
        records[i] = ErrorResult(items[i], "unreadable run summary: " + std::string(e.what()));
      }
    } else if (WIFSIGNALED(status) && interrupted != nullptr && *interrupted) {
      records[i] = ErrorResult(items[i], "interrupted while running (SIGINT)");
    } else if (WIFSIGNALED(status)) {
      records[i] = ErrorResult(items[i], "run crashed: signal " + std::to_string(WTERMSIG(status)) +
                                             " (" + strsignal(WTERMSIG(status)) + ")");
    } else {
      records[i] = ErrorResult(items[i], "run exited with code " +
                                             std::to_string(WEXITSTATUS(status)) +
                                             " and no summary");
    }
    done[i] = true;
  };
  while (next < items.size() || !running.empty()) {
    const bool stop = interrupted != nullptr && *interrupted;
    while (!stop && next < items.size() && static_cast<int>(running.size()) < jobs) {
      const std::filesystem::path folder = out / RunFolder(items[next]);
      std::filesystem::create_directories(folder);
      std::filesystem::remove(folder / "summary.json");
      std::fflush(nullptr);
      const pid_t pid = fork();
      FB_CHECK(pid >= 0, "fork failed: " << std::strerror(errno));
      if (pid == 0) {
        signal(SIGINT, SIG_DFL);
        RunChild(items[next], folder, options, make_controller, faults, settings);
      }
      running[pid] = next++;
    }
    if (stop) {
      for (const auto& [pid, i] : running) kill(pid, SIGKILL);
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      FB_CHECK(false, "waitpid failed: " << std::strerror(errno));
    }
    if (running.count(pid)) collect(pid, status);
  }
  for (size_t i = 0; i < items.size(); ++i) {
    if (!done[i]) records[i] = ErrorResult(items[i], "interrupted before it ran");
  }
  return records;
}

void WriteSuiteSummary(const std::filesystem::path& out, const SuiteSummary& summary) {
  std::filesystem::create_directories(out);
  WriteJsonFile(out / "summary.json", summary.ToJson());
}

}  // namespace faultbench
