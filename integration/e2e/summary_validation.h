// Validates the summaries a test's `faultbench run`/`bless` wrote against
// bench/gate/summary.schema.json (bench/gate/test/validate_summary.py, which
// needs python3-jsonschema): the suite summary and every per-run summary.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace faultbench::testing {

struct ValidationResult {
  int exit_code = -1;
  std::string output;
};

/// Runs the validator on an output folder; exit code 0 when every summary
/// in it is valid.
inline ValidationResult ValidateSummaryFolder(const std::filesystem::path& out) {
  const std::filesystem::path source = FAULTBENCH_SOURCE_DIR;
  const std::filesystem::path log = out.string() + ".schema.log";
  const std::string command = "python3 " + (source / "bench/gate/test/validate_summary.py").string() +
                              " " + (source / "bench/gate/summary.schema.json").string() +
                              " --folder " + out.string() + " >" + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  ValidationResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  r.output = text.str();
  return r;
}

/// The folder after "--out " in a faultbench command line (empty if none).
inline std::filesystem::path OutFolderOf(const std::string& args) {
  const std::string key = "--out ";
  const size_t at = args.find(key);
  if (at == std::string::npos) return {};
  const size_t start = at + key.size();
  return args.substr(start, args.find(' ', start) - start);
}

}  // namespace faultbench::testing
