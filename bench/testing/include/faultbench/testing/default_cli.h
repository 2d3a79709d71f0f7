// The faultbench program a test runs by default. Include only in code that
// links faultbench::testing: the target defines FAULTBENCH_TESTING_CLI for
// it (the faultbench program of the same build, or of the installed package:
// $<TARGET_FILE:faultbench::cli>). The library's own sources never see it.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "faultbench/testing/gate_run.h"

#ifndef FAULTBENCH_TESTING_CLI
#error "FAULTBENCH_TESTING_CLI is not defined: link the CMake target faultbench::testing"
#endif

namespace faultbench::testing {

/// $FAULTBENCH_CLI if set, else the program faultbench::testing names.
inline std::filesystem::path DefaultCli() {
  const char* env = std::getenv("FAULTBENCH_CLI");
  return env != nullptr && *env != '\0' ? std::filesystem::path(env)
                                        : std::filesystem::path(FAULTBENCH_TESTING_CLI);
}

/// The default suite's case names (`faultbench list --suite`).
inline std::vector<std::string> DefaultSuite() { return DefaultSuite(DefaultCli()); }

}  // namespace faultbench::testing
