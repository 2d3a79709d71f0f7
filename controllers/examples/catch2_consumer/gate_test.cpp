// The controller of ../cpp_plugin gated from Catch2 over the shipped default
// suite: no ISO/TS 15066 check may fail and every impact must stay below
// this repository's own design goal; every case passes against the
// repository's goldens, except falling_tool_on_hand, in which a controller
// that holds its pose after the contact loss leaves the bit resting on the
// finger (the shipped case file explains it): there exactly that check fails.
#define CATCH_CONFIG_MAIN
#include "faultbench/testing/catch2.h"

using faultbench::testing::ImpactBelow;
using faultbench::testing::NoIsoCheckFailed;
using faultbench::testing::Passes;

TEST_CASE("the controller passes the faultbench gate on the default suite") {
  const std::string c = GENERATE(faultbench::testing::ShippedCases());
  INFO("case " << c);
  const faultbench::RunResult run = faultbench::testing::RunCase(c, MY_PLUGIN, MY_GOLDEN);
  CHECK_THAT(run, NoIsoCheckFailed());
  CHECK_THAT(run, ImpactBelow(200.0));
  if (c == "falling_tool_on_hand") {
    CHECK(faultbench::testing::FailedChecks(run) ==
          std::vector<std::string>{"task_ends_clear_of_human"});
  } else {
    CHECK_THAT(run, Passes());
  }
}
