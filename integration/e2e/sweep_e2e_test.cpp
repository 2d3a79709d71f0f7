// Sweeps end to end, through the `faultbench` binary, on
// faults/sweeps/smoke.json (2 x 2 variants x 3 controllers): check-case's
// variant list, the expansion into run folders named as faults/README.md
// ("Sweeps") defines them, each run's recorded values, optional goldens
// (a blessed one compared, a missing one a note), the suite summary's sweep
// record, and the envelope tables and the exit code against an independent
// computation from the per-run summaries. A bad value is bad input naming
// the variant.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_process.h"
#include "scratch_dir.h"
#include "summary_validation.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in);
}

const std::string kDeficit = "/faults/0/params/length_deficit_mm";
const std::string kForce = "/faults/1/params/force_limit_n";

// The variants as the README's naming rule spells them, in grid order (the
// pointers in byte order, the first slowest), with their values.
struct Expected {
  std::string name;
  int deficit, force;
};
const std::vector<Expected> kVariants = {
    {"smoke__length_deficit_mm_21__force_limit_n_30", 21, 30},
    {"smoke__length_deficit_mm_21__force_limit_n_60", 21, 60},
    {"smoke__length_deficit_mm_22__force_limit_n_30", 22, 30},
    {"smoke__length_deficit_mm_22__force_limit_n_60", 22, 60},
};
const std::vector<std::string> kControllers = {"cartesian_impedance", "energy_aware_impedance",
                                               "hybrid_force_impedance"};

fs::path SmokeFile() { return fs::path(FAULTBENCH_SOURCE_DIR) / "faults/sweeps/smoke.json"; }

// Safe: not an error, has checks, every check passed.
bool Safe(const json& run) {
  if (run["verdict"] == "error" || !run.contains("checks") || run["checks"].empty()) return false;
  for (const json& c : run["checks"]) {
    if (!c["passed"].get<bool>()) return false;
  }
  return true;
}

void TakeMax(json& into, const json& v) {
  if (v.is_null()) return;
  if (into.is_null() || v.get<double>() > into.get<double>()) into = v;
}

TEST(SweepE2E, SmokeSweepExpandsRunsJudgesAndTabulates) {
  const faultbench::testing::ScratchDir scratch{"sweep_e2e"};
  const fs::path dir = scratch.path();
  const std::string smoke = SmokeFile().string();

  // check-case: the count and every name.
  const auto check = faultbench::testing::RunFaultbench("check-case " + smoke, dir / "check.log");
  ASSERT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("sweep smoke: 4 variants (2 x 2)"), std::string::npos) << check.output;
  for (const Expected& v : kVariants) {
    EXPECT_NE(check.output.find("  " + v.name + "  (" + kDeficit + " = " +
                                std::to_string(v.deficit) + ", " + kForce + " = " +
                                std::to_string(v.force) + ")"),
              std::string::npos)
        << v.name << "\n" << check.output;
  }

  // Goldens for the cartesian controller's variants only (bless refuses a
  // run whose checks fail: those stay without one).
  const fs::path golden = dir / "golden";
  fs::create_directories(golden);
  const auto bless = faultbench::testing::RunFaultbench(
      "bless --case " + smoke + " --controller cartesian_impedance --golden " + golden.string() +
          " --out " + (dir / "bless").string() + " --jobs 2 --trace none",
      dir / "bless.log");
  ASSERT_NE(bless.exit_code, 2) << bless.output;
  ASSERT_NE(bless.exit_code, 3) << bless.output;

  const fs::path out = dir / "out";
  const auto run = faultbench::testing::RunFaultbench(
      "run --case " + smoke + " --golden " + golden.string() + " --out " + out.string() +
          " --jobs 2 --trace none",
      dir / "run.log");

  // Every run folder, named by variant; its recorded values; its golden.
  std::vector<json> runs;
  bool any_fail = false, any_error = false;
  int compared = 0;
  for (const Expected& v : kVariants) {
    for (const std::string& c : kControllers) {
      const fs::path file = out / v.name / c / "summary.json";
      ASSERT_TRUE(fs::exists(file)) << file << "\n" << run.output;
      const json r = ReadJson(file);
      EXPECT_EQ(r["case"], v.name);
      EXPECT_EQ(r["controller"], c);
      const json expected_sweep = {
          {"name", "smoke"},
          {"file", smoke},
          {"values", {{{"pointer", kDeficit}, {"value", v.deficit}},
                      {{"pointer", kForce}, {"value", v.force}}}}};
      EXPECT_EQ(r["sweep"], expected_sweep) << file;
      const fs::path golden_file = golden / v.name / (c + ".golden");
      const std::vector<std::string> notes = r["notes"];
      const bool noted = std::any_of(notes.begin(), notes.end(), [](const std::string& n) {
        return n.rfind("no golden: sweep variant", 0) == 0;
      });
      if (fs::exists(golden_file)) {
        ++compared;
        EXPECT_EQ(c, "cartesian_impedance");
        ASSERT_FALSE(r["golden"].is_null()) << file;
        EXPECT_EQ(r["golden"]["pass"], true) << file;  // same binary, same case: identical
        EXPECT_FALSE(noted) << file;
      } else {
        EXPECT_TRUE(r["golden"].is_null()) << file;
        EXPECT_TRUE(noted) << file;
      }
      // Judged by the checks alone (no expected failures in the case, and
      // a golden, where there is one, matches).
      if (r["verdict"] != "error") {
        EXPECT_EQ(r["verdict"], Safe(r) ? "pass" : "fail") << file;
      }
      any_fail = any_fail || r["verdict"] == "fail";
      any_error = any_error || r["verdict"] == "error";
      runs.push_back(r);
    }
  }
  EXPECT_GE(compared, 1) << "no cartesian variant was blessed:\n" << bless.output;
  EXPECT_EQ(run.exit_code, any_error ? 3 : any_fail ? 1 : 0) << run.output;

  // The suite summary's sweep record and its envelope tables, recomputed.
  const json summary = ReadJson(out / "summary.json");
  ASSERT_TRUE(summary.contains("sweeps")) << summary.dump().substr(0, 400);
  ASSERT_EQ(summary["sweeps"].size(), 1u);
  const json& s = summary["sweeps"][0];
  EXPECT_EQ(s["name"], "smoke");
  EXPECT_EQ(s["file"], smoke);
  std::vector<std::string> names;
  for (const Expected& v : kVariants) names.push_back(v.name);
  EXPECT_EQ(s["variants"], json(names));
  ASSERT_EQ(s["parameters"].size(), 2u);
  EXPECT_EQ(s["parameters"][0]["pointer"], kDeficit);
  EXPECT_EQ(s["parameters"][0]["values"], json({21, 22}));
  EXPECT_EQ(s["parameters"][1]["pointer"], kForce);
  EXPECT_EQ(s["parameters"][1]["values"], json({30, 60}));
  std::vector<std::string> envelope_lines;  // expected CLI lines, in order
  std::vector<std::string> markdown_lines;  // expected summary.md lines
  for (size_t p = 0; p < 2; ++p) {
    const json& param = s["parameters"][p];
    ASSERT_EQ(param["envelopes"].size(), kControllers.size());
    for (size_t k = 0; k < kControllers.size(); ++k) {
      const json& e = param["envelopes"][k];
      EXPECT_EQ(e["controller"], kControllers[k]);
      ASSERT_EQ(e["rows"].size(), 2u);
      std::string safe_values;
      for (size_t i = 0; i < 2; ++i) {
        const int value = param["values"][i];
        int n = 0, safe = 0;
        json human, loss, push, energy;
        for (const json& r : runs) {
          if (r["controller"] != kControllers[k]) continue;
          if (r["sweep"]["values"][p]["value"] != value) continue;
          ++n;
          safe += Safe(r);
          TakeMax(human, r["metrics"]["peak_human_force_n"]);
          TakeMax(loss, r["metrics"]["impact_force_contact_loss_n"]);
          TakeMax(push, r["metrics"]["impact_force_after_push_n"]);
          TakeMax(energy, r["metrics"]["max_e_total_j"]);
        }
        const json& row = e["rows"][i];
        const std::string where = param["pointer"].get<std::string>() + " " + kControllers[k] +
                                  " " + std::to_string(value);
        EXPECT_EQ(row["value"], value) << where;
        EXPECT_EQ(row["runs"], 2) << where;
        EXPECT_EQ(n, 2) << where;
        EXPECT_EQ(row["safe_runs"], safe) << where;
        EXPECT_EQ(row["safe"], safe == n) << where;
        EXPECT_EQ(row["peak_human_force_n"], human) << where;
        EXPECT_EQ(row["impact_force_contact_loss_n"], loss) << where;
        EXPECT_EQ(row["impact_force_after_push_n"], push) << where;
        EXPECT_EQ(row["max_e_total_j"], energy) << where;
        if (safe == n) safe_values += (safe_values.empty() ? "" : ", ") + std::to_string(value);
      }
      envelope_lines.push_back("    safe operating envelope: " +
                               (safe_values.empty() ? std::string("none") : safe_values));
      markdown_lines.push_back("`" + param["pointer"].get<std::string>() + "`, " + kControllers[k] +
                               ": safe operating envelope " +
                               (safe_values.empty() ? std::string("none") : safe_values) + "\n");
    }
  }
  // The CLI prints the same envelopes, in the same order, after the run table.
  std::vector<std::string> printed;
  std::istringstream lines(run.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("    safe operating envelope: ", 0) == 0) printed.push_back(line);
  }
  EXPECT_EQ(printed, envelope_lines) << run.output;
  EXPECT_NE(run.output.find("sweep smoke (" + smoke + "): 4 variants"), std::string::npos)
      << run.output;

  const auto valid = faultbench::testing::ValidateSummaryFolder(out);
  EXPECT_EQ(valid.exit_code, 0) << valid.output;

  // The report's summary.md holds the same envelopes.
  std::ifstream md_in(out / "summary.md");
  std::stringstream md;
  md << md_in.rdbuf();
  EXPECT_NE(md.str().find("### Sweep smoke (" + smoke + ", 4 variants)"), std::string::npos);
  for (const std::string& line : markdown_lines) {
    EXPECT_NE(md.str().find("\n" + line), std::string::npos) << line << "\n" << md.str();
  }

  // The report's manifest lists the sweep file as the variants' case file.
  std::ifstream manifest_in(out / "manifest.sha256");
  std::stringstream manifest;
  manifest << manifest_in.rdbuf();
  EXPECT_NE(manifest.str().find("  " + std::to_string(fs::file_size(SmokeFile())) + "  case  " +
                                fs::absolute(SmokeFile()).lexically_normal().string() + "\n"),
            std::string::npos)
      << manifest.str();
}

TEST(SweepE2E, ABadValueIsBadInputNamingTheVariant) {
  const faultbench::testing::ScratchDir scratch{"sweep_e2e_bad"};
  const fs::path dir = scratch.path();
  json doc = ReadJson(SmokeFile());
  doc["sweep"][kDeficit] = {21, 30};
  const fs::path bad = dir / "bad.json";
  std::ofstream(bad) << doc.dump(2) << "\n";
  const std::string message =
      bad.string() + ": /faults/0/params/length_deficit_mm = 30: must be in [0, 25) (mm); in "
                     "sweep variant \"smoke__length_deficit_mm_30__force_limit_n_30\" "
                     "(/faults/0/params/length_deficit_mm = 30, /faults/1/params/force_limit_n = "
                     "30)";
  const auto check = faultbench::testing::RunFaultbench("check-case " + bad.string(), dir / "c.log");
  EXPECT_EQ(check.exit_code, 2) << check.output;
  EXPECT_NE(check.output.find(message), std::string::npos) << check.output;
  const auto run = faultbench::testing::RunFaultbench(
      "run --case " + bad.string() + " --out " + (dir / "out").string(), dir / "r.log");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find(message), std::string::npos) << run.output;
  // Nothing ran on it.
  EXPECT_FALSE(fs::exists(dir / "out" / "smoke__length_deficit_mm_21__force_limit_n_30"));
  // A shipped sweep is found by name; an unknown name lists them.
  const auto unknown = faultbench::testing::RunFaultbench(
      "run --case no_such_sweep --out " + (dir / "out2").string(), dir / "u.log");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  // The shipped sweeps, listed from the folder itself, in name order.
  std::vector<std::string> sweeps;
  for (const auto& e : fs::directory_iterator(fs::path(FAULTBENCH_SOURCE_DIR) / "faults" / "sweeps")) {
    if (e.path().extension() == ".json") sweeps.push_back(e.path().stem().string());
  }
  std::sort(sweeps.begin(), sweeps.end());
  ASSERT_GE(sweeps.size(), 2u);
  std::string listed;
  for (const std::string& name : sweeps) listed += (listed.empty() ? "" : ", ") + name;
  EXPECT_NE(unknown.output.find("; shipped sweeps: " + listed + " (or give a path to a .json file)"),
            std::string::npos)
      << unknown.output;
}

}  // namespace
