// The "model" object of a case (modelling parameters as case data): every
// validation path with its message, the schemas (case and summary) agreeing
// with the loader's table, and what the keys set.
#include <cmath>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "faultbench/faults/model_params.h"
#include "faultbench/sim/work_cell.h"
#include "test_support.h"

namespace faultbench {
namespace {

using nlohmann::json;
using test::LoadError;
using test::Parse;
using test::ValidCase;

json ReadSchema(const std::string& path) {
  std::ifstream in(std::string(FAULTBENCH_SOURCE_DIR) + "/" + path);
  EXPECT_TRUE(in.good()) << path;
  return json::parse(in);
}

// ValidCase() (it has a human_push) with `model`.
json WithModel(const json& model) {
  json doc = ValidCase();
  doc["model"] = model;
  return doc;
}

// {"contact": {"plate": {"stiffness_n_per_m": v}}} for pointer
// "/contact/plate/stiffness_n_per_m".
json At(const std::string& pointer, const json& value) {
  json out = json::object();
  out[json::json_pointer(pointer)] = value;
  return out;
}

TEST(ModelParams, ACaseWithoutModelSetsNothing) {
  EXPECT_TRUE(Parse(ValidCase().dump()).model.empty());
  EXPECT_TRUE(Parse(WithModel(json::object()).dump()).model.empty());
}

TEST(ModelParams, EveryKeyTakesItsBoundsAndIsStored) {
  for (const ModelParamSpec& spec : ModelParamSpecs()) {
    const double mid = 0.5 * (spec.range.lo + spec.range.hi);
    for (double v : {spec.range.lo, spec.range.hi, spec.integer ? std::floor(mid) : mid}) {
      if (v == spec.range.lo && !spec.range.lo_closed) continue;
      if (v == spec.range.hi && !spec.range.hi_closed) continue;
      json doc = WithModel(At(spec.pointer, v));
      if (spec.requires_fault == "hand_on_plate") {
        doc["faults"].push_back({{"type", "hand_on_plate"}, {"trigger", {{"screw_rise_mm", 14}}}});
        doc["body_regions"]["hand_plate"] = 19;
      }
      const Scenario s = Parse(doc.dump());
      ASSERT_EQ(s.model.size(), 1u) << spec.pointer;
      EXPECT_EQ(s.model.at(spec.pointer), v) << spec.pointer;
    }
  }
}

TEST(ModelParams, OutOfRangeNamesFilePointerValueRangeUnitAndWhy) {
  // Exact messages of two keys, written out.
  EXPECT_EQ(LoadError(WithModel(At("/contact/plate/stiffness_n_per_m", 999))),
            "x.json: /model/contact/plate/stiffness_n_per_m = 999: must be a number in [1000, "
            "10000000] (N/m): below 1e3 N/m the 15 N engagement force would sink the bit 15 mm "
            "into the body, four times the 3.7 mm screw head: no longer a contact of solid "
            "bodies; 1e7 N/m is the Hertz stiffness of the steel bit on steel or aluminium, the "
            "stiffest part of the series, so a lumped contact cannot be stiffer");
  EXPECT_EQ(LoadError(WithModel(At("/estimator/bandwidth_per_s", 0))),
            "x.json: /model/estimator/bandwidth_per_s = 0: must be a number in [1, 1000] (1/s): "
            "below 1 1/s the estimate lags the force by more than a second, longer than the "
            "task's phases; at 1000 1/s it settles within one 1 ms control tick, the fastest a "
            "sampled estimator can follow (momentum observers on torque-sensing arms use 10-200 "
            "1/s)");
  // Every key, just outside each end and of the wrong type.
  for (const ModelParamSpec& spec : ModelParamSpecs()) {
    const std::string allowed = std::string(spec.integer ? "must be a whole number in "
                                                         : "must be a number in ") +
                                spec.range.ToString() + " (" + spec.unit + "): " + spec.why;
    const double below = spec.range.lo_closed ? spec.range.lo - 1e-9 * std::max(1.0, spec.range.lo)
                                              : spec.range.lo;
    const double above = spec.range.hi_closed ? spec.range.hi + 1e-9 * spec.range.hi : spec.range.hi;
    for (const json& bad : {json(below), json(above), json("1"), json(nullptr), json::array()}) {
      EXPECT_EQ(LoadError(WithModel(At(spec.pointer, bad))),
                "x.json: /model" + spec.pointer + " = " + JsonValueText(bad) + ": " + allowed)
          << spec.pointer;
    }
  }
}

// A count takes whole numbers only: 20.5 ticks is bad input, named with the
// range and the reason, not rounded.
TEST(ModelParams, TheReflexCountTakesWholeNumbersOnly) {
  const std::string message =
      ": must be a whole number in [1, 1000] (ticks): a count of 1 ms control ticks: at least "
      "one; above 1000 (a second without commands) no robot keeps moving";
  EXPECT_EQ(LoadError(WithModel(At("/robot/communication_reflex_ticks", 20.5))),
            "x.json: /model/robot/communication_reflex_ticks = 20.5" + message);
  EXPECT_EQ(LoadError(WithModel(At("/robot/communication_reflex_ticks", 0))),
            "x.json: /model/robot/communication_reflex_ticks = 0" + message);
  EXPECT_EQ(Parse(WithModel(At("/robot/communication_reflex_ticks", 5)).dump())
                .model.at("/robot/communication_reflex_ticks"),
            5.0);
}

TEST(ModelParams, UnknownKeysAreRejectedAtEveryLevelNamingTheAllowedOnes) {
  EXPECT_EQ(LoadError(WithModel({{"contacts", json::object()}})),
            "x.json: /model/contacts = {}: unknown key; allowed: contact, estimator, robot, task, push");
  EXPECT_EQ(LoadError(WithModel({{"contact", {{"screw", json::object()}}}})),
            "x.json: /model/contact/screw = {}: unknown key; allowed: plate, head, bench, hand, "
            "hand_plate");
  EXPECT_EQ(LoadError(WithModel({{"contact", {{"plate", {{"friction", 0.3}}}}}})),
            "x.json: /model/contact/plate/friction = 0.3: unknown key; allowed: "
            "stiffness_n_per_m, damping_n_s_per_m");
  EXPECT_EQ(LoadError(WithModel({{"estimator", {{"gain_per_s", 10}}}})),
            "x.json: /model/estimator/gain_per_s = 10: unknown key; allowed: bandwidth_per_s");
}

TEST(ModelParams, NonObjectsAreRejected) {
  EXPECT_EQ(LoadError(WithModel(1)),
            "x.json: /model = 1: must be an object (modelling parameters)");
  EXPECT_EQ(LoadError(WithModel({{"contact", {{"head", 30000}}}})),
            "x.json: /model/contact/head = 30000: must be an object (modelling parameters "
            "/contact/head)");
}

TEST(ModelParams, KeysOfABodyTheCaseDoesNotHaveAreRejected) {
  json doc = WithModel(At("/contact/hand/stiffness_n_per_m", 100000));
  doc["faults"].erase(3);  // the human_push
  doc.erase("body_regions");
  EXPECT_EQ(LoadError(doc),
            "x.json: /model/contact/hand/stiffness_n_per_m = 100000: the case has no human_push "
            "fault, so there is no person pushing the drill housing for this key to act on; add "
            "one to /faults or remove the key");
  doc["model"] = At("/push/ramp_up_s", 0.5);
  EXPECT_EQ(LoadError(doc),
            "x.json: /model/push/ramp_up_s = 0.5: the case has no human_push fault, so there is "
            "no person pushing the drill housing for this key to act on; add one to /faults or "
            "remove the key");
  EXPECT_EQ(LoadError(WithModel(At("/contact/hand_plate/damping_n_s_per_m", 10))),
            "x.json: /model/contact/hand_plate/damping_n_s_per_m = 10: the case has no "
            "hand_on_plate fault, so there is no body part resting on the plate for this key to "
            "act on; add one to /faults or remove the key");
}

// The default targets of a run: the runner's world (the workbench box) and
// the default cell and task.
struct Defaults {
  WorldConfig world;
  CellParams cell;
  TaskParams task;
  Defaults() { world.boxes = {Workbench()}; }
  ModelTargets targets() { return {world, cell, task}; }
};

TEST(ModelParams, ApplySetsExactlyTheGivenFields) {
  Defaults d;
  ApplyModelParams({{"/contact/head/stiffness_n_per_m", 1e5},
                    {"/contact/bench/damping_n_s_per_m", 7.0},
                    {"/estimator/bandwidth_per_s", 12.5},
                    {"/task/engage_force_n", 20.0},
                    {"/push/stall_force_fraction", 1.0},
                    {"/contact/hand_plate/damping_n_s_per_m", 3.0}},
                   d.targets());
  const Defaults untouched;
  EXPECT_EQ(d.cell.head_contact.stiffness_n_per_m, 1e5);
  EXPECT_EQ(d.cell.head_contact.damping_n_s_per_m, untouched.cell.head_contact.damping_n_s_per_m);
  EXPECT_EQ(d.world.boxes[0].material.damping_n_s_per_m, 7.0);
  EXPECT_EQ(d.world.boxes[0].material.stiffness_n_per_m, kWorkbenchContact.stiffness_n_per_m);
  EXPECT_EQ(d.world.wrench_observer_gain_per_s, 12.5);
  EXPECT_EQ(d.task.engage_force_n, 20.0);
  EXPECT_EQ(d.cell.push_stall_force_fraction, 1.0);
  EXPECT_EQ(d.cell.plate_hand.damping_n_s_per_m, 3.0);
  EXPECT_EQ(d.cell.hand_damping_n_s_per_m, untouched.cell.hand_damping_n_s_per_m);
  EXPECT_EQ(d.cell.plate_contact.stiffness_n_per_m, untouched.cell.plate_contact.stiffness_n_per_m);
}

TEST(ModelParams, EffectiveValuesIncludeDefaultsAndNullForAbsentBodies) {
  Defaults d;
  Scenario s = Parse(WithModel(At("/estimator/bandwidth_per_s", 12.5)).dump());
  ApplyModelParams(s.model, d.targets());
  const json e = EffectiveModelJson(d.targets(), s);
  EXPECT_EQ(e["estimator"]["bandwidth_per_s"], 12.5);
  EXPECT_EQ(e["contact"]["plate"]["stiffness_n_per_m"], 3e4);
  EXPECT_EQ(e["contact"]["bench"]["damping_n_s_per_m"], 100.0);
  EXPECT_EQ(e["contact"]["hand"]["stiffness_n_per_m"], 75e3);  // the default palm
  EXPECT_EQ(e["task"]["engage_force_n"], 15.0);
  EXPECT_EQ(e["push"]["ramp_up_s"], 0.25);
  EXPECT_TRUE(e["contact"]["hand_plate"]["stiffness_n_per_m"].is_null());  // no hand_on_plate
  EXPECT_EQ(e.flatten().size(), ModelParamSpecs().size());
}

// The schema's node at a model pointer ("/contact/plate/stiffness_n_per_m").
const json& SchemaLeaf(const json& model_def, const std::string& pointer) {
  const json* node = &model_def;
  std::size_t start = 1;
  while (start <= pointer.size()) {
    const std::size_t end = std::min(pointer.find('/', start), pointer.size());
    node = &(*node)["properties"][pointer.substr(start, end - start)];
    start = end + 1;
  }
  return *node;
}

std::set<std::string> SchemaPointers(const json& node, const std::string& prefix) {
  std::set<std::string> out;
  if (!node.contains("properties")) return {prefix};
  EXPECT_EQ(node["additionalProperties"], false) << prefix;
  for (const auto& [key, child] : node["properties"].items()) {
    for (const std::string& p : SchemaPointers(child, prefix + "/" + key)) out.insert(p);
  }
  return out;
}

TEST(ModelParams, CaseSchemaAgreesInKeysBoundsAndDefaults) {
  const json schema = ReadSchema("faults/cases/case.schema.json");
  EXPECT_EQ(schema["properties"]["model"]["$ref"], "#/$defs/model");
  const json& model = schema["$defs"]["model"];
  std::set<std::string> pointers;
  for (const ModelParamSpec& spec : ModelParamSpecs()) pointers.insert(spec.pointer);
  EXPECT_EQ(SchemaPointers(model, ""), pointers);
  Defaults d;
  for (const ModelParamSpec& spec : ModelParamSpecs()) {
    const json& leaf = SchemaLeaf(model, spec.pointer);
    EXPECT_EQ(leaf["type"], spec.integer ? "integer" : "number") << spec.pointer;
    const char* lo = spec.range.lo_closed ? "minimum" : "exclusiveMinimum";
    const char* hi = spec.range.hi_closed ? "maximum" : "exclusiveMaximum";
    EXPECT_EQ(leaf.value(lo, json()).get<double>(), spec.range.lo) << spec.pointer;
    EXPECT_EQ(leaf.value(hi, json()).get<double>(), spec.range.hi) << spec.pointer;
    EXPECT_FALSE(leaf.contains(spec.range.lo_closed ? "exclusiveMinimum" : "minimum"));
    EXPECT_FALSE(leaf.contains(spec.range.hi_closed ? "exclusiveMaximum" : "maximum"));
    // The documented default is the bench's; the tissue's k and m come from
    // the case's body region, so the schema gives none.
    const bool from_region = spec.pointer == "/contact/hand/stiffness_n_per_m" ||
                             spec.pointer == "/contact/hand/effective_mass_kg" ||
                             spec.pointer == "/contact/hand_plate/stiffness_n_per_m";
    if (from_region) {
      EXPECT_FALSE(leaf.contains("default")) << spec.pointer;
    } else {
      ASSERT_TRUE(leaf.contains("default")) << spec.pointer;
      ModelTargets t = d.targets();
      EXPECT_EQ(leaf["default"].get<double>(), spec.field(t)) << spec.pointer;
    }
  }
}

TEST(ModelParams, SummarySchemaListsEveryKeyAsRequired) {
  const json schema = ReadSchema("bench/gate/summary.schema.json");
  const json& run = schema["$defs"]["run"];
  EXPECT_EQ(run["properties"]["model"]["$ref"], "#/$defs/model");
  const json& model = schema["$defs"]["model"];
  std::set<std::string> pointers;
  for (const ModelParamSpec& spec : ModelParamSpecs()) pointers.insert(spec.pointer);
  EXPECT_EQ(SchemaPointers(model, ""), pointers);
  for (const ModelParamSpec& spec : ModelParamSpecs()) {
    // Every level requires all of its keys; a body the case may lack is
    // number or null.
    const std::size_t cut = spec.pointer.rfind('/');
    const json& parent = cut == 0 ? model : SchemaLeaf(model, spec.pointer.substr(0, cut));
    const std::vector<std::string> required = parent["required"];
    EXPECT_NE(std::find(required.begin(), required.end(), spec.pointer.substr(cut + 1)),
              required.end())
        << spec.pointer;
    const json& leaf = SchemaLeaf(model, spec.pointer);
    const json expected = spec.requires_fault.empty()
                              ? json{{"type", spec.integer ? "integer" : "number"}}
                              : json{{"anyOf", {{{"type", "number"}}, {{"type", "null"}}}}};
    EXPECT_EQ(leaf, expected) << spec.pointer;
  }
}

}  // namespace
}  // namespace faultbench
