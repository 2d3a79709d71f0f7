// The typed run results: their JSON keys, ToJson/FromJson round trips, the
// strict reader's messages, and bench/gate/summary.schema.json accepting
// what ToJson writes and rejecting broken documents.
#include "faultbench/gate/run_result.h"

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "faultbench/common/error.h"

namespace faultbench {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

RunMetrics Metrics() {
  RunMetrics m;
  m.impact_force_contact_loss_n = 12.5;
  m.impact_f_ext_contact_loss_n = 0.0;
  m.peak_f_ext_n = 15.25;
  m.max_e_total_j = 0.125;
  m.controller_work_j = -0.375;
  m.min_tank_energy_j = 0.5;
  m.max_tank_energy_j = 3.0;
  m.contact_loss_time_s = 9.5;
  m.screw_rise_m = 0.0245;
  m.screw_free = true;
  return m;
}

// A judged run with every optional part set.
RunResult Judged() {
  RunResult r;
  r.case_name = "bit_slip";
  r.controller = "energy_aware_impedance";
  r.status = RunStatus::kReflexStop;
  r.message = "joint 4 torque rate";
  r.verdict = Verdict::kFail;
  r.reasons = {"check torque_reflex failed", "golden: f_ext_z differs"};
  r.wall_s = 1.5;
  r.trace_sha256 = std::string(64, 'a');
  r.metrics = Metrics();
  RunDetails& d = r.details.emplace();
  d.violation = LimitViolation{LimitViolation::Kind::kTorqueRate, 9.75, 3, 1200.0, 1000.0};
  d.duration_s = 9.75;
  d.simulated_s = 9.75;
  d.trace_file = "trace.csv";
  d.events.engage_start_s = 0.5;
  d.events.contact_loss_s = 9.5;
  d.fault_fired_at_s = {9.25, std::nullopt};
  d.faults = {{"bit_slip", "/faults/0", "slip"}, {"human_push", "/faults/1", ""}};
  {
    // The slip fired; the push never did. Then the task's contact loss.
    EventRecord slip;
    slip.kind = "fault";
    slip.name = "bit_slip";
    slip.label = "slip";
    slip.fault_index = 0;
    slip.time_s = 9.25;
    slip.until_s = 9.5;
    slip.impact_force_n = 16.5;
    slip.impact_f_ext_n = 15.0;
    EventRecord loss;
    loss.kind = "task";
    loss.name = "contact_loss";
    loss.time_s = 9.5;
    loss.impact_force_n = 4.25;
    loss.impact_f_ext_n = 3.5;
    loss.peak_human_force_n = 0.0;
    d.event_metrics = {slip, loss};
  }
  CheckResult check;
  check.name = "torque_reflex";
  check.passed = false;
  check.value = std::numeric_limits<double>::infinity();  // written as null
  check.limit = 1000.0;
  check.unit = "N·m/s";
  check.limit_source = "Franka";
  check.first_violation_s = 9.75;
  check.detail = "rate";
  d.checks = {check};
  d.notes = {"energy_total not checked"};
  GoldenOutcome& g = d.golden.emplace();
  g.file = "golden/bit_slip/energy_aware_impedance.golden";
  g.comparison.pass = false;
  g.comparison.failures = {"f_ext_z differs", "golden made with ..."};
  g.comparison.provenance = "golden made with ...";
  g.unapproved = "golden/bit_slip/energy_aware_impedance.unapproved.golden";
  d.expected_failures = {"iso_transient_force_human"};
  d.glibc_tunables = "glibc.cpu.hwcaps=-AVX2,-FMA";
  // The effective modelling parameters of a case without a human contact
  // (faults/README.md, "model").
  d.model = json::parse(R"({
    "contact": {
      "plate": {"stiffness_n_per_m": 30000.0, "damping_n_s_per_m": 100.0},
      "head": {"stiffness_n_per_m": 100000.0, "damping_n_s_per_m": 100.0},
      "bench": {"stiffness_n_per_m": 30000.0, "damping_n_s_per_m": 100.0},
      "hand": {"stiffness_n_per_m": null, "damping_n_s_per_m": null, "effective_mass_kg": null},
      "hand_plate": {"stiffness_n_per_m": null, "damping_n_s_per_m": null}},
    "estimator": {"bandwidth_per_s": 12.5},
    "robot": {"communication_reflex_ticks": 20},
    "task": {"engage_force_n": 15.0, "engage_speed_m_per_s": 0.003,
             "engage_force_rate_n_per_s": 5.0, "force_feedback_gain_m_per_n_s": 0.0005},
    "push": {"ramp_up_s": null, "stall_force_fraction": null}})");
  // The effective screw and plate (faults/README.md, "The cell object").
  d.cell = json::parse(R"({"screw": {"size": "M4", "length_mm": 20.0, "pitch_mm": 0.7,
    "head_diameter_mm": 8.0, "head_height_mm": 3.1, "recess": "PH2"}, "plate_thickness_mm": 30.0})");
  return r;
}

RunResult Blessed() {
  RunResult r = Judged();
  r.status = RunStatus::kCompleted;
  r.message = "";
  r.verdict = Verdict::kPass;
  r.reasons.clear();
  r.details->violation.reset();
  r.details->golden = GoldenOutcome{"golden/x.golden", true, {}, std::nullopt};
  r.details->bless = "new golden";
  return r;
}

SuiteSummary Suite() {
  SuiteSummary s;
  s.faultbench_version = "0.1.0";
  s.git_commit = "abc";
  s.bullet_version = "3.24";
  s.compiler = "GNU 12.2.0";
  s.iso_table = "bench/data/iso_ts_15066.json";
  s.iso_edition_note = "secondary sources";
  s.golden_dir = "golden";
  s.jobs = 2;
  s.wall_s = 3.5;
  s.control_dt_s = 1e-3;
  s.physics_substeps = 2;
  s.runs = {Judged(), Blessed(),
            RunResult::Error("nominal", "plugin", "run crashed: signal 11", "run error: ", false),
            RunResult::Error("typo", "cartesian_impedance", "typo.json: /durations: unknown key",
                             "bad input: ", true)};
  return s;
}

ShardSettings Settings() {
  ShardSettings s;
  s.rule = "round-robin";
  s.total_runs = 9;
  s.run_list_sha256 = std::string(64, 'b');
  s.trace_mode = "failed";
  s.plot_mode = "failed";
  s.run_timeout_s = 300.0;
  s.build_id = "4581d53d";
  return s;
}

// Suite() as shard 2 of 3: its 4 runs at positions 1, 4, 6, 8 of 9.
SuiteSummary Sharded() {
  SuiteSummary s = Suite();
  ShardRecord& r = s.shard.emplace();
  r.index = 2;
  r.count = 3;
  r.source = "--shard";
  r.settings = Settings();
  r.positions = {1, 4, 6, 8};
  return s;
}

SuiteSummary Merged() {
  SuiteSummary s = Suite();
  MergeRecord& m = s.merged.emplace();
  m.count = 2;
  m.settings = Settings();
  m.shards = {{1, "out/s1", "--shard", 2, 3.5, 3},
              {2, "out/s2", "GTEST_SHARD_INDEX/GTEST_TOTAL_SHARDS", 1, 2.25, 1}};
  return s;
}

std::vector<std::string> Keys(const json& object) {
  std::vector<std::string> keys;
  for (auto it = object.begin(); it != object.end(); ++it) keys.push_back(it.key());
  return keys;
}

TEST(RunResult, JudgedRunHasTheSummaryKeys) {
  // The keys of a per-run summary.json as the bench wrote them before the
  // typed records (sorted, as nlohmann writes them).
  EXPECT_EQ(Keys(Judged().ToJson()),
            (std::vector<std::string>{"case", "cell", "checks", "controller", "duration_s", "event_metrics", "events",
                                      "expected_failures", "faults", "glibc_tunables", "golden",
                                      "message", "metrics", "model", "notes", "plot",
                                      "plot_mode", "plot_not_written", "reasons",
                                      "simulated_s",
                                      "status", "trace", "trace_mode", "trace_not_written",
                                      "trace_sha256", "verdict", "violation", "wall_s"}));
  const json j = Judged().ToJson();
  EXPECT_EQ(j.at("glibc_tunables"), "glibc.cpu.hwcaps=-AVX2,-FMA");
  EXPECT_EQ(j.at("status"), "reflex_stop");
  EXPECT_EQ(j.at("verdict"), "fail");
  EXPECT_EQ(j.at("violation"), (json{{"kind", "torque_rate"}, {"time_s", 9.75}, {"joint", 4},
                                     {"value", 1200.0}, {"limit", 1000.0}}));
  EXPECT_EQ(j.at("faults"),
            (json::array({{{"type", "bit_slip"}, {"pointer", "/faults/0"}, {"label", "slip"}, {"fired", true},
                           {"fired_at_s", 9.25}},
                          {{"type", "human_push"}, {"pointer", "/faults/1"}, {"label", nullptr},
                           {"fired", false}, {"fired_at_s", nullptr}}})));
  EXPECT_EQ(j.at("event_metrics"),
            (json::array({{{"kind", "fault"}, {"name", "bit_slip"}, {"label", "slip"}, {"fault_index", 0},
                           {"time_s", 9.25}, {"until_s", 9.5}, {"impact_force_n", 16.5},
                           {"impact_f_ext_n", 15.0}, {"peak_human_force_n", nullptr}},
                          {{"kind", "task"}, {"name", "contact_loss"}, {"label", nullptr},
                           {"fault_index", nullptr}, {"time_s", 9.5}, {"until_s", nullptr},
                           {"impact_force_n", 4.25}, {"impact_f_ext_n", 3.5},
                           {"peak_human_force_n", 0.0}}})));
  EXPECT_TRUE(j.at("checks")[0].at("value").is_null());
  EXPECT_EQ(j.at("golden").at("unapproved"),
            "golden/bit_slip/energy_aware_impedance.unapproved.golden");
  EXPECT_EQ(j.at("events").at("unscrew_start_s"), nullptr);
  EXPECT_EQ(j.at("trace"), "trace.csv");
  EXPECT_EQ(j.at("trace_mode"), "failed");
  EXPECT_TRUE(j.at("trace_not_written").is_null());
  EXPECT_EQ(j.at("plot"), "plot.csv");
  EXPECT_EQ(j.at("plot_mode"), "all");
  EXPECT_TRUE(j.at("plot_not_written").is_null());
  EXPECT_EQ(Keys(Blessed().ToJson().at("golden")), (std::vector<std::string>{"blessed", "file"}));
  EXPECT_EQ(Blessed().ToJson().at("bless"), "new golden");
}

TEST(RunResult, ErrorRecordsKeepTheirShortShape) {
  const json crash =
      RunResult::Error("nominal", "p", "run crashed: signal 11", "run error: ", false).ToJson();
  EXPECT_EQ(crash, (json{{"case", "nominal"},
                         {"controller", "p"},
                         {"status", "error"},
                         {"message", "run crashed: signal 11"},
                         {"verdict", "error"},
                         {"reasons", {"run error: run crashed: signal 11"}},
                         {"wall_s", 0.0},
                         {"trace_sha256", nullptr},
                         {"metrics", nullptr}}));
  const json bad = RunResult::Error("typo", "c", "m", "bad input: ", true).ToJson();
  EXPECT_EQ(bad.at("input_error"), true);
  EXPECT_EQ(bad.at("reasons"), json::array({"bad input: m"}));
}

TEST(RunResult, RoundTripsThroughJson) {
  for (const RunResult& r : Suite().runs) {
    const json once = r.ToJson();
    const RunResult back = RunResult::FromJson(once, "summary.json");
    EXPECT_EQ(back.ToJson(), once);
    EXPECT_EQ(back.case_name, r.case_name);
    EXPECT_EQ(back.verdict, r.verdict);
    EXPECT_EQ(back.details.has_value(), r.details.has_value());
  }
  const RunResult back = RunResult::FromJson(Judged().ToJson(), "s");
  EXPECT_EQ(back.details->violation->joint, 3);
  EXPECT_TRUE(std::isnan(back.details->checks[0].value));
  EXPECT_EQ(back.metrics->impact_force_contact_loss_n, 12.5);
  EXPECT_FALSE(back.metrics->impact_force_after_push_n.has_value());
  // The per-event records and the faults' labels survive the round trip.
  ASSERT_EQ(back.details->event_metrics.size(), 2u);
  EXPECT_EQ(back.details->event_metrics[0].label, "slip");
  EXPECT_EQ(back.details->event_metrics[0].fault_index, 0);
  EXPECT_EQ(back.details->event_metrics[0].until_s, 9.5);
  EXPECT_EQ(back.details->event_metrics[0].impact_force_n, 16.5);
  EXPECT_FALSE(back.details->event_metrics[0].peak_human_force_n.has_value());
  EXPECT_EQ(back.details->event_metrics[1].name, "contact_loss");
  EXPECT_FALSE(back.details->event_metrics[1].fault_index.has_value());
  EXPECT_EQ(back.details->event_metrics[1].peak_human_force_n, 0.0);
  ASSERT_EQ(back.details->faults.size(), 2u);
  EXPECT_EQ(back.details->faults[0].label, "slip");
  EXPECT_EQ(back.details->faults[1].label, "");
  EXPECT_EQ(back.details->faults[1].type, "human_push");
  const SuiteSummary suite = Suite();
  EXPECT_EQ(SuiteSummary::FromJson(suite.ToJson(), "summary.json").ToJson(), suite.ToJson());
}

TEST(SuiteSummary, ShardAndMergeRecordsRoundTripAndAreWrittenOnlyWhenSet) {
  EXPECT_FALSE(Suite().ToJson().contains("shard"));
  EXPECT_FALSE(Suite().ToJson().contains("merged"));
  const json sharded = Sharded().ToJson();
  EXPECT_EQ(sharded.at("shard"),
            (json{{"index", 2}, {"count", 3}, {"source", "--shard"}, {"positions", {1, 4, 6, 8}},
                  {"rule", "round-robin"}, {"total_runs", 9},
                  {"run_list_sha256", std::string(64, 'b')}, {"trace_mode", "failed"},
                  {"plot_mode", "failed"}, {"run_timeout_s", 300.0}, {"build_id", "4581d53d"}}));
  EXPECT_EQ(SuiteSummary::FromJson(sharded, "s").ToJson(), sharded);
  const SuiteSummary back = SuiteSummary::FromJson(sharded, "s");
  EXPECT_EQ(back.shard->positions, (std::vector<int>{1, 4, 6, 8}));
  EXPECT_EQ(back.shard->settings.run_list_sha256, std::string(64, 'b'));
  const json merged = Merged().ToJson();
  EXPECT_EQ(merged.at("merged").at("shards")[1],
            (json{{"index", 2}, {"folder", "out/s2"},
                  {"source", "GTEST_SHARD_INDEX/GTEST_TOTAL_SHARDS"}, {"jobs", 1},
                  {"wall_s", 2.25}, {"runs", 1}}));
  EXPECT_EQ(SuiteSummary::FromJson(merged, "s").ToJson(), merged);
}

std::string SuiteError(const json& j) {
  try {
    SuiteSummary::FromJson(j, "out/summary.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SuiteSummary, BadShardRecordsNameThePointerAndWhatIsAllowed) {
  json j = Sharded().ToJson();
  j["shard"]["index"] = 0;
  EXPECT_EQ(SuiteError(j), "out/summary.json: /shard/index: must be in 1..3 (1-based), got a number 0");
  j = Sharded().ToJson();
  j["shard"]["index"] = 4;
  EXPECT_EQ(SuiteError(j), "out/summary.json: /shard/index: must be in 1..3 (1-based), got a number 4");
  j = Sharded().ToJson();
  j["shard"]["count"] = 0;
  EXPECT_EQ(SuiteError(j), "out/summary.json: /shard/count: must be >= 1, got a number 0");
  j = Sharded().ToJson();
  j["shard"]["positions"] = {1, 4, 4, 8};
  EXPECT_EQ(SuiteError(j),
            "out/summary.json: /shard/positions/2: must be ascending and in 0..8 (/shard/total_runs "
            "- 1), got a number 4");
  j = Sharded().ToJson();
  j["shard"]["positions"] = {1, 4, 6, 9};
  EXPECT_EQ(SuiteError(j),
            "out/summary.json: /shard/positions/3: must be ascending and in 0..8 (/shard/total_runs "
            "- 1), got a number 9");
  j = Sharded().ToJson();
  j["shard"]["positions"] = {1, 4, 6};
  EXPECT_EQ(SuiteError(j),
            "out/summary.json: /shard/positions: 3 positions for 4 runs (one per entry of /runs)");
  j = Sharded().ToJson();
  j["shard"]["trace_mode"] = "some";
  EXPECT_EQ(SuiteError(j),
            "out/summary.json: /shard/trace_mode: must be \"failed\", \"all\" or \"none\", got a "
            "string \"some\"");
  j = Sharded().ToJson();
  j["shard"]["plot_mode"] = "most";
  EXPECT_EQ(SuiteError(j),
            "out/summary.json: /shard/plot_mode: must be \"failed\", \"all\" or \"none\", got a "
            "string \"most\"");
  j = Sharded().ToJson();
  j["shard"]["colour"] = "red";
  EXPECT_NE(SuiteError(j).find("out/summary.json: /shard/colour: unknown key; allowed here: "),
            std::string::npos);
  j = Sharded().ToJson();
  j["shard"].erase("build_id");
  EXPECT_EQ(SuiteError(j), "out/summary.json: /shard/build_id: missing (required)");
  j = Sharded().ToJson();
  j["shard"]["source"] = "env";
  EXPECT_EQ(SuiteError(j),
            "out/summary.json: /shard/source: must be \"--shard\" or "
            "\"GTEST_SHARD_INDEX/GTEST_TOTAL_SHARDS\", got a string \"env\"");
  j = Sharded().ToJson();
  j["shard"]["run_list_sha256"] = "abc";
  EXPECT_EQ(SuiteError(j),
            "out/summary.json: /shard/run_list_sha256: must be a SHA-256 (64 lower-case hex "
            "digits), got a string \"abc\"");
  j = Sharded().ToJson();
  j["shard"]["build_id"] = "XYZ";
  EXPECT_EQ(SuiteError(j),
            "out/summary.json: /shard/build_id: must be lower-case hex digits (or empty), got a "
            "string \"XYZ\"");
  j = Sharded().ToJson();
  j["shard"]["run_timeout_s"] = 0;
  EXPECT_EQ(SuiteError(j), "out/summary.json: /shard/run_timeout_s: must be > 0, got a number 0");
  j = Sharded().ToJson();
  j["shard"]["rule"] = "";
  EXPECT_EQ(SuiteError(j),
            "out/summary.json: /shard/rule: must name the selection rule, got a string \"\"");
  j = Merged().ToJson();
  j["merged"]["shards"][0]["jobs"] = 0;
  EXPECT_EQ(SuiteError(j), "out/summary.json: /merged/shards/0/jobs: must be >= 1, got a number 0");
  j = Sharded().ToJson();
  j["merged"] = Merged().ToJson().at("merged");
  EXPECT_EQ(SuiteError(j),
            "out/summary.json: /merged: a summary is either one shard (/shard) or merged, not both");
  j = Merged().ToJson();
  j["merged"]["shards"][1]["index"] = 3;
  EXPECT_EQ(SuiteError(j),
            "out/summary.json: /merged/shards/1/index: must be in 1..2 (1-based), got a number 3");
}

std::string FromJsonError(const json& j) {
  try {
    RunResult::FromJson(j, "out/summary.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RunResult, FromJsonNamesFilePointerValueAndWhatIsAllowed) {
  json j = Judged().ToJson();
  j.erase("verdict");
  EXPECT_EQ(FromJsonError(j), "out/summary.json: /verdict: missing (required)");
  j = Judged().ToJson();
  j["verdict"] = "passed";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /verdict: must be \"pass\", \"fail\" or \"error\", got a string "
            "\"passed\"");
  j = Judged().ToJson();
  j["status"] = "done";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /status: must be \"completed\", \"reflex_stop\" or \"error\", got "
            "a string \"done\"");
  j = Judged().ToJson();
  j["metrics"]["peak_f_ext_n"] = "15";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /metrics/peak_f_ext_n: must be a number, got a string \"15\"");
  j = Judged().ToJson();
  j["model"]["estimator"]["bandwidth_per_s"] = "12.5";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /model/estimator/bandwidth_per_s: must be a number, null or an "
            "object of modelling parameters, got a string \"12.5\"");
  j = Judged().ToJson();
  j["model"] = json::array();
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /model: must be an object of modelling parameters, got an array []");
  // The faults' records and the per-event records.
  j = Judged().ToJson();
  j["faults"][1]["fired"] = true;
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /faults/1/fired: must be false when /fired_at_s is null, got a boolean true");
  j = Judged().ToJson();
  j["faults"][0]["fired"] = false;
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /faults/0/fired: must be true when the fault has a fired_at_s, got a "
            "boolean false");
  j = Judged().ToJson();
  j["faults"][0].erase("type");
  EXPECT_EQ(FromJsonError(j), "out/summary.json: /faults/0/type: missing (required)");
  j = Judged().ToJson();
  j.erase("event_metrics");
  EXPECT_EQ(FromJsonError(j), "out/summary.json: /event_metrics: missing (required)");
  j = Judged().ToJson();
  j["event_metrics"][0]["kind"] = "phase";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /event_metrics/0/kind: must be \"fault\", \"task\", \"cell\" or "
            "\"hand\", got a string \"phase\"");
  j = Judged().ToJson();
  j["event_metrics"][0]["fault_index"] = nullptr;
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /event_metrics/0/fault_index: must be the fault's index for kind "
            "\"fault\", got null null");
  j = Judged().ToJson();
  j["event_metrics"][1]["fault_index"] = 1;
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /event_metrics/1/fault_index: must be an index >= 0 for kind "
            "\"fault\", else null, got a number 1");
  j = Judged().ToJson();
  j["event_metrics"][0]["until_s"] = 9.25;
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /event_metrics/0/until_s: must be after /time_s (the next later event) "
            "or null, got a number 9.25");
  j = Judged().ToJson();
  j["event_metrics"][0]["impact_force_n"] = nullptr;
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /event_metrics/0/impact_force_n: must be a number, got null null");
  j = Judged().ToJson();
  j["event_metrics"][0]["colour"] = 1;
  EXPECT_NE(FromJsonError(j).find("out/summary.json: /event_metrics/0/colour: unknown key"),
            std::string::npos);
  j = Judged().ToJson();
  j["checks"][0]["colour"] = 1;
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /checks/0/colour: unknown key; allowed here: basis, detail, "
            "first_violation_s, limit, limit_source, lower_bound, name, passed, unit, value");
  j = Judged().ToJson();
  j["checks"][0]["basis"] = "guessed";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /checks/0/basis: must be \"measured\", \"reported\" or "
            "\"mixed\", got a string \"guessed\"");
  j = Judged().ToJson();
  j["checks"][0].erase("basis");
  EXPECT_EQ(FromJsonError(j), "out/summary.json: /checks/0/basis: missing (required)");
  j = Judged().ToJson();
  j["violation"]["joint"] = 8;
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /violation/joint: must be a joint 1-7, got a number 8");
  j = Judged().ToJson();
  j.erase("checks");  // a judged run (it has "trace") has all of its details
  EXPECT_EQ(FromJsonError(j), "out/summary.json: /checks: missing (required)");
  j = Judged().ToJson();
  j["reasons"][1] = 2;
  EXPECT_EQ(FromJsonError(j), "out/summary.json: /reasons/1: must be a string, got a number 2");
  EXPECT_EQ(FromJsonError(json::array()), "out/summary.json: /: must be an object, got an array []");
  // The trace: a mode, and either a file or why there is none.
  j = Judged().ToJson();
  j["trace_mode"] = "some";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /trace_mode: must be \"failed\", \"all\" or \"none\", got a "
            "string \"some\"");
  j = Judged().ToJson();
  j["trace_not_written"] = "--trace none";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /trace_not_written: must be null when a trace was written (/trace "
            "is a file name), got a string \"--trace none\"");
  j = Judged().ToJson();
  j["trace"] = nullptr;
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /trace_not_written: must say why no trace was written when /trace "
            "is null, got null null");
  j["trace_not_written"] = "";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /trace_not_written: must be a reason or null, got a string \"\"");
  j = Judged().ToJson();
  j["trace"] = "";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /trace: must be a file name or null, got a string \"\"");
  j = Judged().ToJson();
  j.erase("trace_mode");
  EXPECT_EQ(FromJsonError(j), "out/summary.json: /trace_mode: missing (required)");
  // The plot file (--plot): a mode, and either "plot.csv" or why there is none.
  j = Judged().ToJson();
  j["plot_mode"] = "few";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /plot_mode: must be \"failed\", \"all\" or \"none\", got a "
            "string \"few\"");
  j = Judged().ToJson();
  j["plot"] = nullptr;
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /plot_not_written: must say why no plot file was written when "
            "/plot is null, got null null");
  j["plot_not_written"] = "";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /plot_not_written: must be a reason or null, got a string \"\"");
  j = Judged().ToJson();
  j["plot_not_written"] = "--plot none";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /plot_not_written: must be null when a plot file was written "
            "(/plot is \"plot.csv\"), got a string \"--plot none\"");
  j = Judged().ToJson();
  j["plot"] = "other.csv";
  EXPECT_EQ(FromJsonError(j),
            "out/summary.json: /plot: must be \"plot.csv\" or null, got a string \"other.csv\"");
  j = Judged().ToJson();
  j.erase("plot_mode");
  EXPECT_EQ(FromJsonError(j), "out/summary.json: /plot_mode: missing (required)");
  j = Judged().ToJson();
  j["plot"] = nullptr;
  j["plot_mode"] = "failed";
  j["plot_not_written"] = "--plot failed: the run passed";
  {
    const RunResult no_plot = RunResult::FromJson(j, "s");
    EXPECT_EQ(no_plot.details->plot_mode, TraceMode::kFailed);
    EXPECT_EQ(no_plot.details->plot_not_written, "--plot failed: the run passed");
    EXPECT_EQ(no_plot.ToJson(), j);
  }
  j = Judged().ToJson();
  j["trace"] = nullptr;
  j["trace_not_written"] = "--trace none: no run writes trace.csv";
  const RunResult lean = RunResult::FromJson(j, "s");
  EXPECT_TRUE(lean.details->trace_file.empty());
  EXPECT_EQ(lean.details->trace_not_written, "--trace none: no run writes trace.csv");
  EXPECT_EQ(lean.ToJson(), j);
  json suite = Suite().ToJson();
  suite["runs"][2].erase("case");
  try {
    SuiteSummary::FromJson(suite, "out/summary.json");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "out/summary.json: /runs/2: /case: missing (required)");
  }
}

// ------------------------------------------------ the JSON Schema ---

// Runs bench/gate/test/validate_summary.py once on all `documents` (of one
// kind, "--suite" or "--run"); returns its exit code and, per document, the
// lines of its output that name it.
struct Validation {
  int exit_code = -1;
  std::vector<std::string> lines;  // per document
  std::string output;
};

Validation Validate(const std::string& kind, const std::vector<json>& documents) {
  const fs::path dir = fs::temp_directory_path() /
                       ("faultbench_run_result_test_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path source = FAULTBENCH_SOURCE_DIR;
  std::string command = "python3 " + (source / "bench/gate/test/validate_summary.py").string() +
                        " " + (source / "bench/gate/summary.schema.json").string() + " " + kind;
  for (size_t i = 0; i < documents.size(); ++i) {
    const fs::path file = dir / ("doc" + std::to_string(i) + ".json");
    std::ofstream(file) << documents[i].dump(2) << "\n";
    command += " " + file.string();
  }
  command += " >" + (dir / "log").string() + " 2>&1";
  const int status = std::system(command.c_str());
  Validation v;
  v.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::stringstream text;
  text << std::ifstream(dir / "log").rdbuf();
  v.output = text.str();
  v.lines.resize(documents.size());
  std::istringstream lines(v.output);
  for (std::string line; std::getline(lines, line);) {
    for (size_t i = 0; i < documents.size(); ++i) {
      const std::string prefix = (dir / ("doc" + std::to_string(i) + ".json: ")).string();
      if (line.rfind(prefix, 0) == 0) v.lines[i] += line.substr(prefix.size()) + "\n";
    }
  }
  fs::remove_all(dir);
  return v;
}

TEST(RunResult, TheCellIsRecordedReadBackAndOptional) {
  const json j = Judged().ToJson();
  ASSERT_TRUE(j.contains("cell"));
  EXPECT_EQ(j["cell"]["screw"]["size"], "M4");
  EXPECT_EQ(RunResult::FromJson(j, "s").details->cell, j["cell"]);
  // A summary written before the key existed reads as null and writes none.
  json old = j;
  old.erase("cell");
  const RunResult back = RunResult::FromJson(old, "s");
  EXPECT_TRUE(back.details->cell.is_null());
  EXPECT_FALSE(back.ToJson().contains("cell"));
  json bad = j;
  bad["cell"] = 3;
  EXPECT_EQ(FromJsonError(bad),
            "out/summary.json: /cell: must be an object {\"screw\": {...}, \"plate_thickness_mm\": "
            "number} (the run's screw and plate), got a number 3");
  bad = j;
  bad["cell"]["screw"]["size"] = 4;
  EXPECT_EQ(FromJsonError(bad), "out/summary.json: /cell/screw/size: must be a string, got a number 4");
  bad = j;
  bad["cell"]["screw"]["pitch_mm"] = "0.7";
  EXPECT_EQ(FromJsonError(bad),
            "out/summary.json: /cell/screw/pitch_mm: must be a number, got a string \"0.7\"");
}

TEST(SummarySchema, AcceptsWhatTheBenchWrites) {
  const Validation suite = Validate("--suite", {Suite().ToJson()});
  EXPECT_EQ(suite.exit_code, 0) << suite.output;
  std::vector<json> runs;
  for (const RunResult& r : Suite().runs) runs.push_back(r.ToJson());
  const Validation run = Validate("--run", runs);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  const Validation shards = Validate("--suite", {Sharded().ToJson(), Merged().ToJson()});
  EXPECT_EQ(shards.exit_code, 0) << shards.output;
  EXPECT_NE(run.output.find("validate_summary: 4 documents, 0 invalid"), std::string::npos)
      << run.output;
}

struct Bad {
  const char* what;
  json document;
  std::string expected;  // in the validator's lines for this document
};

void ExpectRejected(const std::string& kind, const std::vector<Bad>& bad) {
  std::vector<json> documents;
  for (const Bad& b : bad) documents.push_back(b.document);
  const Validation v = Validate(kind, documents);
  EXPECT_EQ(v.exit_code, 1) << v.output;
  EXPECT_NE(v.output.find("validate_summary: " + std::to_string(bad.size()) + " documents, " +
                          std::to_string(bad.size()) + " invalid"),
            std::string::npos)
      << v.output;
  for (size_t i = 0; i < bad.size(); ++i) {
    EXPECT_NE(v.lines[i].find(bad[i].expected), std::string::npos)
        << bad[i].what << ": " << v.lines[i] << "\n(all: " << v.output << ")";
  }
}

TEST(SummarySchema, RejectsMissingKeysWrongVerdictsAndStrayKeys) {
  std::vector<Bad> suites;
  json j = Suite().ToJson();
  j["runs"][0].erase("verdict");
  suites.push_back({"run without verdict", j, "/runs/0: 'verdict' is a required property"});
  j = Suite().ToJson();
  j["runs"][1]["verdict"] = "passed";
  suites.push_back({"wrong verdict", j, "/runs/1/verdict: 'passed' is not one of"});
  j = Suite().ToJson();
  j.erase("control_dt_s");
  suites.push_back({"suite without control_dt_s", j, "/: 'control_dt_s' is a required property"});
  j = Suite().ToJson();
  j["runs"][0]["status"] = "crashed";
  suites.push_back({"wrong status", j, "/runs/0/status: 'crashed' is not one of"});
  j = Sharded().ToJson();
  j["shard"]["index"] = 0;
  suites.push_back({"shard index 0", j, "/shard/index: 0 is less than the minimum of 1"});
  j = Sharded().ToJson();
  j["shard"].erase("run_list_sha256");
  suites.push_back({"shard without its run list", j, "/shard: 'run_list_sha256' is a required property"});
  j = Sharded().ToJson();
  j["shard"]["colour"] = "red";
  suites.push_back({"stray shard key", j, "/shard: Unevaluated properties are not allowed ('colour'"});
  j = Sharded().ToJson();
  j["shard"]["source"] = "env";
  suites.push_back({"shard source", j, "/shard/source: 'env' is not one of"});
  j = Sharded().ToJson();
  j["shard"]["run_list_sha256"] = "abc";
  suites.push_back({"shard run list hash", j, "/shard/run_list_sha256: 'abc' does not match"});
  j = Sharded().ToJson();
  j["shard"]["build_id"] = "XYZ";
  suites.push_back({"shard build id", j, "/shard/build_id: 'XYZ' does not match"});
  j = Sharded().ToJson();
  j["shard"]["run_timeout_s"] = 0;
  suites.push_back({"shard run timeout", j, "/shard/run_timeout_s: 0 is less than or equal to the minimum of 0"});
  j = Sharded().ToJson();
  j["shard"]["rule"] = "";
  suites.push_back({"shard rule", j, "/shard/rule: '' should be non-empty"});
  j = Merged().ToJson();
  j["merged"]["shards"][0]["jobs"] = 0;
  suites.push_back({"merged jobs", j, "/merged/shards/0/jobs: 0 is less than the minimum of 1"});
  j = Merged().ToJson();
  j["merged"]["shards"][0].erase("folder");
  suites.push_back({"merged shard without folder", j, "/merged/shards/0: 'folder' is a required property"});
  ExpectRejected("--suite", suites);

  std::vector<Bad> runs;
  j = Judged().ToJson();
  j["colour"] = "red";
  runs.push_back({"stray key", j, "('colour' was unexpected)"});
  j = Judged().ToJson();
  j.erase("checks");
  runs.push_back({"judged run without checks", j, "/: 'checks' is a dependency of 'trace'"});
  j = Judged().ToJson();
  j["metrics"].erase("screw_free");
  runs.push_back({"metrics without screw_free", j, "/metrics: 'screw_free' is a required property"});
  j = Judged().ToJson();
  j["trace_sha256"] = "xyz";
  runs.push_back({"bad hash", j, "/trace_sha256: 'xyz' does not match"});
  j = RunResult::Error("a", "b", "m", "bad input: ", true).ToJson();
  j["input_error"] = false;
  runs.push_back({"input_error false", j, "/input_error: True was expected"});
  j = Judged().ToJson();
  j["verdict"] = "ok";
  runs.push_back({"run with a wrong verdict", j, "/verdict: 'ok' is not one of"});
  j = Judged().ToJson();
  j["trace_mode"] = "some";
  runs.push_back({"wrong trace mode", j, "/trace_mode: 'some' is not one of"});
  j = Judged().ToJson();
  j["trace"] = nullptr;
  runs.push_back({"no trace and no reason", j, "/trace_not_written: None is not of type 'string'"});
  j = Judged().ToJson();
  j["trace_not_written"] = "x";
  runs.push_back({"a trace and a reason", j, "/trace_not_written: 'x' is not of type 'null'"});
  j = Judged().ToJson();
  j.erase("trace_not_written");
  runs.push_back({"judged run without trace_not_written", j,
                  "/: 'trace_not_written' is a dependency of 'trace'"});
  j = Judged().ToJson();
  j["plot"] = nullptr;
  runs.push_back({"no plot and no reason", j, "/plot_not_written: None is not of type 'string'"});
  j = Judged().ToJson();
  j["plot_not_written"] = "x";
  runs.push_back({"a plot and a reason", j, "/plot_not_written: 'x' is not of type 'null'"});
  j = Judged().ToJson();
  j["plot"] = "other.csv";
  runs.push_back({"a plot file of another name", j, "/plot: 'other.csv' is not one of"});
  ExpectRejected("--run", runs);
}

// ------------------------------------------------------- sweeps ---

// A run of sweep "sev" at (deficit, force) with the given checks' outcomes
// and metrics.
RunResult SweepRun(const std::string& controller, int deficit, int force,
                   std::vector<bool> passed, std::optional<double> human,
                   std::optional<double> loss) {
  RunResult r = Judged();
  r.case_name = "sev__d_" + std::to_string(deficit) + "__f_" + std::to_string(force);
  r.controller = controller;
  r.verdict = Verdict::kPass;
  r.sweep = RunSweepValues{"sev", "s.json", {{"/d", deficit}, {"/f", force}}};
  r.details->checks.clear();
  for (bool p : passed) {
    CheckResult c = Judged().details->checks[0];
    c.passed = p;
    r.details->checks.push_back(c);
  }
  r.metrics->peak_human_force_n = human;
  r.metrics->impact_force_contact_loss_n = loss;
  return r;
}

SweepSummary Sev() {
  SweepSummary s;
  s.name = "sev";
  s.file = "s.json";
  s.parameters = {{"/d", {10, 20}, {}}, {"/f", {30, 60}, {}}};
  s.variants = {"sev__d_10__f_30", "sev__d_10__f_60", "sev__d_20__f_30", "sev__d_20__f_60"};
  return s;
}

std::vector<RunResult> SevRuns() {
  std::vector<RunResult> runs = {
      SweepRun("a", 10, 30, {true, true}, 20.0, 5.0),
      SweepRun("a", 10, 60, {true, false}, 50.0, std::nullopt),
      SweepRun("a", 20, 30, {true}, 25.0, 7.0),
      SweepRun("a", 20, 60, {true}, 55.0, 6.0),
      SweepRun("b", 10, 30, {}, std::nullopt, std::nullopt),  // no checks: not safe
      SweepRun("b", 10, 60, {true}, 1.0, 2.0),
      SweepRun("b", 20, 30, {true}, 3.0, 4.0),
      RunResult::Error("sev__d_20__f_60", "b", "crashed", "run error: ", false),
  };
  runs.back().sweep = RunSweepValues{"sev", "s.json", {{"/d", 20}, {"/f", 60}}};
  // A run of another sweep and a plain run are not counted.
  RunResult other = SweepRun("a", 10, 30, {false}, 99.0, 99.0);
  other.sweep->sweep = "other";
  runs.push_back(other);
  runs.push_back(Judged());
  return runs;
}

TEST(Sweep, EnvelopesAreTheLargestMetricsAndTheSafeValuesPerControllerAndValue) {
  SweepSummary s = Sev();
  ComputeSweepEnvelopes(s, SevRuns());
  ASSERT_EQ(s.parameters[0].envelopes.size(), 2u);
  // Parameter /d, controller a: value 10 has one failing check (1 of 2
  // safe), value 20 both safe.
  const SweepEnvelope& da = s.parameters[0].envelopes[0];
  EXPECT_EQ(da.controller, "a");
  ASSERT_EQ(da.rows.size(), 2u);
  EXPECT_EQ(da.rows[0].value, 10);
  EXPECT_EQ(da.rows[0].runs, 2);
  EXPECT_EQ(da.rows[0].safe_runs, 1);
  EXPECT_FALSE(da.rows[0].safe());
  EXPECT_EQ(da.rows[0].peak_human_force_n, 50.0);
  EXPECT_EQ(da.rows[0].impact_force_contact_loss_n, 5.0);
  EXPECT_EQ(da.rows[1].safe_runs, 2);
  EXPECT_TRUE(da.rows[1].safe());
  EXPECT_EQ(da.rows[1].peak_human_force_n, 55.0);
  EXPECT_EQ(da.rows[1].impact_force_contact_loss_n, 7.0);
  EXPECT_EQ(da.rows[1].max_e_total_j, 0.125);
  EXPECT_FALSE(da.rows[1].impact_force_after_push_n.has_value());
  // Parameter /f, controller b: 30 has a run without checks, 60 an error.
  const SweepEnvelope& fb = s.parameters[1].envelopes[1];
  EXPECT_EQ(fb.controller, "b");
  EXPECT_EQ(fb.rows[0].value, 30);
  EXPECT_EQ(fb.rows[0].runs, 2);
  EXPECT_EQ(fb.rows[0].safe_runs, 1);
  EXPECT_EQ(fb.rows[0].peak_human_force_n, 3.0);
  EXPECT_EQ(fb.rows[1].runs, 2);
  EXPECT_EQ(fb.rows[1].safe_runs, 1);
  EXPECT_EQ(fb.rows[1].impact_force_contact_loss_n, 2.0);
  // /f, a: 30 safe (both), 60 not.
  EXPECT_TRUE(s.parameters[1].envelopes[0].rows[0].safe());
  EXPECT_FALSE(s.parameters[1].envelopes[0].rows[1].safe());
  EXPECT_FALSE(SweepRunSafe(SevRuns()[7]));
}

TEST(Sweep, SweepRecordsRoundTripAndTheSchemaAcceptsThem) {
  SuiteSummary suite = Suite();
  suite.sweeps = {Sev()};
  for (const RunResult& r : SevRuns()) suite.runs.push_back(r);
  ComputeSweepEnvelopes(suite.sweeps[0], suite.runs);
  const json j = suite.ToJson();
  ASSERT_TRUE(j.contains("sweeps"));
  EXPECT_EQ(j["runs"][4]["sweep"],
            json::parse(R"({"name": "sev", "file": "s.json",
                            "values": [{"pointer": "/d", "value": 10}, {"pointer": "/f", "value": 30}]})"));
  EXPECT_EQ(j["sweeps"][0]["parameters"][0]["envelopes"][0]["rows"][1]["safe"], true);
  EXPECT_EQ(SuiteSummary::FromJson(j, "summary.json").ToJson(), j);
  EXPECT_FALSE(Suite().ToJson().contains("sweeps"));  // only with a sweep
  EXPECT_FALSE(Judged().ToJson().contains("sweep"));
  const Validation v = Validate("--suite", {j});
  EXPECT_EQ(v.exit_code, 0) << v.output;
  json bad = j;
  bad["sweeps"][0]["parameters"][0]["envelopes"][0]["rows"][1]["safe"] = false;
  try {
    SuiteSummary::FromJson(bad, "summary.json");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "summary.json: /sweeps/0/parameters/0/envelopes/0/rows/1/safe: must be true exactly "
              "when safe_runs = runs > 0, got a boolean false");
  }
  std::vector<Bad> suites;
  json k = j;
  k["sweeps"][0]["parameters"][0]["extra"] = 1;
  suites.push_back({"stray key in a parameter", k, "Additional properties are not allowed ('extra'"});
  k = j;
  k["sweeps"] = json::array();
  suites.push_back({"empty sweeps", k, "/sweeps: [] should be non-empty"});
  k = j;
  k["runs"][4]["sweep"].erase("values");
  suites.push_back({"run sweep without values", k, "/runs/4/sweep: 'values' is a required property"});
  k = j;
  k["sweeps"][0]["variants"][0] = "Bad-Name";
  suites.push_back({"variant not a case name", k, "/sweeps/0/variants/0: 'Bad-Name' does not match"});
  ExpectRejected("--suite", suites);
}

}  // namespace
}  // namespace faultbench
