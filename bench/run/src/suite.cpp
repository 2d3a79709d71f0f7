#include "faultbench/run/suite.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <new>

#include "faultbench/common/error.h"
#include "faultbench/common/format.h"
#include "faultbench/gate/determinism.h"
#include "faultbench/gate/task_outcome.h"
#include "faultbench/report/plot_file.h"
#include "faultbench/run/sandbox.h"
#include "faultbench/task/cell_channels.h"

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
  WriteFileAtomically(path, value.dump(2) + "\n");
}

// Simulated and wall times in the messages of runs that ended without a
// result: milliseconds, the control tick.
std::string FormatFixedSeconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", s);
  return buffer;
}

RunResult ErrorResult(const SuiteItem& item, const std::string& message) {
  RunResult r = RunResult::Error(item.scenario.name, item.controller_label, message, "run error: ",
                                 false);
  r.sweep = item.sweep;
  return r;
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
  // The re-run does not publish its time: the time a crash record names is
  // the one the run reached.
  RunSettings quiet = settings;
  quiet.published_simulated_s = nullptr;
  const RunRecord again = RunCase(prefix, item.controller, make_controller, faults, quiet);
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
                           const FaultRegistry& faults, const RunSettings& settings,
                           std::atomic<bool>& result_written, char* failure,
                           std::size_t failure_size) {
  int code = 0;
  try {
    EnterRunSandbox(folder, options.golden_dir / item.scenario.name, options.bless);
    RunRecord record = RunCase(item.scenario, item.controller, make_controller, faults, settings);
    record.controller = item.controller_label;
    const std::optional<std::string> nondeterminism =
        PrefixRerunDifference(item, record, make_controller, faults, settings);
    const Trace& trace = record.outcome.trace;
    RunResult result =
        EvaluateRun(item, record, trace.Fingerprint(), options, settings, nondeterminism);
    RunDetails& details = *result.details;
    details.trace_mode = options.trace;
    details.trace_not_written = TraceNotWrittenReason(options.trace, result.verdict);
    if (details.trace_not_written.empty()) {
      trace.WriteCsv(folder / "trace.csv");
    } else {
      details.trace_file.clear();
    }
    details.plot_mode = options.plot;
    details.plot_not_written = PlotNotWrittenReason(options.plot, result.verdict);
    if (details.plot_not_written.empty()) {
      WritePlotFile(trace, PlotFocusOf(result), folder / kPlotFileName);
    }
    WriteJsonFile(folder / "summary.json", result.ToJson());
    result_written.store(true, std::memory_order_release);
  } catch (const std::exception& e) {
    // Bad input was checked before the suite started; anything here is a
    // failure of this run, recorded as its error with the simulated time it
    // reached (an exception from a fault injector or the cell mid-run, or
    // from writing the run's files after it).
    const double reached_s = settings.published_simulated_s != nullptr
                                 ? settings.published_simulated_s->load(std::memory_order_relaxed)
                                 : 0.0;
    try {
      WriteJsonFile(folder / "summary.json",
                    ErrorResult(item, std::string(e.what()) + " (at simulated t = " +
                                          FormatFixedSeconds(reached_s) + " s)")
                        .ToJson());
      result_written.store(true, std::memory_order_release);
    } catch (const std::exception& e2) {
      // Tell the bench why (through the shared mapping; it writes the record).
      std::snprintf(failure, failure_size, "%s; then %s", e.what(), e2.what());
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
    in.faults.push_back({sc.faults[i].type, sc.faults[i].pointer, record.fault_times_s[i], sc.faults[i].label});
  }
  in.screw_end_s = record.events.screw_end_s;
  in.contact_loss_s = record.events.contact_loss_s;
  in.screw_rise_m = record.metrics.screw_rise_m;
  CellParams case_cell = settings.cell;
  ApplyCellVariant(sc.cell, case_cell);
  in.screw_end_rise_m = case_cell.planned_length_m - settings.task.end_margin_m;
  in.screw_removed = ExpectationOf(sc, "screw_removed");
  in.contact_loss_detected = ExpectationOf(sc, "contact_loss_detected");
  in.ends_at_rest = ExpectationOf(sc, "ends_at_rest");
  in.ends_clear_of_human = ExpectationOf(sc, "ends_clear_of_human");
  for (const std::string& ch : HumanContactChannelNames()) {
    for (const RegionAssignment& r : sc.regions) {
      if (r.channel == ch) in.human_channels.push_back(ch);
    }
  }
  return TaskOutcomeChecks(in, notes);
}

}  // namespace

std::string TraceNotWrittenReason(TraceMode mode, Verdict verdict) {
  switch (mode) {
    case TraceMode::kAll: return "";
    case TraceMode::kNone: return "--trace none: no run writes trace.csv";
    case TraceMode::kFailed:
      if (verdict != Verdict::kPass) return "";
      return "--trace failed (the default): the run passed, so only runs that fail or error "
             "write trace.csv; run with --trace all to keep it";
  }
  return "";
}

std::string PlotNotWrittenReason(TraceMode mode, Verdict verdict) {
  switch (mode) {
    case TraceMode::kAll: return "";
    case TraceMode::kNone: return "--plot none: no run writes plot.csv";
    case TraceMode::kFailed:
      if (verdict != Verdict::kPass) return "";
      return "--plot failed: the run passed, so only runs that fail or error write plot.csv; "
             "run with --plot all (the default) to keep it";
  }
  return "";
}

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
  d.faults = r.faults;
  d.event_metrics = r.event_records;
  // The child inherits the bench's pinned setting (bench/cli re-executes
  // itself with it); what the process really ran with is recorded.
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  d.glibc_tunables = tunables != nullptr ? tunables : "";
  return out;
}

namespace {

// A word of a shell command line: as is when it is plain, else in single
// quotes (with ' written as '\'').
std::string ShellWord(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789_-./=:+,@%") == std::string::npos;
  if (plain) return word;
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The golden's own message suggests `faultbench bless --case <case>
// --controller <label>`, from the golden's path alone; the run knows the case
// file and the controller it was given and the golden folder, so the command
// it prints works as typed.
std::string WithBlessCommand(const std::string& error, const SuiteItem& item,
                             const SuiteOptions& options) {
  const size_t from = error.find("`faultbench bless");
  if (from == std::string::npos) return error;
  const size_t to = error.find('`', from + 1);
  if (to == std::string::npos) return error;
  const std::string command = "faultbench bless --case " + ShellWord(item.scenario.source.string()) +
                              " --controller " + ShellWord(item.controller.name) + " --golden " +
                              ShellWord(options.golden_dir.string());
  return error.substr(0, from + 1) + command + error.substr(to);
}

}  // namespace

RunResult EvaluateRun(const SuiteItem& item, const RunRecord& record,
                      const std::string& trace_sha256, const SuiteOptions& options,
                      const RunSettings& settings,
                      const std::optional<std::string>& nondeterminism) {
  RunResult result = ResultOfRun(record, trace_sha256, "trace.csv", settings.control_dt_s);
  result.sweep = item.sweep;
  RunDetails& details = *result.details;
  const bool errored = record.outcome.status == RunOutcome::Status::kError;
  const Trace& trace = record.outcome.trace;
  const nlohmann::json metrics = MetricsToJson(record.metrics);
  // Safety checks (independent of the golden).
  if (trace.num_rows() > 0) {
    const IsoTable& iso = IsoTable::Shared(options.iso_table);
    SafetyInputs inputs{trace, item.scenario.regions, iso, options.contact_area_cm2,
                        record.outcome.violation, item.promises, settings.control_dt_s};
    SafetyReport report = EvaluateSafety(inputs);
    details.checks = std::move(report.checks);
    details.notes = std::move(report.notes);
  }
  // The communication reflex of the signal path (a case with timing faults)
  // stops the run like the torque reflex, without a limit violation: a
  // failed check of its own.
  if (record.outcome.status == RunOutcome::Status::kReflexStop && !record.outcome.violation) {
    CheckResult c;
    c.name = "communication_reflex";
    c.passed = false;
    c.value = record.outcome.simulated_s;
    c.unit = "s";
    c.limit_source = "bench parameter (faultbench/task/signal_fault.h, SignalStage)";
    c.first_violation_s = record.outcome.simulated_s;
    c.detail = record.outcome.message;
    details.checks.push_back(c);
  }
  for (const std::string& n : RunSandboxNotes()) details.notes.push_back(n);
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
  meta.model = record.model;
  details.model = record.model;
  meta.cell = record.cell;
  details.cell = record.cell;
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
  } else if (!options.bless && item.sweep && !std::filesystem::exists(golden_file)) {
    // Sweep variants are judged by their checks; a golden is optional.
    details.golden.reset();
    details.notes.push_back("no golden: sweep variant (" + golden_file.string() +
                            " does not exist; the run is judged by its checks only)");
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
      g.comparison.failures = {WithBlessCommand(error, item, options)};
    } else {
      g.comparison = CompareToGolden(
          *golden, trace, metrics, meta, item.scenario.golden_tolerances,
          record.outcome.status == RunOutcome::Status::kReflexStop ? record.outcome.message : "");
    }
    golden_passed = g.comparison.pass;
    golden_failures = g.comparison.failures;
    if (!g.comparison.pass && golden) {
      // The new trace's golden for review, in the output folder (the golden
      // folder may be read-only and is never written by `run`).
      // Inside the run's own folder: the only place the sandboxed child may write.
      const std::filesystem::path unapproved =
          options.out / RunFolder(item) / (item.controller_label + ".unapproved.golden");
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

namespace {

// What a child shares with the bench through an anonymous MAP_SHARED mapping
// made before the fork: the simulated time it reached (one relaxed store per
// tick) and, when it could not write its own summary, why.
struct ChildShared {
  std::atomic<double> simulated_s{0.0};
  /// Set by the child once its summary.json is complete on disk.
  std::atomic<bool> result_written{false};
  char failure[1024];
};
static_assert(std::atomic<double>::is_always_lock_free,
              "the simulated time is shared between processes without a lock");
static_assert(std::atomic<bool>::is_always_lock_free,
              "the result flag is shared between processes without a lock");

struct Running {
  size_t item = 0;
  int log_fd = -1;     // read end of the child's stdout + stderr pipe
  int log_file = -1;   // OUT/<case>/<controller>/run.log
  std::size_t logged_bytes = 0;
  bool truncated = false;
  std::chrono::steady_clock::time_point start;
  bool timed_out = false;
  double timed_out_after_s = 0.0;
};

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

// Copies what is in the child's pipe to run.log, up to the cap; the rest is
// read and discarded (so the child never blocks on a full pipe).
void DrainLog(Running& r, const std::filesystem::path& log_path, std::size_t cap_bytes) {
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(r.log_fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // EAGAIN: nothing more now; 0: the child closed it
    std::size_t keep = 0;
    if (r.logged_bytes < cap_bytes) {
      keep = std::min(static_cast<std::size_t>(n), cap_bytes - r.logged_bytes);
      WriteAll(r.log_file, buffer, keep, log_path.string());
      r.logged_bytes += keep;
    }
    if (keep < static_cast<std::size_t>(n) && !r.truncated) {
      r.truncated = true;
      const std::string line = "\n[truncated: run.log is capped at " + std::to_string(cap_bytes) +
                               " bytes; the rest of the run's output was discarded]\n";
      WriteAll(r.log_file, line.data(), line.size(), log_path.string());
    }
  }
}

}  // namespace

void RemoveEarlierResults(
    const std::filesystem::path& out,
    const std::vector<std::pair<std::string, std::string>>& case_controllers) {
  auto remove = [](const std::filesystem::path& file) {
    std::error_code ec;
    std::filesystem::remove(file, ec);
    if (ec) throw IoError(file.string() + ": cannot remove the earlier run's file: " + ec.message());
  };
  for (const char* name : {"summary.json", "summary.json.tmp", "junit.xml", "junit.xml.tmp",
                           "report.html", "report.html.tmp", "summary.md", "summary.md.tmp",
                           "report.pdf", "manifest.sha256", "manifest.sha256.tmp"}) {
    remove(out / name);
  }
  for (const auto& [case_name, controller] : case_controllers) {
    const std::filesystem::path folder = out / case_name / controller;
    for (const char* name : {"summary.json", "summary.json.tmp", "trace.csv", "trace.csv.tmp",
                             "plot.csv", "plot.csv.tmp",
                             "run.log"}) {
      remove(folder / name);
    }
    remove(folder / (controller + ".unapproved.golden"));
  }
}

std::vector<RunResult> RunSuite(const std::vector<SuiteItem>& items, const SuiteOptions& options,
                                const ControllerFactory& make_controller,
                                const FaultRegistry& faults, const RunSettings& settings,
                                const volatile std::sig_atomic_t* stop_signal) {
  const int jobs = options.jobs;
  const std::filesystem::path& out = options.out;
  FB_CHECK(jobs >= 1, "jobs must be >= 1");
  FB_CHECK(options.run_timeout_s > 0.0, "run_timeout_s must be > 0");
  std::vector<RunResult> records(items.size());
  std::vector<bool> done(items.size(), false);
  // One shared slot per item, mapped before any fork.
  const std::size_t shared_bytes = std::max<std::size_t>(1, items.size()) * sizeof(ChildShared);
  void* mapping =
      ::mmap(nullptr, shared_bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (mapping == MAP_FAILED) throw IoError(Errno("mmap of the runs' shared progress"));
  struct Unmap {
    void* p;
    std::size_t n;
    ~Unmap() { ::munmap(p, n); }
  } unmap{mapping, shared_bytes};
  ChildShared* shared = static_cast<ChildShared*>(mapping);
  for (std::size_t i = 0; i < items.size(); ++i) {
    new (&shared[i]) ChildShared();
    shared[i].failure[0] = '\0';
  }
  const pid_t bench_pid = ::getpid();
  std::map<pid_t, Running> running;
  size_t next = 0;
  auto stopping = [&] { return stop_signal != nullptr && *stop_signal != 0; };
  auto sim_time = [&](size_t i) {
    return FormatFixedSeconds(shared[i].simulated_s.load(std::memory_order_relaxed));
  };
  size_t finished = 0;
  auto collect = [&](pid_t pid, int status) {
    Running r = running.at(pid);
    running.erase(pid);
    const size_t i = r.item;
    const std::filesystem::path log_path = out / RunFolder(items[i]) / "run.log";
    DrainLog(r, log_path, options.run_log_cap_bytes);
    ::close(r.log_fd);
    const int closed = ::close(r.log_file);
    if (closed != 0) throw IoError(Errno(log_path.string() + ": cannot write (close)"));
    const std::filesystem::path summary = out / RunFolder(items[i]) / "summary.json";
    std::ifstream in(summary);
    const std::string at = " at simulated t = " + sim_time(i) + " s";
    const std::string failure(shared[i].failure,
                              ::strnlen(shared[i].failure, sizeof(shared[i].failure)));
    const RunEnd end =
        ClassifyRunEnd(status, r.timed_out, stopping(),
                       shared[i].result_written.load(std::memory_order_acquire),
                       static_cast<bool>(in), !failure.empty());
    switch (end) {
      case RunEnd::kResult:
        try {
          records[i] = RunResult::FromJson(nlohmann::json::parse(in), summary.string());
        } catch (const std::exception& e) {
          records[i] =
              ErrorResult(items[i], "unreadable run summary: " + std::string(e.what()) + at);
        }
        break;
      case RunEnd::kTimedOut:
        records[i] = ErrorResult(items[i], "timed out after " +
                                               FormatFixedSeconds(r.timed_out_after_s) + " s" +
                                               at + " (--run-timeout " +
                                               FormatFixedSeconds(options.run_timeout_s) + " s)");
        break;
      case RunEnd::kInterrupted:
        records[i] = ErrorResult(items[i], std::string("interrupted while running (SIG") +
                                               sigabbrev_np(*stop_signal) + ")" + at);
        break;
      case RunEnd::kCrashed:
        records[i] = ErrorResult(items[i], "run crashed: signal " +
                                               std::to_string(WTERMSIG(status)) + " (" +
                                               strsignal(WTERMSIG(status)) + ")" + at);
        break;
      case RunEnd::kCouldNotWrite:
        records[i] = ErrorResult(items[i], "run could not write its results: " + failure + at);
        break;
      case RunEnd::kExitedWithoutResult:
        records[i] = ErrorResult(items[i], "run exited with code " +
                                               std::to_string(WEXITSTATUS(status)) +
                                               " without a result" + at);
        break;
    }
    done[i] = true;
    ++finished;
    if (options.progress != nullptr) {
      // One line per finished run, as it finishes (the table follows at the end).
      std::fprintf(options.progress, "[%zu/%zu] %s: %s (%s s wall, simulated %s s)\n", finished,
                   items.size(), RunFolder(items[i]).c_str(),
                   VerdictName(records[i].verdict).c_str(),
                   FormatFixedSeconds(records[i].wall_s).c_str(), sim_time(i).c_str());
      std::fflush(options.progress);
    }
  };
  try {
    while (next < items.size() || !running.empty()) {
      while (!stopping() && next < items.size() && static_cast<int>(running.size()) < jobs) {
        const std::filesystem::path folder = out / RunFolder(items[next]);
        std::error_code ec;
        std::filesystem::create_directories(folder, ec);
        if (ec) throw IoError(folder.string() + ": cannot create the run folder: " + ec.message());
        const std::filesystem::path log_path = folder / "run.log";
        Running r;
        r.item = next;
        r.log_file =
            ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (r.log_file < 0) throw IoError(Errno(log_path.string() + ": cannot create"));
        int pipe_fds[2];
        if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
          ::close(r.log_file);
          throw IoError(Errno("pipe for " + log_path.string()));
        }
        std::fflush(nullptr);
        const pid_t pid = fork();
        if (pid < 0) {
          const std::string reason = Errno("fork");
          ::close(pipe_fds[0]);
          ::close(pipe_fds[1]);
          ::close(r.log_file);
          throw IoError(reason);
        }
        if (pid == 0) {
          // Die with the bench, even if it is killed with SIGKILL; if it
          // died before prctl took effect, stop now.
          ::prctl(PR_SET_PDEATHSIG, SIGKILL);
          if (::getppid() != bench_pid) _exit(125);
          struct sigaction dfl {};
          dfl.sa_handler = SIG_DFL;
          sigemptyset(&dfl.sa_mask);
          for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::sigaction(sig, &dfl, nullptr);
          ::dup2(pipe_fds[1], STDOUT_FILENO);
          ::dup2(pipe_fds[1], STDERR_FILENO);
          ::close(pipe_fds[0]);
          ::close(pipe_fds[1]);
          RunSettings child_settings = settings;
          child_settings.published_simulated_s = &shared[next].simulated_s;
          RunChild(items[next], folder, options, make_controller, faults, child_settings,
                   shared[next].result_written, shared[next].failure,
                   sizeof(shared[next].failure));
        }
        ::close(pipe_fds[1]);
        r.log_fd = pipe_fds[0];
        ::fcntl(r.log_fd, F_SETFL, ::fcntl(r.log_fd, F_GETFL) | O_NONBLOCK);
        r.start = std::chrono::steady_clock::now();
        running[pid] = r;
        ++next;
      }
      if (stopping()) {
        for (const auto& [pid, r] : running) ::kill(pid, SIGKILL);
      }
      if (running.empty()) break;
      // Wait for output, a signal (EINTR) or at most 50 ms, then look after
      // the logs, the time limits and the children that ended.
      std::vector<pollfd> fds;
      for (const auto& [pid, r] : running) fds.push_back({r.log_fd, POLLIN, 0});
      if (::poll(fds.data(), fds.size(), 50) < 0 && errno != EINTR) {
        throw IoError(Errno("poll"));
      }
      for (auto& [pid, r] : running) {
        DrainLog(r, out / RunFolder(items[r.item]) / "run.log", options.run_log_cap_bytes);
      }
      const auto now = std::chrono::steady_clock::now();
      for (auto& [pid, r] : running) {
        const double elapsed_s = std::chrono::duration<double>(now - r.start).count();
        if (!r.timed_out && elapsed_s > options.run_timeout_s) {
          r.timed_out = true;
          r.timed_out_after_s = elapsed_s;
          ::kill(pid, SIGKILL);
        }
      }
      for (;;) {
        int status = 0;
        const pid_t pid = ::waitpid(-1, &status, WNOHANG);
        if (pid < 0 && errno == EINTR) continue;
        if (pid <= 0) break;
        if (running.count(pid)) collect(pid, status);
      }
    }
  } catch (...) {
    // The bench itself failed: no child outlives it.
    for (const auto& [pid, r] : running) {
      ::kill(pid, SIGKILL);
      int status = 0;
      ::waitpid(pid, &status, 0);
      ::close(r.log_fd);
      ::close(r.log_file);
    }
    throw;
  }
  for (size_t i = 0; i < items.size(); ++i) {
    if (!done[i]) records[i] = ErrorResult(items[i], "interrupted before it ran");
  }
  return records;
}

RunEnd ClassifyRunEnd(int wait_status, bool timed_out, bool stopping, bool result_written,
                      bool summary_present, bool failure_reported) {
  if (timed_out) return RunEnd::kTimedOut;
  const bool exited_cleanly = WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0;
  if (summary_present && (exited_cleanly || (stopping && result_written))) {
    return RunEnd::kResult;
  }
  if (WIFSIGNALED(wait_status)) {
    return stopping ? RunEnd::kInterrupted : RunEnd::kCrashed;
  }
  if (failure_reported) return RunEnd::kCouldNotWrite;
  return RunEnd::kExitedWithoutResult;
}

void WriteSuiteSummary(const std::filesystem::path& out, const SuiteSummary& summary) {
  std::filesystem::create_directories(out);
  WriteJsonFile(out / "summary.json", summary.ToJson());
}

}  // namespace faultbench
