// The suite's processes and outputs end to end, through the `faultbench`
// binary: a run that spins forever is timed out, SIGTERM / SIGINT / SIGKILL of
// the bench mid-suite, a locked output folder, a full disk, a read-only golden
// folder, duplicate labels, a plugin that prints 10 MB or exits without a
// result, and traces that do not depend on the caller's GLIBC_TUNABLES.
// No test waits a fixed time for a run to finish: each polls for the file or
// process it needs (with a generous limit that only a hang reaches).
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_process.h"
#include "scratch_dir.h"
#include "summary_validation.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using faultbench::testing::ScratchDir;

constexpr const char* kTunables = "glibc.cpu.hwcaps=-AVX2,-FMA";

nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void ExpectValidSummaries(const fs::path& out) {
  const auto v = faultbench::testing::ValidateSummaryFolder(out);
  EXPECT_EQ(v.exit_code, 0) << out << ":\n" << v.output;
}

// Polls `condition` every 20 ms until it holds or `limit_s` passes.
bool WaitFor(const std::function<bool()>& condition, double limit_s = 600.0) {
  const auto until = Clock::now() + std::chrono::duration<double>(limit_s);
  while (Clock::now() < until) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return condition();
}

// Starts `faultbench <args>` with stdout and stderr to `log`; returns its pid.
pid_t StartFaultbench(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen(log.c_str(), "w", stdout)) _exit(126);
    dup2(fileno(stdout), STDERR_FILENO);
    std::vector<char*> argv{const_cast<char*>(FAULTBENCH_CLI)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(FAULTBENCH_CLI, argv.data());
    _exit(127);
  }
  return pid;
}

int WaitExit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Pids whose parent is `parent` (from /proc/<pid>/stat).
std::vector<pid_t> ChildrenOf(pid_t parent) {
  std::vector<pid_t> children;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = ReadText(entry.path() / "stat");
    const size_t paren = stat.rfind(')');
    if (paren == std::string::npos) continue;
    std::istringstream rest(stat.substr(paren + 1));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) children.push_back(std::stoi(name));
  }
  return children;
}

// True while `pid` exists and is not a zombie.
bool Alive(pid_t pid) {
  if (kill(pid, 0) != 0) return false;
  const std::string stat = ReadText("/proc/" + std::to_string(pid) + "/stat");
  const size_t paren = stat.rfind(')');
  return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] != 'Z';
}

// The label (output folder) of a plugin given by path: its file stem.
std::string LabelOf(const char* plugin) { return fs::path(plugin).stem().string(); }

std::string Message(const nlohmann::json& summary, size_t run) {
  return summary.at("runs").at(run).value("message", std::string());
}

// The simulated time in "at simulated t = <x> s".
double SimulatedTimeIn(const std::string& message) {
  const std::string key = "at simulated t = ";
  const size_t at = message.find(key);
  if (at == std::string::npos) return -1.0;
  return std::stod(message.substr(at + key.size()));
}

// A bench running nominal x (cartesian_impedance, then the spinning plugin)
// with --jobs 1, waited for until the plugin's run is in progress: the
// first run's summary exists and the bench has a running child.
struct SpinningSuite {
  pid_t bench = -1;
  pid_t child = -1;
};

SpinningSuite StartSpinningSuite(const fs::path& dir, const fs::path& out) {
  SpinningSuite s;
  s.bench = StartFaultbench({"run", "--case", "nominal", "--controller", "cartesian_impedance",
                             "--controller", FAULTBENCH_SPIN_PLUGIN, "--jobs", "1", "--out",
                             out.string()},
                            dir / "bench.log");
  const fs::path first = out / "nominal" / "cartesian_impedance" / "summary.json";
  const fs::path spin_log = out / "nominal" / LabelOf(FAULTBENCH_SPIN_PLUGIN) / "run.log";
  EXPECT_TRUE(WaitFor([&] { return fs::exists(first) && fs::exists(spin_log); }))
      << ReadText(dir / "bench.log");
  EXPECT_TRUE(WaitFor([&] {
    const std::vector<pid_t> c = ChildrenOf(s.bench);
    if (c.size() == 1) s.child = c[0];
    return c.size() == 1;
  }));
  return s;
}

// Runs `script` under `unshare -rm` (a user and mount namespace: tmpfs and
// read-only bind mounts without privileges). Returns the exit code, or -1 if
// unshare itself is not available here.
int RunUnshared(const std::string& script, const fs::path& log) {
  if (std::system("unshare -rm true >/dev/null 2>&1") != 0) return -1;
  const std::string command = "unshare -rm sh -c '" + script + "' >" + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Process, SpinningPluginIsTimedOutAndTheOtherRunPasses) {
  const ScratchDir scratch("process_timeout");
  // A 2 s case (nominal, shortened) and its golden, so that the other run
  // ends far inside the limit even on a slow or loaded machine.
  std::ofstream(scratch / "short.json")
      << R"({"name": "short", "description": "nominal for 2 s, too short to remove the screw",
             "duration_s": 2, "faults": [],
             "task_expectations": {"screw_removed": "not_checked"}})";
  const std::string golden = (scratch / "golden").string();
  const std::string short_case = (scratch / "short.json").string();
  const auto bless = faultbench::testing::RunFaultbench(
      "bless --case " + short_case + " --controller cartesian_impedance --golden " + golden +
          " --out " + (scratch / "bless").string(),
      scratch / "bless.log");
  ASSERT_EQ(bless.exit_code, 0) << bless.output;
  const fs::path out = scratch / "out";
  const auto start = Clock::now();
  const faultbench::testing::CliResult r = faultbench::testing::RunFaultbench(
      "run --case " + short_case + " --controller " + std::string(FAULTBENCH_SPIN_PLUGIN) +
          " --controller cartesian_impedance --jobs 2 --run-timeout 20 --golden " + golden +
          " --out " + out.string(),
      scratch / "log");
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 3) << r.output;
  const nlohmann::json summary = ReadJson(out / "summary.json");
  ASSERT_EQ(summary.at("runs").size(), 2u);
  EXPECT_EQ(summary["runs"][0]["verdict"], "error");
  const std::string message = Message(summary, 0);
  EXPECT_NE(message.find("timed out after 20."), std::string::npos) << message;
  EXPECT_NE(message.find("(--run-timeout 20.000 s)"), std::string::npos) << message;
  // The plugin spins in its 101st update: 100 ticks of 1 ms were completed.
  EXPECT_NEAR(SimulatedTimeIn(message), 0.100, 1e-9) << message;
  EXPECT_EQ(summary["runs"][1]["verdict"], "pass") << summary["runs"][1];
  EXPECT_GE(wall_s, 20.0);
  ExpectValidSummaries(out);
}

TEST(Process, SigtermMidSuiteWritesTheSummariesAndLeavesNoChild) {
  const ScratchDir scratch("process_sigterm");
  const fs::path out = scratch / "out";
  const SpinningSuite s = StartSpinningSuite(scratch, out);
  ASSERT_GT(s.child, 0);
  ASSERT_TRUE(Alive(s.child));
  kill(s.bench, SIGTERM);
  EXPECT_EQ(WaitExit(s.bench), 3) << ReadText(scratch / "bench.log");
  EXPECT_FALSE(Alive(s.child));
  const nlohmann::json summary = ReadJson(out / "summary.json");
  EXPECT_TRUE(summary.at("interrupted").get<bool>());
  ASSERT_EQ(summary.at("runs").size(), 2u);
  EXPECT_EQ(summary["runs"][0]["verdict"], "pass");  // completed before the signal, kept
  EXPECT_NE(Message(summary, 1).find("interrupted while running (SIGTERM) at simulated t = "),
            std::string::npos)
      << Message(summary, 1);
  const std::string junit = ReadText(out / "junit.xml");
  EXPECT_NE(junit.find("cartesian_impedance"), std::string::npos) << junit;
  EXPECT_NE(junit.find(LabelOf(FAULTBENCH_SPIN_PLUGIN)), std::string::npos) << junit;
  EXPECT_NE(ReadText(scratch / "bench.log").find("stopped by SIGTERM"), std::string::npos);
  ExpectValidSummaries(out);
}

TEST(Process, SigintEndsTheSuiteWithinTwoSecondsWhileARunIsInProgress) {
  const ScratchDir scratch("process_sigint");
  const fs::path out = scratch / "out";
  const SpinningSuite s = StartSpinningSuite(scratch, out);
  ASSERT_GT(s.child, 0);
  const auto start = Clock::now();
  kill(s.bench, SIGINT);
  EXPECT_EQ(WaitExit(s.bench), 3);
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_LT(wall_s, 2.0);
  EXPECT_FALSE(Alive(s.child));
  const nlohmann::json summary = ReadJson(out / "summary.json");
  EXPECT_NE(Message(summary, 1).find("interrupted while running (SIGINT)"), std::string::npos)
      << Message(summary, 1);
}

TEST(Process, ChildrenDieWithABenchKilledBySigkill) {
  const ScratchDir scratch("process_sigkill");
  const SpinningSuite s = StartSpinningSuite(scratch, scratch / "out");
  ASSERT_GT(s.child, 0);
  kill(s.bench, SIGKILL);
  WaitExit(s.bench);
  EXPECT_TRUE(WaitFor([&] { return !Alive(s.child); }, 10.0)) << "orphan " << s.child;
}

TEST(Process, ASecondBenchOnALockedOutputFolderExitsTwoNamingThePid) {
  const ScratchDir scratch("process_lock");
  const fs::path out = scratch / "out";
  const SpinningSuite s = StartSpinningSuite(scratch, out);
  const faultbench::testing::CliResult second = faultbench::testing::RunFaultbench(
      "run --case nominal --controller cartesian_impedance --out " + out.string(),
      scratch / "second.log");
  EXPECT_EQ(second.exit_code, 2) << second.output;
  EXPECT_NE(second.output.find("in use by another faultbench (pid " + std::to_string(s.bench)),
            std::string::npos)
      << second.output;
  // The first bench's results are untouched by the second.
  EXPECT_TRUE(fs::exists(out / "nominal" / "cartesian_impedance" / "summary.json"));
  kill(s.bench, SIGTERM);
  EXPECT_EQ(WaitExit(s.bench), 3);
}

TEST(Process, AFullDiskIsExitThreeWithTheSystemsReason) {
  const ScratchDir scratch("process_full");
  const fs::path mnt = scratch / "mnt";
  fs::create_directories(mnt);
  // A 64 KiB tmpfs (16 pages of 4 KiB), filled before the bench starts but
  // for the one page the lock file's pid needs: the runs' files and then the
  // suite's summary.json find the disk full.
  const int rc = RunUnshared("mount -t tmpfs -o size=64k tmpfs " + mnt.string() +
                                 " && dd if=/dev/zero of=" + mnt.string() +
                                 "/fill bs=4k count=15 2>/dev/null && exec " +
                                 FAULTBENCH_CLI +
                                 " run --case nominal --controller cartesian_impedance --out " +
                                 mnt.string() + "/out",
                             scratch / "log");
  if (rc == -1) GTEST_SKIP() << "unshare -rm is not available here";
  const std::string output = ReadText(scratch / "log");
  EXPECT_EQ(rc, 3) << output;
  EXPECT_NE(output.find("No space left on device"), std::string::npos) << output;
  EXPECT_NE(output.find("faultbench: I/O error: " + mnt.string() +
                        "/out/summary.json.tmp: cannot write: No space left on device"),
            std::string::npos)
      << output;
}

TEST(Process, AReadOnlyGoldenFolderKeepsAMismatchAFail) {
  const ScratchDir scratch("process_ro_golden");
  const fs::path golden = scratch / "golden";
  fs::create_directories(golden / "nominal");
  fs::copy_file(fs::path(FAULTBENCH_SOURCE_DIR) / "golden" / "nominal" /
                    "cartesian_impedance.golden",
                golden / "nominal" / "cartesian_impedance.golden");
  std::ofstream(scratch / "params.json")
      << R"({"cartesian_impedance": {"stiffness_translational_n_per_m": 1800}})";
  const fs::path out = scratch / "out";
  const int rc = RunUnshared(
      "mount --bind " + golden.string() + " " + golden.string() + " && mount -o remount,bind,ro " +
          golden.string() + " && exec " + FAULTBENCH_CLI +
          " run --case nominal --controller cartesian_impedance --golden " + golden.string() +
          " --params " + (scratch / "params.json").string() + " --out " + out.string(),
      scratch / "log");
  if (rc == -1) GTEST_SKIP() << "unshare -rm is not available here";
  EXPECT_EQ(rc, 1) << ReadText(scratch / "log");
  const nlohmann::json summary = ReadJson(out / "summary.json");
  EXPECT_EQ(summary["runs"][0]["verdict"], "fail");
  EXPECT_FALSE(summary["runs"][0]["reasons"].empty());
  EXPECT_TRUE(fs::exists(out / "nominal" / "cartesian_impedance" / "cartesian_impedance.unapproved.golden"));
  EXPECT_FALSE(fs::exists(golden / "nominal" / "cartesian_impedance.unapproved.golden"));
}

TEST(Process, DuplicateCaseNamesAreRejectedBeforeAnythingRuns) {
  const ScratchDir scratch("process_dup_case");
  const fs::path a = scratch / "a" / "nominal.json", b = scratch / "b" / "copy.json";
  fs::create_directories(a.parent_path());
  fs::create_directories(b.parent_path());
  const fs::path nominal = fs::path(FAULTBENCH_SOURCE_DIR) / "faults" / "cases" / "nominal.json";
  fs::copy_file(nominal, a);
  fs::copy_file(nominal, b);
  const fs::path out = scratch / "out";
  const auto r = faultbench::testing::RunFaultbench(
      "run --case " + a.string() + " --case " + b.string() +
          " --controller cartesian_impedance --out " + out.string(),
      scratch / "log");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(b.string() + ": /name: \"nominal\" is also the name of " + a.string()),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out / "nominal"));
}

TEST(Process, SameNamedPluginsAreRejectedOrLabelledExplicitly) {
  const ScratchDir scratch("process_dup_plugin");
  const fs::path a = scratch / "a" / "p.so", b = scratch / "b" / "p.so";
  fs::create_directories(a.parent_path());
  fs::create_directories(b.parent_path());
  fs::copy_file(FAULTBENCH_NAN_PLUGIN, a);
  fs::copy_file(FAULTBENCH_NAN_PLUGIN, b);
  const fs::path out = scratch / "out";
  auto r = faultbench::testing::RunFaultbench("run --case nominal --controller " + a.string() +
                                                  " --controller " + b.string() + " --out " +
                                                  out.string(),
                                              scratch / "log");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--controller " + a.string() + " and --controller " + b.string() +
                          " both have the label \"p\""),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out / "nominal"));
  r = faultbench::testing::RunFaultbench("run --case nominal --controller first=" + a.string() +
                                             " --controller second=" + b.string() + " --out " +
                                             out.string(),
                                         scratch / "log2");
  EXPECT_EQ(r.exit_code, 3) << r.output;  // the NaN plugin's runs are errors
  const nlohmann::json summary = ReadJson(out / "summary.json");
  ASSERT_EQ(summary.at("runs").size(), 2u);
  EXPECT_EQ(summary["runs"][0]["controller"], "first");
  EXPECT_EQ(summary["runs"][1]["controller"], "second");
  EXPECT_TRUE(fs::exists(out / "nominal" / "first" / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "nominal" / "second" / "summary.json"));
  r = faultbench::testing::RunFaultbench(
      "run --case nominal --controller bad/label=" + a.string() + " --out " + out.string(),
      scratch / "log3");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("NAME=PATH needs a NAME of 1 to 64 characters [A-Za-z0-9_-]"),
            std::string::npos)
      << r.output;
}

TEST(Process, ALoudPluginFillsOnlyItsCappedRunLog) {
  const ScratchDir scratch("process_loud");
  const fs::path out = scratch / "out";
  const auto r = faultbench::testing::RunFaultbench(
      "run --case nominal --controller " + std::string(FAULTBENCH_LOUD_PLUGIN) + " --out " +
          out.string(),
      scratch / "log");
  EXPECT_LT(r.output.size(), 64u * 1024u) << r.output.substr(0, 2000);
  const fs::path log = out / "nominal" / LabelOf(FAULTBENCH_LOUD_PLUGIN) / "run.log";
  const std::string text = ReadText(log);
  const size_t cap = 1024 * 1024;
  EXPECT_GE(text.size(), cap);
  EXPECT_LT(text.size(), cap + 200);
  EXPECT_EQ(text.substr(0, 1024), std::string(1023, 'x') + "\n");
  EXPECT_NE(text.find("\n[truncated: run.log is capped at 1048576 bytes"), std::string::npos);
  // The run itself went on to the end (the plugin's output did not block it).
  const nlohmann::json summary = ReadJson(out / "summary.json");
  EXPECT_NE(summary["runs"][0]["status"], "error") << summary["runs"][0];
}

TEST(Process, APluginThatExitsIsAnErrorWithTheSimulatedTimeItReached) {
  const ScratchDir scratch("process_exit");
  const fs::path out = scratch / "out";
  const auto r = faultbench::testing::RunFaultbench(
      "run --case nominal --controller " + std::string(FAULTBENCH_EXIT_PLUGIN) + " --out " +
          out.string(),
      scratch / "log");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  const nlohmann::json summary = ReadJson(out / "summary.json");
  const std::string message = Message(summary, 0);
  EXPECT_NE(message.find("run exited with code 0 without a result at simulated t = "),
            std::string::npos)
      << message;
  // exit(0) in its 201st update: 200 ticks of 1 ms were completed.
  EXPECT_NEAR(SimulatedTimeIn(message), 0.200, 1e-9) << message;
}

TEST(Process, APluginKilledByASignalIsAnErrorWithTheSimulatedTimeItReached) {
  const ScratchDir scratch("process_abort");
  const fs::path out = scratch / "out";
  const auto r = faultbench::testing::RunFaultbench(
      "run --case nominal --controller " + std::string(FAULTBENCH_ABORT_PLUGIN) + " --out " +
          out.string(),
      scratch / "log");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  const nlohmann::json summary = ReadJson(out / "summary.json");
  const std::string message = Message(summary, 0);
  EXPECT_NE(message.find("run crashed: signal 6 (Aborted) at simulated t = "), std::string::npos)
      << message;
  // abort() in its 301st update: 300 ticks of 1 ms were completed.
  EXPECT_NEAR(SimulatedTimeIn(message), 0.300, 1e-9) << message;
  EXPECT_EQ(summary["runs"][0]["reasons"][0], "run error: " + message);
  ExpectValidSummaries(out);
}

TEST(Process, EarlierResultsAreRemovedAtStart) {
  const ScratchDir scratch("process_stale");
  const fs::path out = scratch / "out";
  const fs::path stale_run = out / "nominal" / "cartesian_impedance";
  fs::create_directories(stale_run);
  std::ofstream(out / "junit.xml") << "stale";
  std::ofstream(stale_run / "trace.csv") << "stale";
  std::ofstream(out / "mine.txt") << "not the bench's";
  // A bad --params makes this run a bad-input record: nothing runs, so no
  // run file may be left from before.
  std::ofstream(scratch / "params.json") << R"({"cartesian_impedance": {"no_such_parameter": 1}})";
  const auto r = faultbench::testing::RunFaultbench(
      "run --case nominal --controller cartesian_impedance --params " +
          (scratch / "params.json").string() + " --out " + out.string(),
      scratch / "log");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(stale_run / "trace.csv"));
  EXPECT_NE(ReadText(out / "junit.xml"), "stale");
  EXPECT_EQ(ReadText(out / "mine.txt"), "not the bench's");
}

TEST(Process, TracesDoNotDependOnTheCallersGlibcTunables) {
  const ScratchDir scratch("process_tunables");
  auto run = [&](const std::string& env, const std::string& name) {
    const fs::path out = scratch / name;
    const std::string command = env + " " + FAULTBENCH_CLI +
                                " run --case nominal --controller cartesian_impedance --out " +
                                out.string() + " >" + (scratch / (name + ".log")).string() +
                                " 2>&1";
    const int status = std::system(command.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << command << "\n" << ReadText(scratch / (name + ".log"));
    return ReadJson(out / "summary.json");
  };
  const nlohmann::json with = run(std::string("env GLIBC_TUNABLES=") + kTunables, "with");
  const nlohmann::json without = run("env -u GLIBC_TUNABLES", "without");
  const nlohmann::json other = run("env GLIBC_TUNABLES=glibc.malloc.check=0", "other");
  EXPECT_EQ(with["glibc_tunables"], kTunables);
  EXPECT_EQ(without["glibc_tunables"], kTunables);
  EXPECT_EQ(other["glibc_tunables"], std::string("glibc.malloc.check=0:") + kTunables);
  // Each run records what its own process ran with, in the suite summary
  // and in the run folder's summary.json.
  EXPECT_EQ(without["runs"][0]["glibc_tunables"], kTunables);
  EXPECT_EQ(ReadJson(scratch / "without" / "nominal" / "cartesian_impedance" / "summary.json")
                ["glibc_tunables"],
            kTunables);
  ASSERT_TRUE(with["runs"][0]["trace_sha256"].is_string());
  EXPECT_EQ(with["runs"][0]["trace_sha256"], without["runs"][0]["trace_sha256"]);
  EXPECT_EQ(with["runs"][0]["trace_sha256"], other["runs"][0]["trace_sha256"]);
}

}  // namespace
