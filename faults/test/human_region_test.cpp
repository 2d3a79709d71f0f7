// Every human contact needs a body region: a case with a human_push and no
// ISO/TS 15066 area for channel "human" is bad input, named.
#include <gtest/gtest.h>

#include "test_support.h"

namespace faultbench {
namespace {

using nlohmann::json;
using test::LoadError;
using test::Parse;
using test::ValidCase;

const std::string kMissingHuman =
    "x.json: /body_regions/human is missing: /faults/3 (human_push) is a human contact on channel "
    "\"human\", and every human contact must be judged against an ISO/TS 15066 body area: give "
    "\"body_regions\": {\"human\": <integer in [1, 29]>} (e.g. 22 = palm, 15 = forearm muscle)";

TEST(HumanRegion, PushWithoutBodyRegionsIsBadInput) {
  json doc = ValidCase();
  doc.erase("body_regions");
  EXPECT_EQ(LoadError(doc.dump()), kMissingHuman);
}

TEST(HumanRegion, PushWithRegionsForOtherChannelsOnlyIsBadInput) {
  json doc = ValidCase();
  doc["body_regions"] = {{"plate", 22}};
  EXPECT_EQ(LoadError(doc.dump()), kMissingHuman);
}

TEST(HumanRegion, TheMessageNamesTheFaultThatMakesTheContact) {
  json doc = ValidCase();
  doc.erase("body_regions");
  doc["faults"] = json::array({doc["faults"][3]});
  const std::string error = LoadError(doc.dump());
  EXPECT_NE(error.find("x.json: /body_regions/human is missing: /faults/0 (human_push)"),
            std::string::npos)
      << error;
}

TEST(HumanRegion, CasesWithoutHumanContactNeedNoRegion) {
  json doc = ValidCase();
  doc.erase("body_regions");
  doc["faults"].erase(3);
  EXPECT_EQ(LoadError(doc.dump()), "no error");
}

TEST(HumanRegion, AForearmRegionIsAccepted) {
  json doc = ValidCase();
  doc["body_regions"]["human"] = 15;
  const Scenario s = Parse(doc.dump());
  ASSERT_EQ(s.regions.size(), 1u);
  EXPECT_EQ(s.regions[0].area_number, 15);
}

}  // namespace
}  // namespace faultbench
