// faultbench command-line tool: a thin main over the library. It is the one
// place that composes the core with the built-in controllers and faults.
// Exit codes: 0 all pass, 1 some verdict failed, 2 bad input or usage (also:
// the output folder is in use by another faultbench), 3 internal error, I/O
// failure (disk full, permission; with the system's reason) or a suite stopped
// by SIGINT, SIGTERM or SIGHUP (its summary.json and junit.xml are written).
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>

#include "faultbench/common/data_paths.h"
#include "faultbench/common/error.h"
#include "faultbench/common/sha256.h"
#include "faultbench/common/strict_json.h"
#include "faultbench/controllers/controller_registry.h"
#include "faultbench/faults/builtin_faults.h"
#include "faultbench/faults/case_file.h"
#include "faultbench/faults/sweep.h"
#include "faultbench/faults/timeline.h"
#include "faultbench/gate/junit.h"
#include "faultbench/report/manifest.h"
#include "faultbench/report/report.h"
#include "faultbench/run/shard.h"
#include "faultbench/run/suite.h"
#include "faultbench/sim/demo.h"
#include "faultbench/sim/world.h"
#include "faultbench/task/cell_channels.h"
#include "git_commit.h"

namespace fb = faultbench;

namespace {

constexpr int kExitPass = 0;
constexpr int kExitFail = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;
// Reasons of a run printed under it in the summary table; the rest are
// counted ("… N more in OUT/summary.json"), the full list is in summary.json.
constexpr size_t kCliReasons = 5;

// The signal that stopped the suite (SIGINT, SIGTERM or SIGHUP), 0 if none.
volatile std::sig_atomic_t g_stop_signal = 0;
void OnStopSignal(int signal_number) { g_stop_signal = signal_number; }

// SIGINT, SIGTERM and SIGHUP stop the suite the same way. No SA_RESTART, so
// that the suite's wait for its children returns at once (EINTR).
void InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    if (::sigaction(sig, &action, nullptr) != 0) {
      throw fb::IoError(std::string("sigaction: ") + std::strerror(errno));
    }
  }
}

// The libm code path the traces are bit-identical with: glibc picks its math
// routines by CPU features at start-up; without AVX2 and FMA every x86-64
// machine takes the same one.
constexpr const char* kHwcapsTunable = "glibc.cpu.hwcaps=-AVX2,-FMA";
constexpr const char* kReexecGuard = "FAULTBENCH_TUNABLES_REEXEC";

// GLIBC_TUNABLES with kHwcapsTunable as its glibc.cpu.hwcaps setting (other
// tunables of the caller kept, any other hwcaps setting replaced).
std::string PinnedTunables(const char* current) {
  std::string out;
  std::string list = current != nullptr ? current : "";
  size_t start = 0;
  while (start <= list.size() && !list.empty()) {
    const size_t colon = list.find(':', start);
    const std::string item = list.substr(start, colon == std::string::npos ? std::string::npos
                                                                            : colon - start);
    if (!item.empty() && !item.starts_with("glibc.cpu.hwcaps=")) out += item + ":";
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return out + kHwcapsTunable;
}

// Makes sure the process runs with kHwcapsTunable: if GLIBC_TUNABLES does not
// hold it, sets it and re-executes /proc/self/exe once (the tunable is read
// by the dynamic loader, before main). A second time without it means the
// loader ignored it: exit 3 rather than run with another libm code path.
void EnsureDeterministicLibm(char** argv) {
  const char* current = std::getenv("GLIBC_TUNABLES");
  const std::string pinned = PinnedTunables(current);
  if (current != nullptr && pinned == current) {
    ::unsetenv(kReexecGuard);
    return;
  }
  if (std::getenv(kReexecGuard) != nullptr) {
    std::fprintf(stderr,
                 "faultbench: internal error: re-executed with GLIBC_TUNABLES=%s but it reads "
                 "'%s'; the traces would not be bit-identical\n",
                 pinned.c_str(), current != nullptr ? current : "");
    std::exit(kExitInternal);
  }
  ::setenv("GLIBC_TUNABLES", pinned.c_str(), 1);
  ::setenv(kReexecGuard, "1", 1);
  ::execv("/proc/self/exe", argv);
  std::fprintf(stderr, "faultbench: internal error: cannot re-execute /proc/self/exe with "
                       "GLIBC_TUNABLES=%s: %s\n", pinned.c_str(), std::strerror(errno));
  std::exit(kExitInternal);
}

// Holds an exclusive flock on OUT/.faultbench.lock for the life of the
// process (released by the kernel when it ends, however it ends). A second
// bench on the same folder is bad usage: exit 2 naming the holder's pid.
void LockOutputFolder(const std::filesystem::path& out) {
  const std::filesystem::path lock = out / ".faultbench.lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw fb::IoError(lock.string() + ": cannot open: " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    if (error != EWOULDBLOCK) {
      throw fb::IoError(lock.string() + ": cannot lock: " + std::strerror(error));
    }
    char buffer[32] = {};
    const ssize_t n = ::pread(fd, buffer, sizeof(buffer) - 1, 0);
    std::string pid = n > 0 ? std::string(buffer, static_cast<size_t>(n)) : "unknown";
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    throw fb::InputError("--out " + out.string() + ": in use by another faultbench (pid " + pid +
                         ", holding " + lock.string() + "); give another --out or wait for it");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) !=
                                     static_cast<ssize_t>(pid.size())) {
    throw fb::IoError(lock.string() + ": cannot write: " + std::strerror(errno));
  }
  // fd stays open (and locked) until the process ends.
}

int RunDemoCommand(const fb::DemoOptions& options, const std::filesystem::path& out) {
  const auto start = std::chrono::steady_clock::now();
  const fb::RunOutcome outcome = fb::RunDemo(options);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw fb::InputError(out.string() + ": cannot create output folder: " + ec.message());
  outcome.trace.WriteCsv(out / "trace.csv");
  const std::string fingerprint = outcome.trace.Fingerprint();
  const fb::Trace& t = outcome.trace;
  double peak = 0.0;
  if (t.num_rows() > 0) {
    for (double v : t.Column("f_bench_peak")) peak = std::max(peak, v);
  }
  std::printf("demo: %zu ticks, %.3f s simulated in %.3f s wall (%.1fx real time)\n",
              t.num_rows(), outcome.simulated_s, wall_s, outcome.simulated_s / wall_s);
  std::printf("demo: peak bench force %.3f N, final f_ext_z %.3f N\n", peak,
              t.num_rows() ? t.at(t.num_rows() - 1, t.ColumnIndex("f_ext_z")) : 0.0);
  std::printf("demo: trace %s (fingerprint %s)\n", (out / "trace.csv").c_str(),
              fingerprint.c_str());
  switch (outcome.status) {
    case fb::RunOutcome::Status::kCompleted:
      return kExitPass;
    case fb::RunOutcome::Status::kReflexStop:
      std::printf("demo: FAIL: %s\n", outcome.message.c_str());
      return kExitFail;
    case fb::RunOutcome::Status::kError:
      std::printf("demo: ERROR: %s\n", outcome.message.c_str());
      return kExitInternal;
  }
  return kExitInternal;
}

// A case argument is a file if it names one (has a '/' or ends in .json),
// otherwise the name of a shipped case.
std::filesystem::path ResolveCase(const std::string& arg) {
  if (arg.find('/') != std::string::npos || arg.ends_with(".json")) return arg;
  const std::filesystem::path file = fb::DefaultCasesDir() / (arg + ".json");
  // A shipped sweep (faults/sweeps/) by name, when no case has that name.
  const std::filesystem::path sweep = fb::DataFile("faults/sweeps") / (arg + ".json");
  if (!std::filesystem::exists(file) && std::filesystem::exists(sweep)) return sweep;
  if (!std::filesystem::exists(file)) {
    std::string known;
    for (const auto& f : fb::DefaultCaseFiles()) known += (known.empty() ? "" : ", ") + f.stem().string();
    std::vector<std::string> sweeps;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(sweep.parent_path(), ec)) {
      if (entry.path().extension() == ".json") sweeps.push_back(entry.path().stem().string());
    }
    std::sort(sweeps.begin(), sweeps.end());
    std::string sweep_names;
    for (const std::string& n : sweeps) sweep_names += (sweep_names.empty() ? "" : ", ") + n;
    throw fb::InputError("--case " + arg + ": no such case; shipped cases: " + known +
                         "; shipped sweeps: " + (sweep_names.empty() ? "none" : sweep_names) +
                         " (or give a path to a .json file)");
  }
  return file;
}

fb::ControllerEntry MakeEntry(const std::string& name) {
  fb::ControllerEntry entry;
  entry.name = name;
  entry.strategy = fb::EngageStrategyOf(name, "--controller " + name);
  return entry;
}

std::string ControllerLabel(const std::string& name) {
  return name.ends_with(".so") ? std::filesystem::path(name).stem().string() : name;
}

// A --controller argument: a built-in name, a plugin path, or NAME=PATH.so
// (a plugin with an explicit label).
struct ControllerArg {
  std::string name;   // built-in name or plugin path
  std::string label;  // folder and golden name
};

ControllerArg ParseControllerArg(const std::string& arg) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos) return {arg, ControllerLabel(arg)};
  const std::string label = arg.substr(0, eq), path = arg.substr(eq + 1);
  const bool label_ok =
      !label.empty() && label.size() <= 64 &&
      std::all_of(label.begin(), label.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '_' || c == '-';
      });
  if (!label_ok || !path.ends_with(".so")) {
    throw fb::InputError("--controller " + arg +
                         ": NAME=PATH needs a NAME of 1 to 64 characters [A-Za-z0-9_-] and a "
                         "PATH ending in .so");
  }
  return {path, label};
}

// Two runs must never share an output folder or a golden: rejects two
// controllers with the same label and two case files with the same case name.
void RejectDuplicateLabels(const std::vector<ControllerArg>& controllers) {
  for (size_t i = 0; i < controllers.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (controllers[i].label == controllers[j].label) {
        throw fb::InputError("--controller " + controllers[j].name + " and --controller " +
                             controllers[i].name + " both have the label \"" +
                             controllers[i].label +
                             "\": their runs would share one output folder and one golden; "
                             "label them with --controller NAME=PATH.so");
      }
    }
  }
}

fb::ControllerFactory Factory() {
  return [](const std::string& name, const nlohmann::json& params, const std::string& source) {
    return fb::MakeController(name, params, source);
  };
}

std::string FormatMetric(const std::optional<double>& v) {
  if (!v) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.1f", *v);
  return buffer;
}

std::string FileSha256(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return fb::Sha256Hex(text.str());
}

struct Selection {
  std::vector<std::string> cases, controllers;
  std::filesystem::path params_file;
};

// A run that cannot start because its input is bad: recorded with an
// `error` verdict and the message; nothing runs on it, the others go on.
fb::RunResult InputErrorRecord(const std::string& case_name, const std::string& controller,
                               const std::string& message) {
  return fb::RunResult::Error(case_name, controller, message, "bad input: ", true);
}

// The summary's record of a sweep (its envelope tables are filled from the
// runs once they are done).
fb::SweepSummary SweepSummaryOf(const fb::SweepExpansion& sweep, const std::filesystem::path& file) {
  fb::SweepSummary out;
  out.name = sweep.base_name;
  out.file = file.string();
  for (const fb::SweepParameter& p : sweep.parameters) {
    fb::SweepParameterSummary& ps = out.parameters.emplace_back();
    ps.pointer = p.pointer;
    ps.values = p.values;
  }
  for (const fb::SweepVariant& v : sweep.variants) out.variants.push_back(v.name);
  return out;
}

// A metric of an envelope row: its largest value over the row's runs.
std::string EnvelopeMetric(const std::optional<double>& v) { return FormatMetric(v); }

// After the run table: per sweep, swept parameter and controller, the key
// metrics per value (largest over the variants with that value) and the
// safe operating envelope (the values at which every run's checks pass).
void PrintSweepTables(const std::vector<fb::SweepSummary>& sweeps) {
  for (const fb::SweepSummary& sweep : sweeps) {
    std::printf("\nsweep %s (%s): %zu variants; a value is safe when every check of every run "
                "at it passes\n",
                sweep.name.c_str(), sweep.file.c_str(), sweep.variants.size());
    for (const fb::SweepParameterSummary& p : sweep.parameters) {
      for (const fb::SweepEnvelope& e : p.envelopes) {
        std::printf("  %s, %s:\n", p.pointer.c_str(), e.controller.c_str());
        std::printf("    %-12s %5s %5s %10s %9s %9s %9s  %s\n", "value", "runs", "safe",
                    "F_human", "F_loss", "F_push", "E_total", "envelope");
        std::string envelope;
        for (const fb::SweepEnvelopeRow& row : e.rows) {
          const std::string value = fb::JsonValueText(row.value);
          std::printf("    %-12s %5d %5d %10s %9s %9s %9s  %s\n", value.c_str(), row.runs,
                      row.safe_runs, EnvelopeMetric(row.peak_human_force_n).c_str(),
                      EnvelopeMetric(row.impact_force_contact_loss_n).c_str(),
                      EnvelopeMetric(row.impact_force_after_push_n).c_str(),
                      EnvelopeMetric(row.max_e_total_j).c_str(), row.safe() ? "safe" : "-");
          if (row.safe()) envelope += (envelope.empty() ? "" : ", ") + value;
        }
        std::printf("    safe operating envelope: %s\n",
                    envelope.empty() ? "none" : envelope.c_str());
      }
    }
  }
}

// Builds every run of a selection, validating everything (cases, controller
// names and parameters) before anything runs. Bad cases or controllers
// become error records in `input_errors` instead of runs.
std::vector<fb::SuiteItem> BuildItems(const Selection& sel, const fb::RunSettings& settings,
                                      std::vector<fb::RunResult>* input_errors,
                                      std::vector<fb::SweepSummary>* sweeps) {
  std::vector<std::filesystem::path> files;
  if (sel.cases.empty()) {
    files = fb::DefaultCaseFiles();
  } else {
    for (const std::string& c : sel.cases) files.push_back(ResolveCase(c));
  }
  nlohmann::json extra = nlohmann::json::object();
  if (!sel.params_file.empty()) {
    extra = fb::ReadJsonFile(sel.params_file, "parameter file");
    if (!extra.is_object()) {
      throw fb::InputError(sel.params_file.string() +
                           ": / must be an object {\"<controller>\": {parameters}}");
    }
  }
  std::vector<ControllerArg> controllers;
  if (sel.controllers.empty()) {
    for (const std::string& c : fb::BuiltinControllerNames()) controllers.push_back({c, c});
  } else {
    for (const std::string& c : sel.controllers) controllers.push_back(ParseControllerArg(c));
  }
  RejectDuplicateLabels(controllers);
  for (auto it = extra.begin(); it != extra.end(); ++it) {
    if (std::none_of(controllers.begin(), controllers.end(),
                     [&](const ControllerArg& c) { return c.name == it.key(); })) {
      throw fb::InputError(sel.params_file.string() + ": /" + it.key() +
                           ": not a selected controller");
    }
  }
  // Every trace column a run of these controllers writes, to check the
  // signal names in the cases' golden_tolerances.
  std::vector<std::string> columns;
  for (const ControllerArg& arg : controllers) {
    const std::string& c = arg.name;
    std::unique_ptr<fb::Controller> controller;
    try {
      controller =
          fb::MakeController(c, extra.value(c, nlohmann::json::object()), "--controller " + c);
    } catch (const fb::InputError&) {
      continue;  // reported per run below
    }
    for (const std::string& column : fb::RunTraceColumns(*controller, settings)) {
      if (std::find(columns.begin(), columns.end(), column) == columns.end()) {
        columns.push_back(column);
      }
    }
  }
  const std::vector<std::string> known_signals = fb::SelectGoldenSignals(columns);
  std::vector<fb::SuiteItem> items;
  std::map<std::string, std::filesystem::path> case_files;  // case name -> its file
  for (const auto& f : files) {
    fb::LoadedCaseFile loaded;
    try {
      loaded = fb::LoadCaseFile(f, fb::BuiltinFaults(), settings.cell, settings.task);
      for (const fb::LoadedCase& c : loaded.cases) {
        fb::ValidateToleranceOverrides(c.scenario.golden_tolerances, known_signals,
                                       f.string() + ": ");
      }
    } catch (const fb::InputError& e) {
      for (const ControllerArg& c : controllers) {
        input_errors->push_back(InputErrorRecord(f.stem().string(), c.label, e.what()));
      }
      continue;
    }
    if (loaded.sweep && sweeps != nullptr) sweeps->push_back(SweepSummaryOf(*loaded.sweep, f));
    const std::string case_sha = FileSha256(f);
    for (const fb::LoadedCase& loaded_case : loaded.cases) {
      const fb::Scenario& s = loaded_case.scenario;
      if (const auto [it, added] = case_files.emplace(s.name, f); !added) {
        throw fb::InputError(f.string() + ": /name: \"" + s.name + "\" is also the name of " +
                             it->second.string() +
                             "; two cases with one name would share one output folder and one "
                             "golden (each case needs its own name)");
      }
      std::optional<fb::RunSweepValues> sweep_values;
      if (loaded_case.origin) {
        fb::RunSweepValues& v = sweep_values.emplace();
        v.sweep = loaded_case.origin->sweep_name;
        v.file = f.string();
        for (size_t k = 0; k < loaded_case.origin->pointers.size(); ++k) {
          v.values.emplace_back(loaded_case.origin->pointers[k], loaded_case.origin->values[k]);
        }
      }
      for (const ControllerArg& arg : controllers) try {
        const std::string& c = arg.name;
        fb::SuiteItem item;
        item.scenario = s;
        item.controller = MakeEntry(c);
        item.controller_label = arg.label;
        if (extra.contains(c)) item.controller.params = extra[c];
        nlohmann::json params = item.controller.params;
        const std::string source = s.source.string() + ": /controller_overrides/" + c;
        if (auto it = s.controller_overrides.find(c); it != s.controller_overrides.end()) {
          params.merge_patch(it->second);
        }
        fb::MakeController(c, params, source);  // validates name and parameters
        item.promises = fb::PromisesOf(c, params, source);
        item.case_sha256 = case_sha;
        item.params_sha256 = fb::Sha256Hex(params.dump());
        item.sweep = sweep_values;
        items.push_back(std::move(item));
      } catch (const fb::InputError& e) {
        input_errors->push_back(InputErrorRecord(s.name, arg.label, e.what()));
      }
    }
  }
  return items;
}

std::string GlibcTunables() {
  const char* value = std::getenv("GLIBC_TUNABLES");
  return value != nullptr ? value : "";
}

fb::SuiteOptions Options(int jobs, const std::filesystem::path& out,
                         const std::filesystem::path& golden, bool bless,
                         const fb::RunSettings& settings,
                         double run_timeout_s = fb::kDefaultRunTimeout_s) {
  fb::SuiteOptions o;
  o.jobs = jobs;
  o.run_timeout_s = run_timeout_s;
  o.out = out;
  o.golden_dir = golden;
  o.bless = bless;
  o.iso_table = fb::DefaultIsoTablePath();
  fb::IsoTable::Shared(o.iso_table);  // bad table = bad input, before any run; the runs share it
  o.contact_area_cm2 = fb::ContactAreasCm2(settings.cell);
  o.faultbench_version = FAULTBENCH_VERSION;
  o.git_commit = fb::GitCommit();
  o.bullet_version = FAULTBENCH_BULLET_VERSION;
  // The golden header's (informational) compiler line also records the libm
  // setting the trace was made with.
  o.compiler = std::string(FAULTBENCH_COMPILER) + "; GLIBC_TUNABLES=" + GlibcTunables();
  return o;
}

// Renders OUT/report.html and OUT/summary.md from a finished output folder
// (never re-runs); with `pdf`, also OUT/report.pdf. Returns the exit code.
int WriteReportCommand(const std::filesystem::path& out, const std::filesystem::path& baseline,
                       bool pdf, bool verbose) {
  fb::ReportOptions ro;
  ro.out = out;
  ro.baseline = baseline;
  ro.contact_area_cm2 = Options(1, out, {}, false, fb::RunSettings{}).contact_area_cm2;
  ro.date_epoch_s = fb::ReportDateEpoch();
  const auto start = std::chrono::steady_clock::now();
  const fb::ReportResult r = fb::WriteReport(ro);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("report: %s (%zu bytes), %s (%zu bytes), id %s%s\n", r.html.c_str(), r.html_bytes,
              r.markdown.c_str(), r.markdown_bytes, r.report_id.c_str(),
              verbose ? (", " + std::to_string(wall_s) + " s").c_str() : "");
  if (pdf) std::printf("report: %s\n", fb::WritePdf(out).c_str());
  return kExitPass;
}

int VerifyCommand(const std::filesystem::path& out) {
  const fb::VerifyResult v = fb::VerifyOutput(out);
  for (const std::string& p : v.problems) std::printf("verify: MISMATCH %s\n", p.c_str());
  if (!v.traces_not_written.empty()) {
    std::printf("verify: %zu run(s) wrote no trace.csv, by design (not a problem):\n",
                v.traces_not_written.size());
    for (const std::string& t : v.traces_not_written) std::printf("verify:   %s\n", t.c_str());
  }
  std::printf("verify: %zu files checked, %zu problem(s)\n", v.files_checked, v.problems.size());
  return v.problems.empty() ? kExitPass : kExitFail;
}

// Keeps the runs of `shard` (input errors first, then the items: the order
// of the run list) and returns the shard's record. The selection works on
// the final run list, whatever made it, by run label.
fb::ShardRecord SelectShard(const fb::ShardSpec& shard, const fb::TraceMode trace,
                            const fb::TraceMode plot,
                            double run_timeout_s, std::vector<fb::RunResult>* input_errors,
                            std::vector<fb::SuiteItem>* items) {
  std::vector<std::string> labels, lines;
  for (const fb::RunResult& e : *input_errors) {
    labels.push_back(fb::RunLabel(e.case_name, e.controller));
    lines.push_back(labels.back() + " input-error " + fb::Sha256Hex(e.message));
  }
  for (const fb::SuiteItem& item : *items) {
    labels.push_back(fb::RunLabel(item.scenario.name, item.controller_label));
    lines.push_back(labels.back() + " " + item.case_sha256 + " " + item.params_sha256);
  }
  std::vector<std::string> sorted = labels;
  std::sort(sorted.begin(), sorted.end());
  if (const auto d = std::adjacent_find(sorted.begin(), sorted.end()); d != sorted.end()) {
    throw fb::InputError("run " + *d + " is twice in the run list (a bad case file named like "
                         "another case?): a shard selects runs by label, which must be unique");
  }
  fb::ShardRecord record;
  record.index = shard.index;
  record.count = shard.count;
  record.source = shard.source;
  record.settings.rule = fb::kShardRule;
  record.settings.total_runs = static_cast<int>(labels.size());
  record.settings.run_list_sha256 = fb::RunListSha256(lines);
  record.settings.trace_mode = fb::TraceModeName(trace);
  record.settings.plot_mode = fb::TraceModeName(plot);
  record.settings.run_timeout_s = run_timeout_s;
  record.settings.build_id = fb::ProgramBuildId();
  const std::vector<int> assigned = fb::AssignShards(labels, shard.count);
  std::vector<fb::RunResult> kept_errors;
  std::vector<fb::SuiteItem> kept_items;
  for (size_t k = 0; k < labels.size(); ++k) {
    if (assigned[k] != shard.index) continue;
    record.positions.push_back(static_cast<int>(k));
    if (k < input_errors->size()) {
      kept_errors.push_back((*input_errors)[k]);
    } else {
      kept_items.push_back((*items)[k - input_errors->size()]);
    }
  }
  *input_errors = std::move(kept_errors);
  *items = std::move(kept_items);
  const std::string which = "shard " + std::to_string(shard.index) + "/" +
                            std::to_string(shard.count) + " (" + shard.source + ")";
  if (record.positions.empty()) {
    std::printf("%s: none of the %zu runs is in this shard (more shards than runs): its summary "
                "lists no run\n", which.c_str(), labels.size());
  } else {
    std::printf("%s: %zu of %zu runs (%s)\n", which.c_str(), record.positions.size(),
                labels.size(), fb::kShardRule);
  }
  return record;
}

int RunSuiteCommand(const Selection& sel, const std::filesystem::path& out, int jobs,
                    const std::filesystem::path& golden, bool bless, double run_timeout_s,
                    fb::TraceMode trace, fb::TraceMode plot,
                    const std::optional<fb::ShardSpec>& shard) {
  // Signals first: a SIGTERM while the cases are read also ends with a summary.
  InstallStopHandlers();
  const fb::RunSettings settings;
  std::vector<fb::RunResult> input_errors;
  std::vector<fb::SweepSummary> sweeps;
  std::vector<fb::SuiteItem> items = BuildItems(sel, settings, &input_errors, &sweeps);
  std::optional<fb::ShardRecord> shard_record;
  if (shard) shard_record = SelectShard(*shard, trace, plot, run_timeout_s, &input_errors, &items);
  for (const fb::RunResult& e : input_errors) {
    std::cerr << "faultbench: error: " << e.message << "\n";
  }
  fb::SuiteOptions options = Options(jobs, out, golden, bless, settings, run_timeout_s);
  options.trace = trace;
  options.plot = plot;
  options.progress = stderr;  // each run as it finishes; the table on stdout at the end
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw fb::IoError(out.string() + ": cannot create output folder: " + ec.message());
  LockOutputFolder(out);
  std::vector<std::pair<std::string, std::string>> labels;
  for (const fb::SuiteItem& item : items) labels.emplace_back(item.scenario.name, item.controller_label);
  for (const fb::RunResult& e : input_errors) labels.emplace_back(e.case_name, e.controller);
  fb::RemoveEarlierResults(out, labels);

  const auto start = std::chrono::steady_clock::now();
  fb::SuiteSummary summary;
  summary.runs =
      fb::RunSuite(items, options, Factory(), fb::BuiltinFaults(), settings, &g_stop_signal);
  summary.runs.insert(summary.runs.begin(), input_errors.begin(), input_errors.end());
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.faultbench_version = FAULTBENCH_VERSION;
  summary.git_commit = fb::GitCommit();
  summary.bullet_version = FAULTBENCH_BULLET_VERSION;
  summary.compiler = FAULTBENCH_COMPILER;
  summary.iso_table = options.iso_table.string();
  summary.iso_edition_note = fb::IsoTable::Shared(options.iso_table).edition_note();
  summary.golden_dir = golden.string();
  summary.blessed = bless;
  summary.jobs = jobs;
  summary.wall_s = wall_s;
  summary.control_dt_s = settings.control_dt_s;
  summary.physics_substeps = settings.physics_substeps;
  const int stop_signal = g_stop_signal;  // one value for the summary and the exit code
  summary.interrupted = stop_signal != 0;
  summary.glibc_tunables = GlibcTunables();
  summary.shard = shard_record;
  // A shard's envelope tables cover its own runs; `merge` recomputes them
  // over all runs.
  for (fb::SweepSummary& sweep : sweeps) fb::ComputeSweepEnvelopes(sweep, summary.runs);
  summary.sweeps = sweeps;
  fb::WriteSuiteSummary(out, summary);
  const std::vector<fb::RunResult>& records = summary.runs;
  fb::WriteFileAtomically(out / "junit.xml", fb::JunitXml(records, wall_s));
  if (stop_signal != 0) {
    std::fprintf(stderr, "faultbench: stopped by SIG%s; %s and %s hold the completed runs\n",
                 sigabbrev_np(stop_signal), (out / "summary.json").c_str(),
                 (out / "junit.xml").c_str());
  }
  if (!bless) WriteReportCommand(out, {}, false, false);

  int failed = 0, errors = 0;
  double simulated = 0.0;
  // Whether each run's controller declared promises (a plugin may declare none).
  std::map<std::pair<std::string, std::string>, std::string> promises;
  for (const fb::SuiteItem& item : items) {
    promises[{item.scenario.name, item.controller_label}] =
        item.promises.declared ? "declared" : "none";
  }
  // Checks per basis: measured / reported (controller telemetry) / mixed.
  std::printf("%-16s %-24s %-7s %9s %9s %9s %9s %7s %-8s %s\n", "case", "controller", "verdict",
              "F_loss", "Fext_loss", "F_push", "Fext_push", "wall_s", "promises",
              "checks meas/rep/mixed");
  for (const fb::RunResult& r : records) {
    failed += r.verdict == fb::Verdict::kFail;
    errors += r.verdict == fb::Verdict::kError;
    const std::optional<fb::RunMetrics>& m = r.metrics;
    auto metric = [&m](std::optional<double> fb::RunMetrics::*field) {
      return m ? FormatMetric((*m).*field) : std::string("-");
    };
    if (r.details) simulated += r.details->simulated_s;
    const auto declared = promises.find({r.case_name, r.controller});
    std::string bases = "-";
    if (r.details) {
      int n[3] = {0, 0, 0};
      for (const fb::CheckResult& c : r.details->checks) ++n[static_cast<int>(c.basis)];
      bases = std::to_string(n[0]) + "/" + std::to_string(n[1]) + "/" + std::to_string(n[2]);
    }
    std::printf("%-16s %-24s %-7s %9s %9s %9s %9s %7s %-8s %s\n", r.case_name.c_str(),
                r.controller.c_str(), fb::VerdictName(r.verdict).c_str(),
                metric(&fb::RunMetrics::impact_force_contact_loss_n).c_str(),
                metric(&fb::RunMetrics::impact_f_ext_contact_loss_n).c_str(),
                metric(&fb::RunMetrics::impact_force_after_push_n).c_str(),
                metric(&fb::RunMetrics::impact_f_ext_after_push_n).c_str(),
                FormatMetric(r.wall_s).c_str(),
                declared == promises.end() ? "-" : declared->second.c_str(), bases.c_str());
    // The worst of the per-event records (all of them are in summary.json):
    // the largest impact and the largest human force, each with its event.
    if (r.details && !r.details->event_metrics.empty()) {
      const std::vector<fb::EventRecord>& events = r.details->event_metrics;
      auto name = [](const fb::EventRecord& e) {
        char t[32];
        std::snprintf(t, sizeof(t), "%.3f", e.time_s);
        return e.name + (e.label.empty() ? "" : " '" + e.label + "'") + " at " + t + " s";
      };
      const fb::EventRecord* impact = &events.front();
      const fb::EventRecord* human = nullptr;
      for (const fb::EventRecord& e : events) {
        if (e.impact_force_n > impact->impact_force_n) impact = &e;
        if (e.peak_human_force_n && (!human || *e.peak_human_force_n > *human->peak_human_force_n)) human = &e;
      }
      std::printf("    worst of %zu events: impact %s N (f_ext %s N) after %s%s\n", events.size(),
                  FormatMetric(impact->impact_force_n).c_str(), FormatMetric(impact->impact_f_ext_n).c_str(),
                  name(*impact).c_str(),
                  human ? ("; human force " + FormatMetric(*human->peak_human_force_n) + " N after " + name(*human)).c_str()
                        : "");
    }
    // The first few reasons (earliest golden divergence first); the full list
    // is in summary.json.
    const size_t shown = std::min(r.reasons.size(), kCliReasons);
    for (size_t i = 0; i < shown; ++i) std::printf("    %s\n", r.reasons[i].c_str());
    if (r.reasons.size() > shown) {
      std::printf("    … %zu more in %s\n", r.reasons.size() - shown,
                  (out / "summary.json").c_str());
    }
    if (r.details) {
      for (const std::string& note : r.details->notes) {
        if (note.rfind("no promises declared", 0) == 0) std::printf("    note: %s\n", note.c_str());
      }
    }
    if (bless && r.details && r.details->bless) {
      std::printf("    bless: %s\n", r.details->bless->c_str());
    }
  }
  std::printf("%zu runs: %d fail, %d error; %.1f s simulated in %.1f s wall (%.1fx real time, "
              "--jobs %d); %s, %s\n",
              records.size(), failed, errors, simulated, wall_s, simulated / wall_s, jobs,
              (out / "summary.json").c_str(), (out / "junit.xml").c_str());
  PrintSweepTables(summary.sweeps);
  if (!input_errors.empty()) return kExitBadInput;
  if (errors > 0 || stop_signal != 0) return kExitInternal;
  return failed > 0 ? kExitFail : kExitPass;
}

// `faultbench merge`: the exit code is the one `run` gives the merged runs
// (0 all pass, 1 a verdict failed, 2 a run had bad input, 3 a run errored or
// a shard was stopped by a signal); a refused merge is 2 (bad input) or 3
// (I/O) and writes nothing.
int MergeCommand(const std::vector<std::filesystem::path>& inputs,
                 const std::filesystem::path& out) {
  const fb::MergePlan plan = fb::PlanMerge(inputs, out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw fb::IoError(out.string() + ": cannot create output folder: " + ec.message());
  LockOutputFolder(out);
  fb::WriteMerge(plan);
  const fb::SuiteSummary& summary = plan.summary;
  if (!summary.blessed) WriteReportCommand(out, {}, false, false);
  int failed = 0, errors = 0, input_errors = 0;
  for (const fb::RunResult& r : summary.runs) {
    failed += r.verdict == fb::Verdict::kFail;
    errors += r.verdict == fb::Verdict::kError;
    input_errors += r.input_error;
    if (r.verdict == fb::Verdict::kPass) continue;
    std::printf("%-16s %-24s %s\n", r.case_name.c_str(), r.controller.c_str(),
                fb::VerdictName(r.verdict).c_str());
    const size_t shown = std::min(r.reasons.size(), kCliReasons);
    for (size_t i = 0; i < shown; ++i) std::printf("    %s\n", r.reasons[i].c_str());
    if (r.reasons.size() > shown) {
      std::printf("    … %zu more in %s\n", r.reasons.size() - shown,
                  (out / "summary.json").c_str());
    }
  }
  std::printf("merge: %zu runs from %zu shards: %zu pass, %d fail, %d error%s; %s, %s\n",
              summary.runs.size(), plan.shards.size(),
              summary.runs.size() - static_cast<size_t>(failed + errors), failed, errors,
              summary.interrupted ? "; a shard was stopped by a signal" : "",
              (out / "summary.json").c_str(), (out / "junit.xml").c_str());
  if (input_errors > 0) return kExitBadInput;
  if (errors > 0 || summary.interrupted) return kExitInternal;
  return failed > 0 ? kExitFail : kExitPass;
}

int ListCommand(bool suite_only) {
  if (suite_only) {
    // The default suite's case names, one per line (for test adapters and
    // scripts; faultbench::testing::DefaultSuite reads it).
    for (const auto& f : fb::DefaultCaseFiles()) std::printf("%s\n", f.stem().c_str());
    return kExitPass;
  }
  std::printf("cases (%s):\n", fb::DefaultCasesDir().c_str());
  for (const auto& f : fb::DefaultCaseFiles()) {
    const fb::Scenario s = fb::LoadScenario(f, fb::BuiltinFaults(), fb::CellParams{}, fb::TaskParams{});
    std::printf("  %-16s %s\n", s.name.c_str(), s.description.c_str());
  }
  std::printf("controllers:\n");
  for (const std::string& c : fb::BuiltinControllerNames()) std::printf("  %s\n", c.c_str());
  std::printf("fault types:\n");
  for (const std::string& t : fb::BuiltinFaults().Types()) {
    std::printf("  %-16s %s\n", t.c_str(), fb::BuiltinFaults().Summary(t).c_str());
  }
  return kExitPass;
}

}  // namespace

int main(int argc, char** argv) {
  EnsureDeterministicLibm(argv);
  CLI::App app{"faultbench: a deterministic physics test bench for robot force controllers"};
  app.set_version_flag("--version", FAULTBENCH_VERSION);
  app.require_subcommand(1);

  fb::DemoOptions demo;
  std::filesystem::path demo_out = "out/demo";
  CLI::App* demo_cmd =
      app.add_subcommand("demo", "Hold the drill above the workbench, press the bit on it, "
                                 "write the trace");
  demo_cmd->add_option("--out", demo_out, "output folder (trace.csv)");
  demo_cmd->add_option("--duration", demo.duration_s, "simulated seconds")
      ->check(CLI::Range(0.001, 600.0));
  demo_cmd->add_option("--substeps", demo.physics_substeps, "physics steps per 1 ms tick")
      ->check(CLI::Range(1, 64));

  Selection sel;
  std::filesystem::path run_out = "out/suite";
  // Default: the data folder's golden/, found after parsing (inside the
  // error handling: a binary that cannot locate its data says so).
  std::filesystem::path golden_dir;
  int jobs = 1;
  double run_timeout_s = fb::kDefaultRunTimeout_s;
  std::string trace_mode = "failed";
  std::string plot_mode = "all";
  std::string shard_option;
  auto add_selectors = [&](CLI::App* cmd) {
    cmd->add_option("--shard", shard_option,
                    "run only shard i of n (1-based, 1 <= i <= n) of the run list, chosen by "
                    "run label; without it GTEST_SHARD_INDEX (0-based) and GTEST_TOTAL_SHARDS "
                    "are used when set; merge the shards with faultbench merge");
    cmd->add_option("--case", sel.cases, "case name or case file (repeatable; default: all shipped)");
    cmd->add_option("--controller", sel.controllers,
                    "built-in controller name, plugin .so path, or NAME=PATH.so to label a "
                    "plugin (repeatable; default: all built-in)");
    cmd->add_option("--params", sel.params_file,
                    "JSON file {\"<controller>\": {parameters}} applied before the case's "
                    "overrides");
    cmd->add_option("--golden", golden_dir, "golden folder (default: the shipped goldens)");
    cmd->add_option("--out", run_out, "output folder");
    cmd->add_option("--jobs", jobs, "runs in parallel (processes)")->check(CLI::Range(1, 256));
    cmd->add_option("--run-timeout", run_timeout_s,
                    "wall-clock limit of one run, s; a run still going is killed and recorded "
                    "as error (default 300)")
        ->check(CLI::Range(0.001, 86400.0));
    cmd->add_option("--trace", trace_mode,
                    "which runs write the full-rate trace.csv: failed (runs whose verdict is fail "
                    "or error; default), all, none; checks, goldens and plot.csv never need it");
    cmd->add_option("--plot", plot_mode,
                    "which runs write plot.csv, the compact envelopes the report draws a run "
                    "from: all (default), failed (runs whose verdict is fail or error: a large "
                    "sweep), none; the report lists the checks of every run either way");
  };
  CLI::App* run_cmd = app.add_subcommand(
      "run", "Run cases x controllers (default: the whole default suite), check them against "
             "ISO/TS 15066, the controllers' promises and the golden traces");
  add_selectors(run_cmd);
  CLI::App* bless_cmd = app.add_subcommand(
      "bless", "Run the selection and write its golden traces (prints what changed per run)");
  add_selectors(bless_cmd);

  std::filesystem::path check_file;
  CLI::App* check_cmd =
      app.add_subcommand("check-case", "Validate a case file and print its timeline");
  check_cmd->add_option("file", check_file, "case file")->required();

  CLI::App* list_cmd = app.add_subcommand("list", "List shipped cases, controllers, fault types");
  bool list_suite = false;
  list_cmd->add_flag("--suite", list_suite,
                     "Print only the default suite's case names, one per line");

  std::filesystem::path report_out, report_baseline;
  bool report_pdf = false;
  CLI::App* report_cmd = app.add_subcommand(
      "report", "Render OUT/report.html and OUT/summary.md from a finished output folder "
                "(never re-runs); date from SOURCE_DATE_EPOCH when set");
  report_cmd->add_option("OUT", report_out, "finished output folder")->required();
  report_cmd->add_option("--baseline", report_baseline, "another output folder to compare with");
  report_cmd->add_flag("--pdf", report_pdf, "also print OUT/report.pdf with headless Chromium");
  std::vector<std::filesystem::path> merge_inputs;
  std::filesystem::path merge_out;
  CLI::App* merge_cmd = app.add_subcommand(
      "merge", "Merge the output folders of every shard of one sharded run (run --shard i/n) "
               "into one: summary.json, junit.xml, run folders and the report, as one machine "
               "would have written them; exit code as run's on the merged runs");
  merge_cmd->add_option("SHARD_OUT", merge_inputs, "the output folder of each shard")->required();
  merge_cmd->add_option("--out", merge_out, "merged output folder (not inside a shard's)")
      ->required();
  std::filesystem::path verify_out;
  CLI::App* verify_cmd = app.add_subcommand(
      "verify", "Recompute the SHA-256 manifest of an output folder; exit 1 naming each file "
                "that changed");
  verify_cmd->add_option("OUT", verify_out, "output folder with manifest.sha256")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitPass : kExitBadInput;
  }
  try {
    if (*demo_cmd) return RunDemoCommand(demo, demo_out);
    if (*run_cmd || *bless_cmd) {
      const std::optional<fb::TraceMode> trace = fb::ParseTraceMode(trace_mode);
      if (!trace) {
        throw fb::InputError("--trace '" + trace_mode +
                             "': must be failed (the default: only runs that fail or error write "
                             "trace.csv), all or none");
      }
      const std::optional<fb::TraceMode> plot = fb::ParseTraceMode(plot_mode);
      if (!plot) {
        throw fb::InputError("--plot '" + plot_mode +
                             "': must be all (the default: every run writes plot.csv), failed "
                             "(only runs that fail or error) or none");
      }
      // As GoogleTest: the status file says this program understands sharding.
      fb::WriteShardStatusFile(std::getenv("GTEST_SHARD_STATUS_FILE"));
      std::optional<fb::ShardSpec> shard;
      const char* gtest_index = std::getenv("GTEST_SHARD_INDEX");
      const char* gtest_total = std::getenv("GTEST_TOTAL_SHARDS");
      if (!shard_option.empty() || (*run_cmd ? run_cmd : bless_cmd)->count("--shard") > 0) {
        shard = fb::ParseShardOption(shard_option);
        if (gtest_index != nullptr || gtest_total != nullptr) {
          std::fprintf(stderr, "faultbench: note: --shard %s given: GTEST_SHARD_INDEX and "
                               "GTEST_TOTAL_SHARDS are ignored\n", shard_option.c_str());
        }
      } else {
        shard = fb::ShardFromGtestVariables(gtest_index, gtest_total);
      }
      if ((*run_cmd ? run_cmd : bless_cmd)->count("--golden") == 0) {
        golden_dir = fb::DataRoot() / "golden";
      } else if (golden_dir.empty()) {
        throw fb::InputError("--golden '': must name a folder");
      }
      return RunSuiteCommand(sel, run_out, jobs, golden_dir, static_cast<bool>(*bless_cmd),
                             run_timeout_s, *trace, *plot, shard);
    }
    if (*merge_cmd) return MergeCommand(merge_inputs, merge_out);
    if (*list_cmd) return ListCommand(list_suite);
    if (*report_cmd) return WriteReportCommand(report_out, report_baseline, report_pdf, true);
    if (*verify_cmd) return VerifyCommand(verify_out);
    if (*check_cmd) {
      const fb::LoadedCaseFile loaded =
          fb::LoadCaseFile(check_file, fb::BuiltinFaults(), fb::CellParams{}, fb::TaskParams{});
      if (!loaded.sweep) {
        std::printf("%s", fb::DescribeTimeline(loaded.cases.front().scenario, fb::CellParams{},
                                               fb::TaskParams{}).c_str());
        return kExitPass;
      }
      // A sweep: its parameters, the variant count and names (every variant
      // was validated as a case), then the first variant's timeline.
      const fb::SweepExpansion& sweep = *loaded.sweep;
      std::printf("sweep %s: %zu variants (", sweep.base_name.c_str(), sweep.variants.size());
      for (size_t k = 0; k < sweep.parameters.size(); ++k) {
        std::printf("%s%zu", k ? " x " : "", sweep.parameters[k].values.size());
      }
      std::printf("), each run once per controller\n");
      for (const fb::SweepParameter& p : sweep.parameters) {
        std::string values;
        for (const nlohmann::json& v : p.values) values += (values.empty() ? "" : ", ") + v.dump();
        std::printf("  %s (label %s): %s\n", p.pointer.c_str(), p.label.c_str(), values.c_str());
      }
      std::printf("variants:\n");
      for (const fb::SweepVariant& v : sweep.variants) {
        std::string values;
        for (size_t k = 0; k < v.values.size(); ++k) {
          values += (k ? ", " : "") + sweep.parameters[k].pointer + " = " + v.values[k].dump();
        }
        std::printf("  %s  (%s)\n", v.name.c_str(), values.c_str());
      }
      std::printf("timeline of the first variant:\n%s",
                  fb::DescribeTimeline(loaded.cases.front().scenario, fb::CellParams{},
                                       fb::TaskParams{}).c_str());
      return kExitPass;
    }
  } catch (const fb::InputError& e) {
    std::cerr << "faultbench: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const fb::IoError& e) {
    std::cerr << "faultbench: I/O error: " << e.what() << "\n";
    return kExitInternal;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "faultbench: I/O error: " << e.what() << "\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "faultbench: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitBadInput;
}
