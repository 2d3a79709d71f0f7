// Runs the `faultbench` binary (FAULTBENCH_CLI) as a separate process for the
// CLI and gate tests: exit code and combined output.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace faultbench::testing {

struct CliResult {
  int exit_code = -1;
  std::string output;
};

/// Runs `faultbench <args>` with stdout and stderr to `log`.
inline CliResult RunFaultbench(const std::string& args, const std::filesystem::path& log) {
  const std::string command =
      std::string(FAULTBENCH_CLI) + " " + args + " >" + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  r.output = text.str();
  return r;
}

}  // namespace faultbench::testing
