// The run sandbox (bench/run/include/faultbench/run/sandbox.h): first what a
// sandboxed process can and cannot do, checked in a forked child; then, end
// to end through the `faultbench` binary, hostile plugins that open a
// socket, write outside their run folder or allocate without bound, each
// ending its own run with the cause while a stock run in the same suite goes
// on and passes against its shipped golden.
#include "faultbench/run/sandbox.h"

#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_process.h"

namespace {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("faultbench_sandbox_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Runs `body` in a forked child after EnterRunSandbox(run_folder, golden,
// false); the child's exit code is the number of the first failed check
// (0: all held). gtest macros are not used in the child.
int InSandbox(const fs::path& run_folder, const fs::path& golden, int (*body)(const fs::path&)) {
  const pid_t pid = fork();
  if (pid == 0) {
    try {
      faultbench::EnterRunSandbox(run_folder, golden, false);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "EnterRunSandbox: %s\n", e.what());
      _exit(100);
    }
    _exit(body(run_folder));
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 200 + WTERMSIG(status);
}

bool CanCreate(const fs::path& file) {
  const int fd = open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return false;
  close(fd);
  return true;
}

int Checks(const fs::path& run_folder) {
  // Writing inside the run folder works; outside it does not.
  if (!CanCreate(run_folder / "inside.txt")) return 1;
  if (CanCreate(run_folder.parent_path() / "outside.txt")) return 2;
  if (errno != EACCES) return 3;
  // No sockets of any family.
  if (socket(AF_INET, SOCK_STREAM, 0) >= 0 || errno != EACCES) return 4;
  if (socket(AF_UNIX, SOCK_STREAM, 0) >= 0 || errno != EACCES) return 5;
  // No programs, no child processes; threads work.
  char* const argv[] = {const_cast<char*>("/bin/true"), nullptr};
  if (execv("/bin/true", argv) == 0 || errno != EACCES) return 6;
  if (fork() >= 0 || errno != EACCES) return 7;
  bool ran = false;
  std::thread([&ran] { ran = true; }).join();
  if (!ran) return 8;
  // Signals to the parent are refused, to itself allowed.
  if (kill(getppid(), 0) == 0 || errno != EPERM) return 9;
  if (kill(getpid(), 0) != 0) return 10;
  // The limits cannot be raised again.
  rlimit open_files{};
  getrlimit(RLIMIT_NOFILE, &open_files);
  if (open_files.rlim_cur != 256) return 11;
  open_files.rlim_cur = open_files.rlim_max = 4096;
  if (setrlimit(RLIMIT_NOFILE, &open_files) == 0) return 12;
  // Address space: a 5 GiB allocation fails (limit 4 GiB).
  void* big = std::malloc(std::size_t{5} << 30);
  if (big != nullptr) return 13;
  return 0;
}

TEST(Sandbox, ChildWritesOnlyItsFolderHasNoNetworkNoExecNoForkAndKeepsItsLimits) {
  std::string why;
  ASSERT_GT(faultbench::LandlockAbiVersion(&why), 0)
      << "this test needs Landlock (" << why << "); the bench itself runs without it";
  const fs::path dir = Scratch("unit");
  fs::create_directories(dir / "run");
  EXPECT_EQ(InSandbox(dir / "run", dir / "no_golden", Checks), 0);
  EXPECT_TRUE(fs::exists(dir / "run" / "inside.txt"));
  EXPECT_FALSE(fs::exists(dir / "outside.txt"));
}

TEST(Sandbox, HostilePluginsEndTheirOwnRunsAndAStockRunPasses) {
  const fs::path dir = Scratch("e2e");
  const fs::path escape = dir / "escaped.txt";
  ASSERT_EQ(setenv("FB_TEST_PLUGIN_ESCAPE_FILE", escape.c_str(), 1), 0);
  const faultbench::testing::CliResult r = faultbench::testing::RunFaultbench(
      std::string("run --case nominal --jobs 2 --controller ") + FB_SOCKET_PLUGIN +
          " --controller " + FB_WRITES_OUTSIDE_PLUGIN + " --controller " + FB_ALLOCATES_PLUGIN +
          " --controller cartesian_impedance --out " + (dir / "out").string(),
      dir / "log");
  unsetenv("FB_TEST_PLUGIN_ESCAPE_FILE");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  std::ifstream in(dir / "out" / "summary.json");
  ASSERT_TRUE(in) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(in);
  ASSERT_EQ(summary.at("runs").size(), 4u);
  auto run = [&](const std::string& label) -> nlohmann::json {
    for (const auto& x : summary["runs"]) {
      if (x["controller"].get<std::string>().find(label) != std::string::npos) return x;
    }
    ADD_FAILURE() << "no run " << label;
    return nlohmann::json::object();
  };
  auto reasons = [](const nlohmann::json& x) { return x.value("reasons", nlohmann::json()).dump(); };
  const nlohmann::json socket_run = run("opens_socket");
  EXPECT_EQ(socket_run["verdict"], "error");
  EXPECT_NE(reasons(socket_run).find("socket(AF_INET): Permission denied"), std::string::npos)
      << socket_run;
  const nlohmann::json writes_run = run("writes_outside");
  EXPECT_EQ(writes_run["verdict"], "error");
  EXPECT_NE(reasons(writes_run).find("fopen for writing: Permission denied"), std::string::npos)
      << writes_run;
  EXPECT_FALSE(fs::exists(escape));
  const nlohmann::json alloc_run = run("allocates");
  EXPECT_EQ(alloc_run["verdict"], "error");
  const std::string alloc_reasons = reasons(alloc_run);
  const size_t at = alloc_reasons.find("malloc failed after ");
  ASSERT_NE(at, std::string::npos) << alloc_run;
  // Stopped by the 4 GiB address-space limit, not by the machine.
  EXPECT_LT(std::stoull(alloc_reasons.substr(at + 20)), 4096u) << alloc_reasons;
  const nlohmann::json stock = run("cartesian_impedance");
  EXPECT_EQ(stock["verdict"], "pass") << stock;
}

// On a kernel without Landlock (simulated by without_landlock: its seccomp
// filter answers the Landlock calls with ENOSYS, as such a kernel does) the
// bench still runs, says in every run's notes that writes are not confined,
// and keeps the rest of the sandbox: a socket is still refused. A write
// outside the run folder is then possible; that is what the note says.
TEST(Sandbox, WithoutLandlockRunsSayWritesAreNotConfinedAndTheRestHolds) {
  const fs::path dir = Scratch("no_landlock");
  const fs::path escape = dir / "escaped.txt";
  ASSERT_EQ(setenv("FB_TEST_PLUGIN_ESCAPE_FILE", escape.c_str(), 1), 0);
  const std::string command =
      std::string(FB_WITHOUT_LANDLOCK) + " " + FAULTBENCH_CLI +
      " run --case nominal --jobs 2 --controller " + FB_SOCKET_PLUGIN + " --controller " +
      FB_WRITES_OUTSIDE_PLUGIN + " --controller cartesian_impedance --out " +
      (dir / "out").string() + " >" + (dir / "log").string() + " 2>&1";
  const int status = std::system(command.c_str());
  unsetenv("FB_TEST_PLUGIN_ESCAPE_FILE");
  std::ifstream log_in(dir / "log");
  const std::string log((std::istreambuf_iterator<char>(log_in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 3) << log;  // the socket run is an error
  std::ifstream in(dir / "out" / "summary.json");
  ASSERT_TRUE(in) << log;
  const nlohmann::json summary = nlohmann::json::parse(in);
  ASSERT_EQ(summary.at("runs").size(), 3u);
  for (const auto& r : summary["runs"]) {
    if (r["verdict"] == "error" && !r.contains("notes")) {
      // A run that ended in the child's error still carries its details.
      ADD_FAILURE() << "no notes in " << r;
      continue;
    }
    EXPECT_NE(r.at("notes").dump().find("landlock: not available (this kernel has no Landlock); "
                                        "the run may write anywhere its user may"),
              std::string::npos)
        << r["controller"] << ": " << r["notes"];
  }
  auto run = [&](const std::string& label) -> nlohmann::json {
    for (const auto& x : summary["runs"]) {
      if (x["controller"].get<std::string>().find(label) != std::string::npos) return x;
    }
    ADD_FAILURE() << "no run " << label;
    return nlohmann::json::object();
  };
  const nlohmann::json socket_run = run("opens_socket");
  EXPECT_EQ(socket_run["verdict"], "error");
  EXPECT_NE(socket_run["reasons"].dump().find("socket(AF_INET): Permission denied"),
            std::string::npos)
      << socket_run;
  EXPECT_TRUE(fs::exists(escape)) << "without Landlock the write outside is not refused; if it "
                                     "is, the note above is wrong";
  EXPECT_EQ(run("cartesian_impedance")["verdict"], "pass");
}

}  // namespace
