// GoogleTest (and GoogleMock) adapter of faultbench::testing: a
// parameterised fixture over cases and matchers whose failure messages carry
// the verdict's reasons, values and limits. Header-only on top of
// faultbench::testing; link GTest::gmock (or GTest::gmock_main) yourself.
//
//   class Gate : public faultbench::testing::GateTest {};
//   TEST_P(Gate, Passes) {
//     EXPECT_THAT(RunCase(MY_PLUGIN, MY_GOLDEN), faultbench::testing::Passes());
//   }
//   INSTANTIATE_TEST_SUITE_P(Shipped, Gate,
//       ::testing::ValuesIn(faultbench::testing::DefaultSuite()),
//       faultbench::testing::CaseTestName());
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "faultbench/testing/default_cli.h"
#include "faultbench/testing/gate_run.h"

namespace faultbench::testing {

/// The run's verdict is pass (golden comparison and every check).
MATCHER(Passes, "passes the faultbench gate") {
  *result_listener << Explain(arg);
  return arg.verdict == ::faultbench::Verdict::kPass;
}

/// No ISO/TS 15066 check (iso_*) failed, whatever the golden says.
MATCHER(NoIsoCheckFailed, "fails no ISO/TS 15066 check") {
  *result_listener << Explain(arg);
  return arg.details.has_value() && ::faultbench::testing::FailedIsoChecks(arg).empty();
}

/// Every impact peak (after a contact loss, after a push) is below limit_n
/// newtons; a run without impacts matches.
MATCHER_P(ImpactBelow, limit_n,
          std::string(negation ? "has an impact peak at or above " : "has every impact peak below ") +
              ::testing::PrintToString(limit_n) + " N") {
  const std::optional<double> worst = ::faultbench::testing::WorstImpact(arg);
  *result_listener << "worst impact " << (worst ? ::testing::PrintToString(*worst) + " N" : "none")
                   << "; " << Explain(arg);
  return arg.metrics.has_value() && (!worst || *worst < limit_n);
}

/// Fixture parameterised by a case (name or file). RunCase writes each run
/// to $FAULTBENCH_TEST_OUT_DIR (default: faultbench-test-out in the working
/// directory) / <suite>.<test> so that runs under `ctest -j` never share a
/// folder and CI can keep them as artifacts.
class GateTest : public ::testing::TestWithParam<std::string> {
 protected:
  RunResult RunCase(const std::string& controller, const std::filesystem::path& golden_dir,
                    const std::vector<std::string>& extra_args = {}) {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const char* root = std::getenv("FAULTBENCH_TEST_OUT_DIR");
    std::string folder = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : folder) {
      if (c == '/') c = '.';
    }
    GateOptions options;
    options.case_arg = GetParam();
    options.controller = controller;
    options.golden_dir = golden_dir;
    options.out_dir = std::filesystem::path(root != nullptr && *root != '\0' ? root
                                                                              : "faultbench-test-out") /
                      folder;
    options.extra_args = extra_args;
    options.cli = DefaultCli();
    last_ = RunGate(options);
    return last_.run();
  }
  /// The last RunCase's program output and summary.
  const GateRun& last() const { return last_; }

 private:
  GateRun last_;
};

/// Test names from case arguments (INSTANTIATE_TEST_SUITE_P's last argument).
struct CaseTestName {
  std::string operator()(const ::testing::TestParamInfo<std::string>& info) const {
    return TestNameOf(info.param);
  }
};

}  // namespace faultbench::testing
