#include "faultbench/testing/gate_run.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "faultbench/common/strict_json.h"

extern char** environ;

namespace faultbench::testing {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `argv` with stdout and stderr into `log`; returns the exit code
// (128 + signal for a signal). Throws when it cannot start.
int Spawn(const std::vector<std::string>& args, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw std::runtime_error("faultbench::testing: cannot start " + args[0] + ": " +
                             std::strerror(rc));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      throw std::runtime_error("faultbench::testing: waitpid: " + std::string(std::strerror(errno)));
    }
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

fs::path Cli(const fs::path& given) {
  if (!given.empty()) return given;
  const char* env = std::getenv("FAULTBENCH_CLI");
  if (env == nullptr || *env == '\0') {
    throw std::runtime_error(
        "faultbench::testing: no faultbench program: pass GateOptions::cli, use the adapters "
        "(faultbench/testing/gtest.h, catch2.h, default_cli.h), or set FAULTBENCH_CLI");
  }
  return env;
}

std::string Number(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

}  // namespace

GateRun RunGate(const GateOptions& options) {
  if (options.case_arg.empty() || options.controller.empty() || options.out_dir.empty()) {
    throw std::runtime_error("faultbench::testing::RunGate: case_arg, controller and out_dir "
                             "are required");
  }
  const fs::path cli = Cli(options.cli);
  fs::create_directories(options.out_dir);
  std::vector<std::string> args = {cli.string(), options.bless ? "bless" : "run",
                                   "--case", options.case_arg,
                                   "--controller", options.controller,
                                   "--out", options.out_dir.string()};
  if (!options.golden_dir.empty()) {
    args.push_back("--golden");
    args.push_back(options.golden_dir.string());
  }
  args.insert(args.end(), options.extra_args.begin(), options.extra_args.end());
  const fs::path log = options.out_dir / "gate.log";
  // No earlier summary may be read as this run's.
  fs::remove(options.out_dir / "summary.json");
  GateRun result;
  result.exit_code = Spawn(args, log);
  result.output = ReadText(log);
  std::string command;
  for (const std::string& a : args) command += (command.empty() ? "" : " ") + a;
  // Every verdict (pass, fail, error: exit 0, 1, 3) and bad input (2) leave
  // a summary; a program that wrote none (e.g. a bad command line) is an
  // error of the test itself.
  const fs::path summary = options.out_dir / "summary.json";
  if (!fs::exists(summary)) {
    throw std::runtime_error("faultbench::testing: `" + command + "` exited with " +
                             std::to_string(result.exit_code) + " and wrote no " +
                             summary.string() + ":\n" + result.output);
  }
  result.summary = SuiteSummary::FromJson(ReadJsonFile(summary, "suite summary"), summary.string());
  if (result.summary.runs.size() != 1) {
    throw std::runtime_error("faultbench::testing: " + summary.string() + " has " +
                             std::to_string(result.summary.runs.size()) +
                             " runs, expected 1 (one case x one controller):\n" + result.output);
  }
  return result;
}

std::vector<std::string> DefaultSuite(const fs::path& cli_given) {
  const fs::path cli = Cli(cli_given);
  const fs::path log = fs::temp_directory_path() /
                       ("faultbench-default-suite-" + std::to_string(getpid()) + ".txt");
  const int rc = Spawn({cli.string(), "list", "--suite"}, log);
  const std::string text = ReadText(log);
  fs::remove(log);
  if (rc != 0) {
    throw std::runtime_error("faultbench::testing: `" + cli.string() + " list --suite` exited with " +
                             std::to_string(rc) + ":\n" + text);
  }
  std::vector<std::string> cases;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) cases.push_back(line);
  }
  if (cases.empty()) throw std::runtime_error("faultbench::testing: the default suite is empty");
  return cases;
}

std::string Explain(const RunResult& run) {
  std::ostringstream s;
  s << run.case_name << " x " << run.controller << ": verdict " << VerdictName(run.verdict);
  if (!run.message.empty()) s << " (" << run.message << ")";
  if (run.metrics) {
    auto metric = [](const std::optional<double>& v) { return v ? Number(*v) + " N" : std::string("-"); };
    s << "\n  impact after contact loss " << metric(run.metrics->impact_force_contact_loss_n)
      << ", after push " << metric(run.metrics->impact_force_after_push_n) << ", peak human force "
      << metric(run.metrics->peak_human_force_n);
  }
  for (const std::string& reason : run.reasons) s << "\n  reason: " << reason;
  if (run.details) {
    for (const CheckResult& c : run.details->checks) {
      if (c.passed) continue;
      s << "\n  failed check " << c.name << " (" << CheckBasisName(c.basis) << "): " << Number(c.value)
        << " " << c.unit << (c.lower_bound ? " below " : " above ") << Number(c.limit) << " "
        << c.unit;
      if (c.first_violation_s) s << " first at t = " << Number(*c.first_violation_s) << " s";
      if (!c.limit_source.empty()) s << " [" << c.limit_source << "]";
    }
  }
  return s.str();
}

std::vector<std::string> FailedChecks(const RunResult& run) {
  std::vector<std::string> out;
  if (!run.details) return out;
  for (const CheckResult& c : run.details->checks) {
    if (!c.passed) out.push_back(c.name);
  }
  return out;
}

std::vector<std::string> FailedIsoChecks(const RunResult& run) {
  std::vector<std::string> out;
  if (!run.details) return out;
  for (const CheckResult& c : run.details->checks) {
    if (!c.passed && c.name.rfind("iso_", 0) == 0) out.push_back(c.name);
  }
  return out;
}

std::optional<double> WorstImpact(const RunResult& run) {
  if (!run.metrics) return std::nullopt;
  std::optional<double> worst;
  for (const std::optional<double>& v :
       {run.metrics->impact_force_contact_loss_n, run.metrics->impact_force_after_push_n}) {
    if (v && (!worst || *v > *worst)) worst = v;
  }
  return worst;
}

std::string TestNameOf(const std::string& case_arg) {
  std::string name = fs::path(case_arg).stem().string();
  for (char& c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!ok) c = '_';
  }
  return name.empty() ? "case" : name;
}

}  // namespace faultbench::testing
