// faultbench::testing against the real program (the build's faultbench):
// a run that fails (the hybrid's force gain x10 trips the torque reflex,
// faults/cases/unsafe_hybrid_force_gain.json) and one that passes
// (nominal x cartesian_impedance, blessed first into a scratch golden
// folder); the GoogleTest matchers must reject the first with its reason in
// the message and accept the second. The oracle is the program's own
// summary.json, read here independently of the library.
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "faultbench/testing/gtest.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using faultbench::testing::GateOptions;
using faultbench::testing::RunGate;

nlohmann::json SummaryRun(const fs::path& out) {
  std::ifstream in(out / "summary.json");
  return nlohmann::json::parse(in).at("runs").at(0);
}

std::string MatchMessage(const ::testing::Matcher<const faultbench::RunResult&>& m,
                         const faultbench::RunResult& r, bool* matched) {
  ::testing::StringMatchResultListener listener;
  *matched = m.MatchAndExplain(r, &listener);
  return listener.str();
}

TEST(TestingAdapter, AFailingRunIsRejectedWithItsReasonsValuesAndLimits) {
  const faultbench::testing::ScratchDir scratch("testing_adapter_fail");
  GateOptions o;
  o.case_arg = std::string(FAULTBENCH_SOURCE_DIR) + "/faults/cases/unsafe_hybrid_force_gain.json";
  o.controller = "hybrid_force_impedance";
  o.golden_dir = scratch.path() / "golden";  // none: the checks alone fail it
  o.out_dir = scratch.path() / "out";
  o.cli = faultbench::testing::DefaultCli();
  const faultbench::testing::GateRun g = RunGate(o);
  const nlohmann::json oracle = SummaryRun(o.out_dir);
  EXPECT_EQ(g.exit_code, 1) << g.output;
  EXPECT_EQ(oracle.at("verdict"), "fail");
  EXPECT_EQ(g.run().verdict, faultbench::Verdict::kFail);
  ASSERT_EQ(g.run().reasons.size(), oracle.at("reasons").size());
  bool matched = true;
  const std::string why = MatchMessage(faultbench::testing::Passes(), g.run(), &matched);
  EXPECT_FALSE(matched);
  // Every reason of the summary is in the matcher's message, and the failed
  // reflex check with its value and limit.
  for (const auto& reason : oracle.at("reasons")) {
    EXPECT_NE(why.find(reason.get<std::string>()), std::string::npos) << why;
  }
  EXPECT_NE(why.find("failed check torque_reflex"), std::string::npos) << why;
  for (const auto& c : oracle.at("checks")) {
    if (c.at("passed").get<bool>()) {
      EXPECT_EQ(why.find("failed check " + c.at("name").get<std::string>() + " "), std::string::npos);
    } else {
      EXPECT_NE(why.find("failed check " + c.at("name").get<std::string>() + " "), std::string::npos)
          << why;
    }
  }
}

TEST(TestingAdapter, APassingRunIsAcceptedAndTheImpactMatcherComparesTheMetric) {
  const faultbench::testing::ScratchDir scratch("testing_adapter_pass");
  GateOptions o;
  o.case_arg = "broken_shaft";
  o.controller = "cartesian_impedance";
  o.golden_dir = scratch.path() / "golden";
  o.out_dir = scratch.path() / "bless";
  o.bless = true;
  o.cli = faultbench::testing::DefaultCli();
  ASSERT_EQ(RunGate(o).exit_code, 0);
  o.bless = false;
  o.out_dir = scratch.path() / "run";
  const faultbench::testing::GateRun g = RunGate(o);
  EXPECT_EQ(g.exit_code, 0) << g.output;
  bool matched = false;
  MatchMessage(faultbench::testing::Passes(), g.run(), &matched);
  EXPECT_TRUE(matched);
  MatchMessage(faultbench::testing::NoIsoCheckFailed(), g.run(), &matched);
  EXPECT_TRUE(matched);
  // The impact after the contact loss from the summary, independently read.
  const double impact =
      SummaryRun(o.out_dir).at("metrics").at("impact_force_contact_loss_n").get<double>();
  ASSERT_GT(impact, 0.0);
  MatchMessage(faultbench::testing::ImpactBelow(impact * 1.001), g.run(), &matched);
  EXPECT_TRUE(matched);
  MatchMessage(faultbench::testing::ImpactBelow(impact * 0.999), g.run(), &matched);
  EXPECT_FALSE(matched);
}

TEST(TestingAdapter, TheDefaultSuiteIsTheShippedList) {
  std::ifstream in(std::string(FAULTBENCH_SOURCE_DIR) + "/faults/cases/default_suite.txt");
  std::vector<std::string> expected;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') expected.push_back(line);
  }
  EXPECT_EQ(faultbench::testing::DefaultSuite(), expected);
  EXPECT_EQ(faultbench::testing::TestNameOf("faults/cases/my-case.v2.json"), "my_case_v2");
}

}  // namespace
