// Sweeps (faults/README.md, "Sweeps"): expansion order, variant names and
// documents, every error message, the loader on the variants, the schema,
// and the shipped sweep files.
#include "faultbench/faults/sweep.h"

#include <fstream>

#include <gtest/gtest.h>

#include "faultbench/common/data_paths.h"
#include "test_support.h"

namespace faultbench {
namespace {

using nlohmann::json;

// A short valid case with one broken shaft.
json Base() {
  return json::parse(R"({
    "name": "bs",
    "description": "base",
    "duration_s": 40,
    "faults": [
      { "type": "broken_shaft", "trigger": { "time_s": 0 }, "params": { "length_deficit_mm": 10 } },
      { "type": "bit_slip", "trigger": { "screw_rise_mm": 12 }, "params": { "force_n": 15, "direction_deg": 0 } },
      { "type": "stripped_head", "trigger": { "screw_rise_mm": 8 }, "params": { "direction_deg": 0 } }
    ]
  })");
}

json WithSweep(const json& sweep) {
  json doc = Base();
  doc["sweep"] = sweep;
  return doc;
}

std::string ExpandError(const json& doc) {
  try {
    ExpandSweep(doc, "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string LoadError(const json& doc) {
  try {
    CasesFromDocument(doc, "s.json", BuiltinFaults(), CellParams{}, TaskParams{});
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::vector<std::string> Names(const SweepExpansion& e) {
  std::vector<std::string> names;
  for (const SweepVariant& v : e.variants) names.push_back(v.name);
  return names;
}

TEST(Sweep, GridIsRowMajorInLexicographicPointerOrder) {
  // Written in the file with the fault's pointer first: the order is the
  // pointers' byte order ("/duration_s" < "/faults/..."), not the file's.
  const json doc = json::parse(R"({"name": "bs", "description": "base", "duration_s": 40,
    "faults": [{"type": "broken_shaft", "trigger": {"time_s": 0}, "params": {"length_deficit_mm": 10}}],
    "sweep": {"/faults/0/params/length_deficit_mm": [5, 12.5, 20], "/duration_s": [30, 20]}})");
  const SweepExpansion e = ExpandSweep(doc, "s.json");
  EXPECT_EQ(e.base_name, "bs");
  ASSERT_EQ(e.parameters.size(), 2u);
  EXPECT_EQ(e.parameters[0].pointer, "/duration_s");
  EXPECT_EQ(e.parameters[0].label, "duration_s");
  EXPECT_EQ(e.parameters[0].values, (std::vector<json>{30, 20}));  // file order kept
  EXPECT_EQ(e.parameters[1].pointer, "/faults/0/params/length_deficit_mm");
  EXPECT_EQ(e.parameters[1].label, "length_deficit_mm");
  EXPECT_EQ(Names(e), (std::vector<std::string>{
                          "bs__duration_s_30__length_deficit_mm_5",
                          "bs__duration_s_30__length_deficit_mm_12p5",
                          "bs__duration_s_30__length_deficit_mm_20",
                          "bs__duration_s_20__length_deficit_mm_5",
                          "bs__duration_s_20__length_deficit_mm_12p5",
                          "bs__duration_s_20__length_deficit_mm_20",
                      }));
  // Each variant's document is the case with the values put in, its name,
  // and no sweep.
  const SweepVariant& v = e.variants[4];
  EXPECT_EQ(v.values, (std::vector<json>{20, 12.5}));
  json expected = doc;
  expected.erase("sweep");
  expected["name"] = "bs__duration_s_20__length_deficit_mm_12p5";
  expected["duration_s"] = 20;
  expected["faults"][0]["params"]["length_deficit_mm"] = 12.5;
  EXPECT_EQ(v.document, expected);
}

TEST(Sweep, ValueSpellings) {
  EXPECT_EQ(SweepValueSpelling(12, 1), "12");
  EXPECT_EQ(SweepValueSpelling(-2.5, 1), "m2p5");
  EXPECT_EQ(SweepValueSpelling(1e-5, 1), "1em05");
  EXPECT_EQ(SweepValueSpelling(1e300, 1), "1e300");
  EXPECT_EQ(SweepValueSpelling("interaction", 4), "interaction");
  EXPECT_EQ(SweepValueSpelling("not-a-name", 4), "v4");
  EXPECT_EQ(SweepValueSpelling("", 2), "v2");
  EXPECT_EQ(SweepValueSpelling(json::array({0, 1, 0}), 3), "v3");
  EXPECT_EQ(SweepValueSpelling(true, 1), "true");
}

TEST(Sweep, SharedLastTokensAreLabelledWithThePointersInitials) {
  const SweepExpansion e = ExpandSweep(
      WithSweep({{"/faults/1/params/direction_deg", {0, 90}},
                 {"/faults/2/params/direction_deg", {-90}},
                 {"/faults/1/params/force_n", {20}}}),
      "s.json");
  ASSERT_EQ(e.parameters.size(), 3u);
  EXPECT_EQ(e.parameters[0].label, "f1p_direction_deg");
  EXPECT_EQ(e.parameters[1].label, "force_n");
  EXPECT_EQ(e.parameters[2].label, "f2p_direction_deg");
  EXPECT_EQ(Names(e), (std::vector<std::string>{
                          "bs__f1p_direction_deg_0__force_n_20__f2p_direction_deg_m90",
                          "bs__f1p_direction_deg_90__force_n_20__f2p_direction_deg_m90",
                      }));
  // Labels that still agree are an error naming both parameters.
  json doc = WithSweep({{"/faults/1/params/direction_deg", {0}}, {"/faults/1/pxx/direction_deg", {1}}});
  doc["faults"][1]["pxx"] = {{"direction_deg", 1}};
  EXPECT_EQ(ExpandError(doc),
            "s.json: /sweep: /sweep/~1faults~11~1params~1direction_deg and "
            "/sweep/~1faults~11~1pxx~1direction_deg would both be labelled \"f1p_direction_deg\" "
            "in variant names; sweep them in two files");
}

TEST(Sweep, VariantsLoadAsCasesWithTheirOrigin) {
  const LoadedCaseFile f =
      CasesFromDocument(WithSweep({{"/faults/1/params/force_n", {20, 30}}}), "s.json",
                        BuiltinFaults(), CellParams{}, TaskParams{});
  ASSERT_TRUE(f.sweep.has_value());
  ASSERT_EQ(f.cases.size(), 2u);
  EXPECT_EQ(f.cases[1].scenario.name, "bs__force_n_30");
  EXPECT_EQ(f.cases[1].scenario.source, "s.json");
  EXPECT_EQ(f.cases[1].scenario.faults[1].params["force_n"], 30);
  ASSERT_TRUE(f.cases[1].origin.has_value());
  EXPECT_EQ(f.cases[1].origin->sweep_name, "bs");
  EXPECT_EQ(f.cases[1].origin->pointers, (std::vector<std::string>{"/faults/1/params/force_n"}));
  EXPECT_EQ(f.cases[1].origin->values, (std::vector<json>{30}));
  // A plain case: one case, no origin, no sweep.
  const LoadedCaseFile plain =
      CasesFromDocument(Base(), "s.json", BuiltinFaults(), CellParams{}, TaskParams{});
  ASSERT_EQ(plain.cases.size(), 1u);
  EXPECT_FALSE(plain.cases[0].origin.has_value());
  EXPECT_FALSE(plain.sweep.has_value());
  EXPECT_EQ(plain.cases[0].scenario.name, "bs");
}

TEST(Sweep, ABadVariantIsTheLoadersMessageNamingTheVariant) {
  EXPECT_EQ(LoadError(WithSweep({{"/faults/0/params/length_deficit_mm", {10, 30}}})),
            "s.json: /faults/0/params/length_deficit_mm = 30: must be in [0, 25) (mm); in sweep "
            "variant \"bs__length_deficit_mm_30\" (/faults/0/params/length_deficit_mm = 30)");
}

TEST(Sweep, TheCaseLoaderAloneRejectsASweep) {
  EXPECT_EQ(test::LoadError(WithSweep({{"/duration_s", {10}}})),
            "x.json: /sweep = {\"/duration_s\":[10]}: a sweep is expanded into its variants before "
            "a case is loaded (LoadCaseFile, faults/include/faultbench/faults/sweep.h); this "
            "reader loads one case");
}

TEST(Sweep, ErrorMessages) {
  EXPECT_EQ(ExpandError(WithSweep(json::array())),
            "s.json: /sweep = []: must be a non-empty object: JSON pointer into this case -> "
            "array of the values it takes (e.g. {\"/faults/0/params/length_deficit_mm\": [5, 10, "
            "15]})");
  EXPECT_EQ(ExpandError(WithSweep(json::object())),
            "s.json: /sweep = {}: must be a non-empty object: JSON pointer into this case -> "
            "array of the values it takes (e.g. {\"/faults/0/params/length_deficit_mm\": [5, 10, "
            "15]})");
  json no_name = WithSweep({{"/duration_s", {10}}});
  no_name["name"] = 7;
  EXPECT_EQ(ExpandError(no_name),
            "s.json: /name = 7: must be a string of [a-z0-9_]: a sweep's variants are named "
            "\"<name>__<label>_<value>...\"");
  EXPECT_EQ(ExpandError(WithSweep({{"", {1}}})),
            "s.json: /sweep/ = [1]: the key \"\" points at the whole case; a swept key must point "
            "at one value inside it (e.g. \"/faults/0/params/length_deficit_mm\")");
  EXPECT_EQ(ExpandError(WithSweep({{"duration_s", {1}}})),
            "s.json: /sweep/duration_s = [1]: the key \"duration_s\" is not a JSON pointer (RFC "
            "6901: \"/token/token...\", with ~0 for ~ and ~1 for /)");
  EXPECT_EQ(ExpandError(WithSweep({{"/name", {"a", "b"}}})),
            "s.json: /sweep/~1name = [\"a\",\"b\"]: cannot sweep /name: a variant's name is made "
            "from the case's /name and its values, and /sweep is the sweep itself");
  EXPECT_EQ(ExpandError(WithSweep({{"/sweep", {1}}})),
            "s.json: /sweep/~1sweep = [1]: cannot sweep /sweep: a variant's name is made from "
            "the case's /name and its values, and /sweep is the sweep itself");
  EXPECT_EQ(ExpandError(WithSweep({{"/faults/0/params/force_n", {1}}})),
            "s.json: /sweep/~1faults~10~1params~1force_n = [1]: the key /faults/0/params/force_n "
            "does not resolve in the case: it names no value of it (a swept key must already be "
            "in the file, with the value each variant replaces)");
  EXPECT_EQ(ExpandError(WithSweep({{"/faults/9/type", {"x"}}})),
            "s.json: /sweep/~1faults~19~1type = [\"x\"]: the key /faults/9/type does not resolve "
            "in the case: it names no value of it (a swept key must already be in the file, with "
            "the value each variant replaces)");
  EXPECT_EQ(ExpandError(WithSweep({{"/faults/0/params", {json::object()}},
                                   {"/faults/0/params/length_deficit_mm", {5}}})),
            "s.json: /sweep/~1faults~10~1params~1length_deficit_mm = [5]: the key "
            "/faults/0/params/length_deficit_mm overlaps /sweep/~1faults~10~1params: one pointer "
            "lies inside the other's value; sweep each value once");
  EXPECT_EQ(ExpandError(WithSweep({{"/duration_s", 10}})),
            "s.json: /sweep/~1duration_s = 10: must be an array of the values /duration_s takes");
  EXPECT_EQ(ExpandError(WithSweep({{"/duration_s", json::array()}})),
            "s.json: /sweep/~1duration_s = []: must list at least one value /duration_s takes");
  EXPECT_EQ(ExpandError(WithSweep({{"/duration_s", {10, 20, 10.0}}})),
            "s.json: /sweep/~1duration_s/2 = 10.0: duplicate value of /duration_s: equal to item "
            "0; each value may appear once");
  // 101 x 100 = 10,100 variants.
  json many = json::object();
  many["/duration_s"] = json::array();
  for (int i = 1; i <= 101; ++i) many["/duration_s"].push_back(i);
  many["/faults/0/params/length_deficit_mm"] = json::array();
  for (int i = 0; i < 100; ++i) many["/faults/0/params/length_deficit_mm"].push_back(i * 0.2);
  EXPECT_EQ(ExpandError(WithSweep(many)),
            "s.json: /sweep = " + JsonValueText(many) +
                ": expands into 101 x 100 variants, more than the 10000 allowed (each is run once "
                "per controller): split the sweep");
  // 100 x 100 is allowed.
  many["/duration_s"].erase(100);
  EXPECT_EQ(ExpandSweep(WithSweep(many), "s.json").variants.size(), 10000u);
  json long_name = WithSweep({{"/duration_s", {10}}, {"/faults/1/params/direction_deg", {45}}});
  long_name["name"] = "a_rather_long_case_name_of_thirty_chars";
  EXPECT_EQ(ExpandError(long_name),
            "s.json: /sweep: the variant name "
            "\"a_rather_long_case_name_of_thirty_chars__duration_s_10__direction_deg_45\" "
            "(/duration_s = 10, /faults/1/params/direction_deg = 45) has 72 characters; a case "
            "name has at most 64 (it names the run's folder and golden files): shorten the "
            "case's /name (\"a_rather_long_case_name_of_thirty_chars\") or sweep fewer parameters");
  json bad_chars = WithSweep({{"/duration_s", {10}}});
  bad_chars["name"] = "Bad";
  EXPECT_EQ(ExpandError(bad_chars),
            "s.json: /sweep: the variant name \"Bad__duration_s_10\" (/duration_s = 10) is not a "
            "case name of [a-z0-9_]: the case's /name must be one");
  // "m1" (a string) and -1 (a number) are both spelled m1.
  EXPECT_EQ(ExpandError(WithSweep({{"/description", {"m1", -1}}})),
            "s.json: /sweep: variants 1 and 2 are both named \"bs__description_m1\": two values "
            "of one parameter are spelled alike in a name (/description = -1); use values "
            "spelled apart");
}

TEST(Sweep, SchemaDescribesTheSweepKey) {
  std::ifstream in(std::string(FAULTBENCH_SOURCE_DIR) + "/faults/cases/case.schema.json");
  const json schema = json::parse(in);
  const json& sweep = schema["properties"]["sweep"];
  EXPECT_EQ(sweep["type"], "object");
  EXPECT_EQ(sweep["minProperties"], 1);
  EXPECT_EQ(sweep["additionalProperties"]["type"], "array");
  EXPECT_EQ(sweep["additionalProperties"]["minItems"], 1);
  EXPECT_EQ(sweep["additionalProperties"]["uniqueItems"], true);
  EXPECT_NE(sweep["description"].get<std::string>().find(std::to_string(kMaxSweepVariants)),
            std::string::npos);
  // What the schema forbids, the expander rejects.
  EXPECT_NE(ExpandError(WithSweep(json::object())), "no error");
  EXPECT_NE(ExpandError(WithSweep({{"/duration_s", json::array()}})), "no error");
  EXPECT_NE(ExpandError(WithSweep({{"/duration_s", {1, 1}}})), "no error");
  EXPECT_NE(ExpandError(WithSweep({{"duration_s", {1}}})), "no error");
}

TEST(Sweep, ShippedSweepsLoad) {
  const LoadedCaseFile smoke = LoadCaseFile(DataFile("faults/sweeps/smoke.json"), BuiltinFaults(),
                                            CellParams{}, TaskParams{});
  ASSERT_TRUE(smoke.sweep.has_value());
  EXPECT_EQ(smoke.cases.size(), 4u);
  const LoadedCaseFile severity = LoadCaseFile(DataFile("faults/sweeps/severity.json"),
                                               BuiltinFaults(), CellParams{}, TaskParams{});
  ASSERT_TRUE(severity.sweep.has_value());
  // About 1,000 runs with the three built-in controllers.
  EXPECT_GE(3 * severity.cases.size(), 900u);
  EXPECT_LE(3 * severity.cases.size(), 1100u);
  // The claims map's sweep: 3 push forces x 4 bandwidths x 7 engagement
  // forces (faults/README.md, "The claims map").
  const LoadedCaseFile claims = LoadCaseFile(DataFile("faults/sweeps/paper_claims.json"),
                                             BuiltinFaults(), CellParams{}, TaskParams{});
  ASSERT_TRUE(claims.sweep.has_value());
  EXPECT_EQ(claims.cases.size(), 84u);
}

}  // namespace
}  // namespace faultbench
