// The command-line tool's exit codes and outputs, run as a separate process.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "cli_process.h"

namespace {

using Result = faultbench::testing::CliResult;

// One log per test, so that tests running in parallel do not share it.
Result RunCli(const std::string& args) {
  const auto log = std::filesystem::temp_directory_path() /
                   ("faultbench_cli_" +
                    std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                    ".log");
  return faultbench::testing::RunFaultbench(args, log);
}

TEST(Cli, DemoWritesTraceAndExitsZero) {
  const auto out = std::filesystem::temp_directory_path() / "faultbench_cli_demo";
  std::filesystem::remove_all(out);
  const Result r = RunCli("demo --duration 2.5 --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out / "trace.csv"));
  EXPECT_NE(r.output.find("sha256"), std::string::npos) << r.output;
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

TEST(Cli, VersionExitsZero) {
  const Result r = RunCli("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("0."), std::string::npos) << r.output;
}

}  // namespace
