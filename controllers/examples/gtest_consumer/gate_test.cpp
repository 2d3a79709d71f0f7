// The controller of ../cpp_plugin gated from GoogleTest over the shipped
// default suite: no ISO/TS 15066 check may fail and every impact must stay
// below this repository's own design goal; every case passes against the
// repository's goldens, except falling_tool_on_hand, in which a controller
// that holds its pose after the contact loss leaves the bit resting on the
// finger (the shipped case file explains it): there exactly that check fails.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "faultbench/testing/gtest.h"

namespace {

using faultbench::testing::ImpactBelow;
using faultbench::testing::NoIsoCheckFailed;
using faultbench::testing::Passes;

class Gate : public faultbench::testing::GateTest {};

TEST_P(Gate, PassesOrFailsOnlyAsExpected) {
  const faultbench::RunResult run = RunCase(MY_PLUGIN, MY_GOLDEN);
  EXPECT_THAT(run, NoIsoCheckFailed());
  EXPECT_THAT(run, ImpactBelow(200.0));
  if (GetParam() == "falling_tool_on_hand") {
    EXPECT_THAT(faultbench::testing::FailedChecks(run),
                ::testing::ElementsAre("task_ends_clear_of_human"))
        << faultbench::testing::Explain(run);
  } else {
    EXPECT_THAT(run, Passes());
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, Gate, ::testing::ValuesIn(faultbench::testing::DefaultSuite()),
                         faultbench::testing::CaseTestName());

}  // namespace
