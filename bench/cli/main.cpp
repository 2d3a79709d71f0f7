// faultbench command-line tool: a thin main over the library. It is the one
// place that composes the core with the built-in controllers and faults.
// Exit codes: 0 all pass, 1 some verdict failed, 2 bad input or usage,
// 3 internal error.
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "faultbench/builtin_faults.h"
#include "faultbench/case_file.h"
#include "faultbench/controller_registry.h"
#include "faultbench/demo.h"
#include "faultbench/error.h"
#include "faultbench/suite.h"
#include "faultbench/timeline.h"

namespace fb = faultbench;

namespace {

constexpr int kExitPass = 0;
constexpr int kExitFail = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

volatile bool g_interrupted = false;
void OnSigint(int) { g_interrupted = true; }

int RunDemoCommand(const fb::DemoOptions& options, const std::filesystem::path& out) {
  const auto start = std::chrono::steady_clock::now();
  const fb::RunOutcome outcome = fb::RunDemo(options);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw fb::InputError(out.string() + ": cannot create output folder: " + ec.message());
  const std::string sha = outcome.trace.WriteCsv(out / "trace.csv");
  const fb::Trace& t = outcome.trace;
  double peak = 0.0;
  if (t.num_rows() > 0) {
    for (double v : t.Column("f_bench_peak")) peak = std::max(peak, v);
  }
  std::printf("demo: %zu ticks, %.3f s simulated in %.3f s wall (%.1fx real time)\n",
              t.num_rows(), outcome.simulated_s, wall_s, outcome.simulated_s / wall_s);
  std::printf("demo: peak bench force %.3f N, final f_ext_z %.3f N\n", peak,
              t.num_rows() ? t.at(t.num_rows() - 1, t.ColumnIndex("f_ext_z")) : 0.0);
  std::printf("demo: trace %s (sha256 %s)\n", (out / "trace.csv").c_str(), sha.c_str());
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
  if (!std::filesystem::exists(file)) {
    std::string known;
    for (const auto& f : fb::DefaultCaseFiles()) known += (known.empty() ? "" : ", ") + f.stem().string();
    throw fb::InputError("--case " + arg + ": no such case; shipped cases: " + known +
                         " (or give a path to a .json file)");
  }
  return file;
}

fb::ControllerEntry MakeEntry(const std::string& name) {
  fb::ControllerEntry entry;
  entry.name = name;
  // The hybrid controller engages with its own force loop; the impedance
  // controllers (and plugins) by the pose offset of the paper's protocol.
  entry.strategy = name == "hybrid_force_impedance" ? fb::EngageStrategy::kForceLoop
                                                    : fb::EngageStrategy::kPoseOffset;
  return entry;
}

std::string ControllerLabel(const std::string& name) {
  return name.ends_with(".so") ? std::filesystem::path(name).stem().string() : name;
}

fb::ControllerFactory Factory() {
  return [](const std::string& name, const nlohmann::json& params, const std::string& source) {
    return fb::MakeController(name, params, source);
  };
}

std::string FormatMetric(const nlohmann::json& v) {
  if (v.is_null()) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.1f", v.get<double>());
  return buffer;
}

int RunSuiteCommand(const std::vector<std::string>& case_args,
                    const std::vector<std::string>& controller_args,
                    const std::filesystem::path& out, int jobs) {
  const fb::RunSettings settings;
  // Everything is validated before the first run starts.
  std::vector<fb::Scenario> scenarios;
  std::vector<std::filesystem::path> files;
  if (case_args.empty()) {
    files = fb::DefaultCaseFiles();
  } else {
    for (const std::string& c : case_args) files.push_back(ResolveCase(c));
  }
  for (const auto& f : files) {
    scenarios.push_back(fb::LoadScenario(f, fb::BuiltinFaults(), settings.cell, settings.task));
  }
  std::vector<std::string> controllers =
      controller_args.empty() ? fb::BuiltinControllerNames() : controller_args;
  std::vector<fb::SuiteItem> items;
  for (const fb::Scenario& s : scenarios) {
    for (const std::string& c : controllers) {
      fb::SuiteItem item{s, MakeEntry(c), ControllerLabel(c)};
      nlohmann::json params = item.controller.params;
      if (auto it = s.controller_overrides.find(c); it != s.controller_overrides.end()) {
        params.merge_patch(it->second);
      }
      fb::MakeController(c, params, s.source.string() + ": /controller_overrides/" + c);
      items.push_back(std::move(item));
    }
  }
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw fb::InputError(out.string() + ": cannot create output folder: " + ec.message());

  signal(SIGINT, OnSigint);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<nlohmann::json> records =
      fb::RunSuite(items, jobs, out, Factory(), fb::BuiltinFaults(), settings, &g_interrupted);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json header = {
      {"faultbench_version", FAULTBENCH_VERSION},
      {"jobs", jobs},
      {"wall_s", wall_s},
      {"control_dt_s", 1e-3},
      {"physics_substeps", settings.physics_substeps},
      {"interrupted", static_cast<bool>(g_interrupted)},
  };
  fb::WriteSuiteSummary(out, records, header);

  int failed = 0, errors = 0;
  double simulated = 0.0;
  std::printf("%-16s %-24s %-12s %9s %9s %9s %9s %7s\n", "case", "controller", "status",
              "F_loss", "Fext_loss", "F_push", "Fext_push", "wall_s");
  for (const nlohmann::json& r : records) {
    const std::string status = r.at("status");
    failed += status == "reflex_stop";
    errors += status == "error";
    const nlohmann::json& m = r.at("metrics");
    auto metric = [&m](const char* k) { return m.is_null() ? std::string("-") : FormatMetric(m.at(k)); };
    if (r.contains("simulated_s")) simulated += r.at("simulated_s").get<double>();
    std::printf("%-16s %-24s %-12s %9s %9s %9s %9s %7s\n", r.at("case").get<std::string>().c_str(),
                r.at("controller").get<std::string>().c_str(), status.c_str(),
                metric("impact_force_contact_loss_n").c_str(),
                metric("impact_f_ext_contact_loss_n").c_str(),
                metric("impact_force_after_push_n").c_str(),
                metric("impact_f_ext_after_push_n").c_str(),
                r.contains("wall_s") ? FormatMetric(r.at("wall_s")).c_str() : "-");
    if (status != "completed") {
      std::printf("    %s\n", r.at("message").get<std::string>().c_str());
    }
  }
  std::printf("%zu runs, %.1f s simulated in %.1f s wall (%.1fx real time, --jobs %d); %s\n",
              records.size(), simulated, wall_s, simulated / wall_s, jobs,
              (out / "summary.json").c_str());
  if (errors > 0 || g_interrupted) return kExitInternal;
  return failed > 0 ? kExitFail : kExitPass;
}

int ListCommand() {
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

  std::vector<std::string> cases, controllers;
  std::filesystem::path run_out = "out/suite";
  int jobs = 1;
  CLI::App* run_cmd = app.add_subcommand(
      "run", "Run cases x controllers (default: the whole default suite) and write traces and "
             "summaries");
  run_cmd->add_option("--case", cases, "case name or case file (repeatable; default: all shipped)");
  run_cmd->add_option("--controller", controllers,
                      "built-in controller name or plugin .so path (repeatable; default: all "
                      "built-in)");
  run_cmd->add_option("--out", run_out, "output folder");
  run_cmd->add_option("--jobs", jobs, "runs in parallel (processes)")->check(CLI::Range(1, 256));

  std::filesystem::path check_file;
  CLI::App* check_cmd =
      app.add_subcommand("check-case", "Validate a case file and print its timeline");
  check_cmd->add_option("file", check_file, "case file")->required();

  CLI::App* list_cmd = app.add_subcommand("list", "List shipped cases, controllers, fault types");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitPass : kExitBadInput;
  }
  try {
    if (*demo_cmd) return RunDemoCommand(demo, demo_out);
    if (*run_cmd) return RunSuiteCommand(cases, controllers, run_out, jobs);
    if (*list_cmd) return ListCommand();
    if (*check_cmd) {
      const fb::Scenario s =
          fb::LoadScenario(check_file, fb::BuiltinFaults(), fb::CellParams{}, fb::TaskParams{});
      std::printf("%s", fb::DescribeTimeline(s, fb::CellParams{}, fb::TaskParams{}).c_str());
      return kExitPass;
    }
  } catch (const fb::InputError& e) {
    std::cerr << "faultbench: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "faultbench: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitBadInput;
}
