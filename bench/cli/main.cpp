// faultbench command-line tool: a thin main over the library.
// Exit codes: 0 all pass, 1 some verdict failed, 2 bad input or usage,
// 3 internal error.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "faultbench/demo.h"
#include "faultbench/error.h"

namespace {

constexpr int kExitPass = 0;
constexpr int kExitFail = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

int RunDemoCommand(const faultbench::DemoOptions& options, const std::filesystem::path& out) {
  const auto start = std::chrono::steady_clock::now();
  const faultbench::RunOutcome outcome = faultbench::RunDemo(options);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw faultbench::InputError(out.string() + ": cannot create output folder: " + ec.message());
  const std::string sha = outcome.trace.WriteCsv(out / "trace.csv");
  const faultbench::Trace& t = outcome.trace;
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
    case faultbench::RunOutcome::Status::kCompleted:
      return kExitPass;
    case faultbench::RunOutcome::Status::kReflexStop:
      std::printf("demo: FAIL: %s\n", outcome.message.c_str());
      return kExitFail;
    case faultbench::RunOutcome::Status::kError:
      std::printf("demo: ERROR: %s\n", outcome.message.c_str());
      return kExitInternal;
  }
  return kExitInternal;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"faultbench: a deterministic physics test bench for robot force controllers"};
  app.set_version_flag("--version", FAULTBENCH_VERSION);
  app.require_subcommand(1);

  faultbench::DemoOptions demo;
  std::filesystem::path demo_out = "out/demo";
  CLI::App* demo_cmd =
      app.add_subcommand("demo", "Hold the drill above the workbench, press the bit on it, "
                                 "write the trace");
  demo_cmd->add_option("--out", demo_out, "output folder (trace.csv)");
  demo_cmd->add_option("--duration", demo.duration_s, "simulated seconds")
      ->check(CLI::Range(0.001, 600.0));
  demo_cmd->add_option("--substeps", demo.physics_substeps, "physics steps per 1 ms tick")
      ->check(CLI::Range(1, 64));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitPass : kExitBadInput;
  }
  try {
    if (*demo_cmd) return RunDemoCommand(demo, demo_out);
  } catch (const faultbench::InputError& e) {
    std::cerr << "faultbench: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "faultbench: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitBadInput;
}
