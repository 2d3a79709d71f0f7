#include "summary_reader.h"

#include <cmath>
#include <fstream>
#include <limits>

#include "faultbench/common/error.h"

namespace faultbench::report {
namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  const nlohmann::json& Need(const nlohmann::json& obj, const std::string& pointer,
                             const std::string& key) const {
    if (!obj.is_object()) Fail(pointer, "must be an object");
    const auto it = obj.find(key);
    if (it == obj.end()) Fail(pointer + "/" + key, "missing (the report needs it)");
    return *it;
  }
  std::string String(const nlohmann::json& obj, const std::string& pointer,
                     const std::string& key) const {
    const nlohmann::json& v = Need(obj, pointer, key);
    if (!v.is_string()) Fail(pointer + "/" + key, "= " + v.dump() + ": must be a string");
    return v.get<std::string>();
  }
  double Number(const nlohmann::json& obj, const std::string& pointer, const std::string& key) const {
    const nlohmann::json& v = Need(obj, pointer, key);
    if (!v.is_number()) Fail(pointer + "/" + key, "= " + v.dump() + ": must be a number");
    return v.get<double>();
  }
  std::optional<double> NumberOrNull(const nlohmann::json& obj, const std::string& pointer,
                                     const std::string& key) const {
    const nlohmann::json& v = Need(obj, pointer, key);
    if (v.is_null()) return std::nullopt;
    if (!v.is_number()) Fail(pointer + "/" + key, "= " + v.dump() + ": must be a number or null");
    return v.get<double>();
  }
  bool Bool(const nlohmann::json& obj, const std::string& pointer, const std::string& key) const {
    const nlohmann::json& v = Need(obj, pointer, key);
    if (!v.is_boolean()) Fail(pointer + "/" + key, "= " + v.dump() + ": must be true or false");
    return v.get<bool>();
  }
  std::vector<std::string> Strings(const nlohmann::json& obj, const std::string& pointer,
                                   const std::string& key) const {
    const nlohmann::json& v = Need(obj, pointer, key);
    if (!v.is_array()) Fail(pointer + "/" + key, "= " + v.dump() + ": must be an array of strings");
    std::vector<std::string> out;
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_string()) {
        Fail(pointer + "/" + key + "/" + std::to_string(i), "= " + v[i].dump() + ": must be a string");
      }
      out.push_back(v[i].get<std::string>());
    }
    return out;
  }
  [[noreturn]] void Fail(const std::string& pointer, const std::string& what) const {
    throw InputError(file_ + ": " + (pointer.empty() ? "/" : pointer) +
                     (what.starts_with("= ") ? " " : ": ") + what);
  }

 private:
  std::string file_;
};

nlohmann::json ParseFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open (not a finished faultbench output folder?)");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not valid JSON: " + e.what());
  }
}

RunView ReadRun(const Reader& r, const nlohmann::json& j, const std::string& p) {
  RunView run;
  run.case_name = r.String(j, p, "case");
  run.controller = r.String(j, p, "controller");
  run.status = r.String(j, p, "status");
  run.message = r.String(j, p, "message");
  run.verdict = r.String(j, p, "verdict");
  if (run.verdict != "pass" && run.verdict != "fail" && run.verdict != "error") {
    r.Fail(p + "/verdict", "= \"" + run.verdict + "\": must be pass, fail or error");
  }
  run.reasons = r.Strings(j, p, "reasons");
  run.wall_s = r.Number(j, p, "wall_s");
  run.input_error = j.contains("input_error");
  if (j.contains("sweep")) run.sweep_file = r.String(r.Need(j, p, "sweep"), p + "/sweep", "file");
  // An error record (bad input, crash, interrupt) carries nothing else.
  run.full = !(run.verdict == "error" && !j.contains("checks"));
  if (!run.full) return run;
  run.duration_s = r.Number(j, p, "duration_s");
  // trace: the file name, or null with trace_not_written saying why.
  if (const nlohmann::json& t = r.Need(j, p, "trace"); t.is_null()) {
    run.trace_not_written = r.String(j, p, "trace_not_written");
  } else {
    run.trace_file = r.String(j, p, "trace");
  }
  // plot: "plot.csv", or null with plot_not_written saying why (--plot).
  if (const nlohmann::json& pl = r.Need(j, p, "plot"); pl.is_null()) {
    run.plot_not_written = r.String(j, p, "plot_not_written");
  } else {
    run.plot_written = true;
  }
  run.trace_sha256 = r.String(j, p, "trace_sha256");
  run.metrics = r.Need(j, p, "metrics");
  if (!run.metrics.is_object()) r.Fail(p + "/metrics", "must be an object");
  const nlohmann::json& checks = r.Need(j, p, "checks");
  if (!checks.is_array()) r.Fail(p + "/checks", "must be an array");
  for (size_t i = 0; i < checks.size(); ++i) {
    const std::string cp = p + "/checks/" + std::to_string(i);
    const nlohmann::json& c = checks[i];
    CheckView v;
    v.name = r.String(c, cp, "name");
    v.passed = r.Bool(c, cp, "passed");
    // CheckResult::ToJson writes a value or limit that is not finite as
    // null (JSON has no NaN or infinity): read back as NaN, shown "nan".
    const double not_finite = std::numeric_limits<double>::quiet_NaN();
    v.value = r.NumberOrNull(c, cp, "value").value_or(not_finite);
    v.limit = r.NumberOrNull(c, cp, "limit").value_or(not_finite);
    v.unit = r.String(c, cp, "unit");
    v.limit_source = r.String(c, cp, "limit_source");
    v.first_violation_s = r.NumberOrNull(c, cp, "first_violation_s");
    v.detail = r.String(c, cp, "detail");
    v.lower_bound = r.Bool(c, cp, "lower_bound");
    v.basis = r.String(c, cp, "basis");
    if (v.basis != "measured" && v.basis != "reported" && v.basis != "mixed") {
      r.Fail(cp + "/basis", "= \"" + v.basis + "\": must be measured, reported or mixed");
    }
    run.checks.push_back(v);
  }
  run.notes = r.Strings(j, p, "notes");
  run.expected_failures = r.Strings(j, p, "expected_failures");
  const nlohmann::json& events = r.Need(j, p, "events");
  if (!events.is_object()) r.Fail(p + "/events", "must be an object");
  for (const char* e : {"engage_start_s", "unscrew_start_s", "contact_loss_s", "screw_end_s",
                        "release_s", "interaction_start_s"}) {
    run.events.emplace_back(e, r.NumberOrNull(events, p + "/events", e));
  }
  const nlohmann::json& faults = r.Need(j, p, "faults");
  if (!faults.is_array()) r.Fail(p + "/faults", "must be an array");
  for (size_t i = 0; i < faults.size(); ++i) {
    run.fault_times_s.push_back(r.NumberOrNull(faults[i], p + "/faults/" + std::to_string(i), "fired_at_s"));
  }
  const nlohmann::json& event_metrics = r.Need(j, p, "event_metrics");
  if (!event_metrics.is_array()) r.Fail(p + "/event_metrics", "must be an array");
  for (size_t i = 0; i < event_metrics.size(); ++i) {
    const std::string ep = p + "/event_metrics/" + std::to_string(i);
    const nlohmann::json& e = event_metrics[i];
    EventView v;
    v.kind = r.String(e, ep, "kind");
    v.name = r.String(e, ep, "name");
    if (!r.Need(e, ep, "label").is_null()) v.label = r.String(e, ep, "label");
    if (const std::optional<double> index = r.NumberOrNull(e, ep, "fault_index")) {
      if (*index < 0 || *index != std::floor(*index) || *index > 1e6) {
        r.Fail(ep + "/fault_index", "= " + e["fault_index"].dump() + ": must be an index >= 0");
      }
      v.fault_index = static_cast<int>(*index);
    }
    v.time_s = r.Number(e, ep, "time_s");
    v.until_s = r.NumberOrNull(e, ep, "until_s");
    v.impact_force_n = r.Number(e, ep, "impact_force_n");
    v.impact_f_ext_n = r.Number(e, ep, "impact_f_ext_n");
    v.peak_human_force_n = r.NumberOrNull(e, ep, "peak_human_force_n");
    run.event_metrics.push_back(v);
  }
  const nlohmann::json& violation = r.Need(j, p, "violation");
  if (!violation.is_null()) {
    const std::string vp = p + "/violation";
    run.violation = r.String(violation, vp, "kind") + " limit of joint " +
                    std::to_string(static_cast<int>(r.Number(violation, vp, "joint"))) +
                    " at t = " + nlohmann::json(r.Number(violation, vp, "time_s")).dump() +
                    " s: " + nlohmann::json(r.Number(violation, vp, "value")).dump() + " vs " +
                    nlohmann::json(r.Number(violation, vp, "limit")).dump();
  }
  const nlohmann::json& golden = r.Need(j, p, "golden");
  if (!golden.is_null()) {
    const std::string gp = p + "/golden";
    run.golden.present = true;
    run.golden.file = r.String(golden, gp, "file");
    if (golden.contains("blessed")) {
      run.golden.blessed = r.Bool(golden, gp, "blessed");
      run.golden.pass = true;
    } else {
      run.golden.pass = r.Bool(golden, gp, "pass");
      run.golden.failures = r.Strings(golden, gp, "failures");
      run.golden.provenance = r.String(golden, gp, "provenance");
      if (golden.contains("unapproved")) run.golden.unapproved = r.String(golden, gp, "unapproved");
    }
  }
  return run;
}

}  // namespace

SuiteView ReadSuite(const std::filesystem::path& out) {
  SuiteView s;
  s.file = out / "summary.json";
  const nlohmann::json j = ParseFile(s.file);
  const Reader r(s.file.string());
  s.faultbench_version = r.String(j, "", "faultbench_version");
  s.git_commit = r.String(j, "", "git_commit");
  s.bullet_version = r.String(j, "", "bullet_version");
  s.compiler = r.String(j, "", "compiler");
  s.iso_table = r.String(j, "", "iso_table");
  s.iso_edition_note = r.String(j, "", "iso_edition_note");
  s.golden_dir = r.String(j, "", "golden_dir");
  s.blessed = r.Bool(j, "", "blessed");
  s.interrupted = r.Bool(j, "", "interrupted");
  s.jobs = static_cast<int>(r.Number(j, "", "jobs"));
  s.wall_s = r.Number(j, "", "wall_s");
  s.control_dt_s = r.Number(j, "", "control_dt_s");
  s.physics_substeps = static_cast<int>(r.Number(j, "", "physics_substeps"));
  if (j.contains("sweeps")) {
    const nlohmann::json& sweeps = j.at("sweeps");
    if (!sweeps.is_array()) r.Fail("/sweeps", "must be an array");
    for (size_t i = 0; i < sweeps.size(); ++i) {
      s.sweeps.push_back(SweepSummaryFromJson(sweeps[i], s.file.string(), "/sweeps/" + std::to_string(i)));
    }
  }
  const nlohmann::json& runs = r.Need(j, "", "runs");
  if (!runs.is_array()) r.Fail("/runs", "must be an array");
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string p = "/runs/" + std::to_string(i);
    RunView run = ReadRun(r, runs[i], p);
    run.where = s.file.string() + "#" + p;
    if (run.full) {
      const std::filesystem::path own = out / run.case_name / run.controller / "summary.json";
      const nlohmann::json own_json = ParseFile(own);
      if (own_json != runs[i]) {
        throw InputError(own.string() + ": differs from " + s.file.string() + " " + p +
                         " (the output folder was changed after the run)");
      }
    }
    s.runs.push_back(std::move(run));
  }
  return s;
}

}  // namespace faultbench::report
