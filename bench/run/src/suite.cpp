#include "faultbench/run/suite.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>

#include "faultbench/common/error.h"
#include "faultbench/run/sandbox.h"

namespace faultbench {
namespace {

const char* StatusName(RunOutcome::Status status) {
  switch (status) {
    case RunOutcome::Status::kCompleted: return "completed";
    case RunOutcome::Status::kReflexStop: return "reflex_stop";
    case RunOutcome::Status::kError: return "error";
  }
  return "error";
}

nlohmann::json Optional(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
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

nlohmann::json ErrorRecord(const SuiteItem& item, const std::string& message) {
  return {{"case", item.scenario.name},
          {"controller", item.controller_label},
          {"status", "error"},
          {"message", message},
          {"verdict", "error"},
          {"reasons", {"run error: " + message}},
          {"wall_s", 0.0},
          {"trace_sha256", nullptr},
          {"metrics", nullptr}};
}

// Child: run, write files, exit. Never returns.
[[noreturn]] void RunChild(const SuiteItem& item, const std::filesystem::path& folder,
                           const SuiteOptions& options, const ControllerFactory& make_controller,
                           const FaultRegistry& faults, const RunSettings& settings) {
  int code = 0;
  try {
    EnterRunSandbox(folder, options.golden_dir / item.scenario.name, options.bless);
    RunRecord record = RunCase(item.scenario, item.controller, make_controller, faults, settings);
    record.controller = item.controller_label;
    const std::string sha = record.outcome.trace.WriteCsv(folder / "trace.csv");
    WriteJsonFile(folder / "summary.json", EvaluateRun(item, record, sha, options, settings));
  } catch (const std::exception& e) {
    // Bad input was checked before the suite started; anything here is a
    // failure of this run, recorded as its error.
    try {
      WriteJsonFile(folder / "summary.json", ErrorRecord(item, e.what()));
    } catch (...) {
      code = 3;
    }
  }
  std::fflush(nullptr);
  _exit(code);
}

}  // namespace

std::filesystem::path RunFolder(const SuiteItem& item) {
  return std::filesystem::path(item.scenario.name) / item.controller_label;
}

nlohmann::json RunRecordToJson(const RunRecord& r, const std::string& trace_sha256,
                               const std::string& trace_file) {
  nlohmann::json faults = nlohmann::json::array();
  for (const auto& t : r.fault_times_s) faults.push_back({{"fired_at_s", Optional(t)}});
  nlohmann::json violation = nullptr;
  if (r.outcome.violation) {
    const LimitViolation& v = *r.outcome.violation;
    violation = {{"kind", v.kind == LimitViolation::Kind::kTorque ? "torque" : "torque_rate"},
                 {"time_s", v.time_s},
                 {"joint", v.joint + 1},
                 {"value", v.value},
                 {"limit", v.limit}};
  }
  return {
      {"case", r.case_name},
      {"controller", r.controller},
      {"status", StatusName(r.outcome.status)},
      {"message", r.outcome.message},
      {"violation", violation},
      {"duration_s", r.outcome.trace.num_rows() * 1e-3},
      {"simulated_s", r.outcome.simulated_s},
      {"wall_s", r.wall_s},
      {"trace", trace_file},
      {"trace_sha256", trace_sha256},
      {"events",
       {{"engage_start_s", Optional(r.events.engage_start_s)},
        {"unscrew_start_s", Optional(r.events.unscrew_start_s)},
        {"contact_loss_s", Optional(r.events.contact_loss_s)},
        {"screw_end_s", Optional(r.events.screw_end_s)},
        {"release_s", Optional(r.events.release_s)},
        {"interaction_start_s", Optional(r.events.interaction_start_s)}}},
      {"faults", faults},
      {"metrics", MetricsToJson(r.metrics)},
  };
}

nlohmann::json EvaluateRun(const SuiteItem& item, const RunRecord& record,
                           const std::string& trace_sha256, const SuiteOptions& options,
                           const RunSettings& settings) {
  nlohmann::json json = RunRecordToJson(record, trace_sha256, "trace.csv");
  const bool errored = record.outcome.status == RunOutcome::Status::kError;
  const Trace& trace = record.outcome.trace;
  // Safety checks (independent of the golden).
  std::vector<CheckResult> checks;
  nlohmann::json notes = nlohmann::json::array();
  if (trace.num_rows() > 0) {
    const IsoTable iso = IsoTable::Load(options.iso_table);
    SafetyInputs inputs{trace, item.scenario.regions, iso, options.contact_area_cm2,
                        record.outcome.violation, item.promises};
    const SafetyReport report = EvaluateSafety(inputs);
    checks = report.checks;
    for (const std::string& n : report.notes) notes.push_back(n);
  }
  for (const std::string& n : RunSandboxNotes()) notes.push_back(n);
  nlohmann::json checks_json = nlohmann::json::array();
  for (const CheckResult& c : checks) checks_json.push_back(c.ToJson());
  json["checks"] = checks_json;
  json["notes"] = notes;
  // Golden: compare, or write it when blessing.
  GoldenMetadata meta;
  meta.case_name = item.scenario.name;
  meta.controller = item.controller_label;
  meta.faultbench_version = options.faultbench_version;
  meta.git_commit = options.git_commit;
  meta.bullet_version = options.bullet_version;
  meta.compiler = options.compiler;
  meta.control_dt_s = 1e-3;
  meta.physics_substeps = settings.physics_substeps;
  meta.case_sha256 = item.case_sha256;
  meta.controller_params_sha256 = item.params_sha256;
  meta.trace_rows = trace.num_rows();
  const std::filesystem::path golden_file =
      GoldenPath(options.golden_dir, item.scenario.name, item.controller_label);
  bool golden_passed = true;
  std::vector<std::string> golden_failures;
  if (errored || trace.num_rows() == 0) {
    json["golden"] = nullptr;
  } else if (options.bless) {
    std::string ignored;
    const std::optional<Golden> before = ReadGolden(golden_file, &ignored);
    const Golden after = MakeGolden(trace, json["metrics"], meta, item.scenario.golden_tolerances);
    WriteGolden(golden_file, after);
    std::filesystem::remove(UnapprovedPath(options.golden_dir, item.scenario.name,
                                           item.controller_label));
    json["golden"] = {{"file", golden_file.string()}, {"blessed", true}};
    json["bless"] = DescribeBlessChange(before, after);
  } else {
    std::string error;
    const std::optional<Golden> golden = ReadGolden(golden_file, &error);
    GoldenComparison comparison;
    if (!golden) {
      comparison.pass = false;
      comparison.failures = {error};
    } else {
      comparison =
          CompareToGolden(*golden, trace, json["metrics"], meta, item.scenario.golden_tolerances);
    }
    golden_passed = comparison.pass;
    golden_failures = comparison.failures;
    nlohmann::json g = comparison.ToJson();
    g["file"] = golden_file.string();
    if (!comparison.pass && golden) {
      // The new trace's golden beside the approved one, for review.
      const std::filesystem::path unapproved =
          UnapprovedPath(options.golden_dir, item.scenario.name, item.controller_label);
      WriteGolden(unapproved, MakeGolden(trace, json["metrics"], meta,
                                         item.scenario.golden_tolerances));
      g["unapproved"] = unapproved.string();
    }
    json["golden"] = g;
  }
  std::vector<std::string> expected;
  if (auto it = item.scenario.expected_failures.find(item.controller.name);
      it != item.scenario.expected_failures.end()) {
    expected = it->second;
  }
  const VerdictResult verdict = DecideVerdict(errored, record.outcome.message, checks, expected,
                                              golden_passed, golden_failures);
  json["verdict"] = VerdictName(verdict.verdict);
  json["reasons"] = verdict.reasons;
  json["expected_failures"] = expected;
  return json;
}

std::vector<nlohmann::json> RunSuite(const std::vector<SuiteItem>& items,
                                     const SuiteOptions& options,
                                     const ControllerFactory& make_controller,
                                     const FaultRegistry& faults, const RunSettings& settings,
                                     const volatile bool* interrupted) {
  const int jobs = options.jobs;
  const std::filesystem::path& out = options.out;
  FB_CHECK(jobs >= 1, "jobs must be >= 1");
  std::vector<nlohmann::json> records(items.size());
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
        records[i] = nlohmann::json::parse(in);
      } catch (const std::exception& e) {
        records[i] = ErrorRecord(items[i], "unreadable run summary: " + std::string(e.what()));
      }
    } else if (WIFSIGNALED(status) && interrupted != nullptr && *interrupted) {
      records[i] = ErrorRecord(items[i], "interrupted while running (SIGINT)");
    } else if (WIFSIGNALED(status)) {
      records[i] = ErrorRecord(items[i], "run crashed: signal " + std::to_string(WTERMSIG(status)) +
                                             " (" + strsignal(WTERMSIG(status)) + ")");
    } else {
      records[i] = ErrorRecord(items[i], "run exited with code " +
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
    if (!done[i]) records[i] = ErrorRecord(items[i], "interrupted before it ran");
  }
  return records;
}

void WriteSuiteSummary(const std::filesystem::path& out, const std::vector<nlohmann::json>& records,
                       const nlohmann::json& header) {
  nlohmann::json summary = header;
  summary["runs"] = records;
  std::filesystem::create_directories(out);
  WriteJsonFile(out / "summary.json", summary);
}

}  // namespace faultbench
