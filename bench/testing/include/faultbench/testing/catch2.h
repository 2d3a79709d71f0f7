// Catch2 (v2, Debian's catch2 package) adapter of faultbench::testing: a
// generator over cases and matchers whose failure messages carry the
// verdict's reasons, values and limits. Header-only on top of
// faultbench::testing; link Catch2::Catch2 (or Catch2WithMain) yourself.
//
//   TEST_CASE("gate") {
//     const std::string c = GENERATE(faultbench::testing::ShippedCases());
//     CHECK_THAT(faultbench::testing::RunCase(c, MY_PLUGIN, MY_GOLDEN),
//                faultbench::testing::Passes());
//   }
#pragma once

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "faultbench/testing/default_cli.h"
#include "faultbench/testing/gate_run.h"

namespace Catch {
// A failing CHECK_THAT prints the run as a reviewer reads it.
template <>
struct StringMaker<faultbench::RunResult> {
  static std::string convert(const faultbench::RunResult& run) {
    return faultbench::testing::Explain(run);
  }
};
}  // namespace Catch

namespace faultbench::testing {

/// The default suite's cases, one generated value each.
inline Catch::Generators::GeneratorWrapper<std::string> ShippedCases() {
  return Catch::Generators::from_range(DefaultSuite());
}

/// Runs case_arg with `controller` against `golden_dir`, into
/// $FAULTBENCH_TEST_OUT_DIR (default faultbench-test-out) / <case> or
/// `out_name` when given.
inline RunResult RunCase(const std::string& case_arg, const std::string& controller,
                         const std::filesystem::path& golden_dir,
                         const std::vector<std::string>& extra_args = {},
                         const std::string& out_name = {}) {
  const char* root = std::getenv("FAULTBENCH_TEST_OUT_DIR");
  GateOptions options;
  options.case_arg = case_arg;
  options.controller = controller;
  options.golden_dir = golden_dir;
  options.out_dir = std::filesystem::path(root != nullptr && *root != '\0' ? root
                                                                            : "faultbench-test-out") /
                    (out_name.empty() ? TestNameOf(case_arg) : out_name);
  options.extra_args = extra_args;
  options.cli = DefaultCli();
  return RunGate(options).run();
}

/// The run's verdict is pass.
class PassesMatcher : public Catch::MatcherBase<RunResult> {
 public:
  bool match(const RunResult& run) const override { return run.verdict == Verdict::kPass; }
  std::string describe() const override { return "passes the faultbench gate"; }
};
inline PassesMatcher Passes() { return {}; }

/// No ISO/TS 15066 check (iso_*) failed.
class NoIsoCheckFailedMatcher : public Catch::MatcherBase<RunResult> {
 public:
  bool match(const RunResult& run) const override {
    return run.details.has_value() && FailedIsoChecks(run).empty();
  }
  std::string describe() const override { return "fails no ISO/TS 15066 check"; }
};
inline NoIsoCheckFailedMatcher NoIsoCheckFailed() { return {}; }

/// Every impact peak is below limit_n newtons (a run without impacts matches).
class ImpactBelowMatcher : public Catch::MatcherBase<RunResult> {
 public:
  explicit ImpactBelowMatcher(double limit_n) : limit_n_(limit_n) {}
  bool match(const RunResult& run) const override {
    const std::optional<double> worst = WorstImpact(run);
    return run.metrics.has_value() && (!worst || *worst < limit_n_);
  }
  std::string describe() const override {
    std::ostringstream s;
    s << "has every impact peak below " << limit_n_ << " N";
    return s.str();
  }

 private:
  double limit_n_;
};
inline ImpactBelowMatcher ImpactBelow(double limit_n) { return ImpactBelowMatcher(limit_n); }

}  // namespace faultbench::testing
