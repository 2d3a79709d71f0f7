// The body part resting on the plate (fault hand_on_plate, channel
// "hand_plate") is a human contact: it needs its body region, and a region
// for channel hand_plate needs the fault that places the body part.
#include <gtest/gtest.h>

#include "test_support.h"

namespace faultbench {
namespace {

using nlohmann::json;
using test::LoadError;
using test::Parse;

json PlateCase() {
  return json::parse(R"({
    "name": "plate_hand",
    "description": "a finger on the plate",
    "duration_s": 20,
    "faults": [
      { "type": "broken_shaft", "trigger": { "time_s": 0 }, "params": { "length_deficit_mm": 10 } },
      { "type": "hand_on_plate", "trigger": { "screw_rise_mm": 14 } }
    ],
    "body_regions": { "hand_plate": 19 }
  })");
}

TEST(HandPlateRegion, AValidCaseLoadsWithItsRegionAndDefaults) {
  const Scenario s = Parse(PlateCase().dump());
  ASSERT_EQ(s.regions.size(), 1u);
  EXPECT_EQ(s.regions[0].channel, "hand_plate");
  EXPECT_EQ(s.regions[0].area_number, 19);
  ASSERT_EQ(s.faults.size(), 2u);
  EXPECT_EQ(s.faults[1].type, "hand_on_plate");
}

TEST(HandPlateRegion, TheEndOfTheRunMustBeClearOfTheRestingBodyPart) {
  // hand_plate is a human channel: task_ends_clear_of_human is required by
  // default and names it (the task check then reads f_hand_plate).
  Scenario s = Parse(PlateCase().dump());
  EXPECT_EQ(s.task_expectations.at("ends_clear_of_human").expect, "required");
  EXPECT_EQ(s.task_expectations.at("ends_clear_of_human").source,
            "default: the case assigns human channel(s) hand_plate a body area");
  json doc = PlateCase();
  doc["faults"].push_back(json::parse(
      R"({ "type": "human_push", "trigger": { "phase": "interaction", "delay_s": 2 } })"));
  doc["body_regions"]["human"] = 22;
  s = Parse(doc.dump());
  EXPECT_EQ(s.task_expectations.at("ends_clear_of_human").source,
            "default: the case assigns human channel(s) human, hand_plate a body area");
}

TEST(HandPlateRegion, TheFaultWithoutARegionIsBadInput) {
  json doc = PlateCase();
  doc.erase("body_regions");
  EXPECT_EQ(LoadError(doc),
            "x.json: /body_regions/hand_plate is missing: /faults/1 (hand_on_plate) is a human "
            "contact on channel \"hand_plate\", and every human contact must be judged against an "
            "ISO/TS 15066 body area: give \"body_regions\": {\"hand_plate\": <integer in [1, 29]>} "
            "(e.g. 22 = palm, 15 = forearm muscle)");
}

TEST(HandPlateRegion, TheRegionWithoutTheFaultIsBadInput) {
  json doc = PlateCase();
  doc["faults"].erase(1);
  EXPECT_EQ(LoadError(doc),
            "x.json: /body_regions/hand_plate: channel \"hand_plate\" is the body part resting on "
            "the plate, which only a fault of type \"hand_on_plate\" places; add one to /faults or "
            "remove /body_regions/hand_plate");
}

TEST(HandPlateRegion, BadGeometryIsNamed) {
  json doc = PlateCase();
  doc["faults"][1]["params"] = {{"thickness_mm", 0}};
  const std::string error = LoadError(doc);
  EXPECT_NE(error.find("x.json: /faults/1/params/thickness_mm"), std::string::npos) << error;
  EXPECT_NE(error.find("(0, 60]"), std::string::npos) << error;
  doc["faults"][1]["params"] = {{"radius_mm", 61}};
  const std::string radius = LoadError(doc);
  EXPECT_NE(radius.find("x.json: /faults/1/params/radius_mm"), std::string::npos) << radius;
}

}  // namespace
}  // namespace faultbench
