// The command-line tool's exit codes and outputs, run as a separate process.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "cli_process.h"
#include "scratch_dir.h"

namespace {

using Result = faultbench::testing::CliResult;

// The log in a folder of its own, so that runs in parallel never share it.
Result RunCli(const std::string& args) {
  const faultbench::testing::ScratchDir dir("cli_log");
  return faultbench::testing::RunFaultbench(args, dir / "faultbench.log");
}

// The version in the top-level CMakeLists.txt, `project(faultbench VERSION x.y.z`.
std::string ProjectVersion() {
  std::ifstream in(std::filesystem::path(FAULTBENCH_SOURCE_DIR) / "CMakeLists.txt");
  std::stringstream text;
  text << in.rdbuf();
  const std::string cmake = text.str();
  std::smatch m;
  if (!std::regex_search(cmake, m, std::regex(R"(project\(faultbench VERSION ([0-9]+\.[0-9]+\.[0-9]+))"))) {
    return "<no project(faultbench VERSION ...) in CMakeLists.txt>";
  }
  return m[1].str();
}

TEST(Cli, DemoWritesTraceAndExitsZero) {
  const faultbench::testing::ScratchDir scratch("cli_demo");
  const auto out = scratch / "demo";
  const Result r = RunCli("demo --duration 2.5 --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out / "trace.csv"));
  EXPECT_NE(r.output.find("(fingerprint "), std::string::npos) << r.output;
  std::ifstream trace(out / "trace.csv");
  std::string header;
  std::getline(trace, header);
  EXPECT_EQ(header.rfind("t_s,phase,drill_on,q1,", 0), 0u) << header;
}

TEST(Cli, UnknownSubcommandIsUsageErrorTwo) {
  EXPECT_EQ(RunCli("frobnicate").exit_code, 2);
}

TEST(Cli, NoSubcommandIsUsageErrorTwo) { EXPECT_EQ(RunCli("").exit_code, 2); }

TEST(Cli, OutOfRangeOptionIsUsageErrorTwoAndNamesTheOption) {
  const Result r = RunCli("demo --duration -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--duration"), std::string::npos) << r.output;
}

TEST(Cli, UnwritableOutputFolderIsBadInputTwo) {
  const Result r = RunCli("demo --duration 0.01 --out /proc/faultbench_cannot_write");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/proc/faultbench_cannot_write"), std::string::npos) << r.output;
}

// A binary moved away from its data (no install prefix, no source tree
// above it, no FAULTBENCH_DATA_DIR) names what it looked for and exits 2; it
// used to abort (exit 134) because the default golden folder was resolved
// before the error handling.
TEST(Cli, ABinaryWithoutItsDataIsBadInputTwoNamingWhatItLookedFor) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("fb_cli_nodata_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "bin");
  const std::filesystem::path exe = dir / "bin" / "faultbench";
  std::filesystem::copy_file(FAULTBENCH_CLI, exe);
  const std::string log = (dir / "log").string();
  for (const std::string& args : {"run --case nominal --out " + (dir / "out").string(),
                                 "bless --case nominal --out " + (dir / "out").string()}) {
    const int status = std::system(("env -u FAULTBENCH_DATA_DIR " + exe.string() + " " + args +
                                    " > " + log + " 2>&1").c_str());
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    ASSERT_TRUE(WIFEXITED(status)) << args << ": " << text.str();
    EXPECT_EQ(WEXITSTATUS(status), 2) << args << ": " << text.str();
    EXPECT_NE(text.str().find("faultbench: error: cannot locate faultbench's data"),
              std::string::npos)
        << text.str();
    EXPECT_NE(text.str().find("FAULTBENCH_DATA_DIR"), std::string::npos) << text.str();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  std::filesystem::remove_all(dir);
}

TEST(Cli, VersionExitsZero) {
  const Result r = RunCli("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, ProjectVersion() + "\n");
}

}  // namespace
