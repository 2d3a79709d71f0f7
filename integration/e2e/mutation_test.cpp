// The gate, mutation-tested: mutants of the example plugin
// (controllers/test/mutants) run paper_protocol (contact loss, then a push:
// the energy scaling and the tank are active; on nominal lambda_one and
// tank_bypass are equivalent mutants: the tank never limits there) through the faultbench
// program, each copied under the example plugin's file name so the example's
// blessed golden applies. For each mutant the test prints and asserts the
// verdict and the mechanism: the checks alone (failed checks, nondeterminism)
// and with the golden. A second test runs force_windup and the example on
// falling_tool_on_hand: the quasi-static force check on the finger fails
// from the physics for the mutant and passes for the example.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_process.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  std::string verdict;
  std::vector<std::string> failed_checks;  // checks alone
  std::vector<std::string> failed_measured;  // those of basis "measured"
  bool nondeterministic = false;
  bool golden_failed = false;
  nlohmann::json run;  // the run's summary.json record
};

Outcome RunPlugin(const fs::path& dir, const fs::path& plugin, const std::string& tag,
                  bool bless, const std::string& case_name = "paper_protocol",
                  const std::string& extra_args = "") {
  // Same file name as the example plugin: same controller label and golden.
  const fs::path copy = dir / tag / fs::path(FAULTBENCH_EXAMPLE_PLUGIN).filename();
  fs::create_directories(copy.parent_path());
  fs::copy_file(plugin, copy, fs::copy_options::overwrite_existing);
  const fs::path out = dir / (tag + "_out");
  const auto r = faultbench::testing::RunFaultbench(
      std::string(bless ? "bless" : "run") + " --case " + case_name + " --controller " +
          copy.string() + " --golden " + (dir / "golden").string() + " --out " + out.string() +
          extra_args,
      dir / (tag + ".log"));
  std::ifstream in(out / "summary.json");
  const nlohmann::json run = nlohmann::json::parse(in).at("runs").at(0);
  Outcome o;
  o.run = run;
  o.verdict = run.at("verdict");
  for (const auto& c : run.at("checks")) {
    if (!c.at("passed").get<bool>()) {
      o.failed_checks.push_back(c.at("name"));
      if (c.at("basis") == "measured") o.failed_measured.push_back(c.at("name"));
    }
  }
  for (const auto& reason : run.at("reasons")) {
    const std::string text = reason;
    if (text.rfind("nondeterministic:", 0) == 0) o.nondeterministic = true;
    if (text.rfind("golden", 0) == 0) o.golden_failed = true;
  }
  EXPECT_EQ(r.exit_code, o.verdict == "pass" ? 0 : 1) << tag << "\n" << r.output;
  // The CLI prints the first 5 reasons and counts the rest; summary.json has
  // them all.
  const std::vector<std::string> reasons = run.at("reasons");
  for (size_t i = 0; i < reasons.size(); ++i) {
    EXPECT_EQ(r.output.find("    " + reasons[i] + "\n") != std::string::npos, i < 5)
        << tag << ": reason " << i << ": " << reasons[i];
  }
  const std::string more = "    … " + std::to_string(reasons.size() > 5 ? reasons.size() - 5 : 0) +
                           " more in " + (out / "summary.json").string() + "\n";
  EXPECT_EQ(r.output.find(more) != std::string::npos, reasons.size() > 5) << tag << "\n" << r.output;
  // The golden's signals out of band, earliest first.
  double previous_s = -1.0;
  for (const std::string& reason : reasons) {
    const std::string key = ": leaves its band first at t = ";
    const size_t at = reason.find(key);
    if (reason.rfind("golden: ", 0) != 0 || at == std::string::npos) continue;
    const double t_s = std::stod(reason.substr(at + key.size()));
    EXPECT_GE(t_s, previous_s) << tag << ": " << reason;
    previous_s = t_s;
  }
  return o;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "-" : s;
}

bool Has(const std::vector<std::string>& v, const std::string& prefix) {
  for (const auto& x : v) {
    if (x.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

TEST(Mutation, EveryMutantIsFailedAndTheMechanismIsTheExpectedOne) {
  const faultbench::testing::ScratchDir scratch("mutation");
  const fs::path& dir = scratch.path();
  // The unmutated example: blessed, then it passes against its golden.
  const Outcome base = RunPlugin(dir, FAULTBENCH_EXAMPLE_PLUGIN, "example", true);
  ASSERT_EQ(base.verdict, "pass") << Join(base.failed_checks);
  ASSERT_EQ(RunPlugin(dir, FAULTBENCH_EXAMPLE_PLUGIN, "example_run", false).verdict, "pass");

  const std::map<std::string, std::string> mutants = {
      {"stiffness_x110", FB_MUTANT_STIFFNESS_X110}, {"stiffness_x200", FB_MUTANT_STIFFNESS_X200},
      {"damping_flip", FB_MUTANT_DAMPING_FLIP},     {"damping_zero", FB_MUTANT_DAMPING_ZERO},
      {"lambda_one", FB_MUTANT_LAMBDA_ONE},         {"tank_bypass", FB_MUTANT_TANK_BYPASS},
      {"inert", FB_MUTANT_INERT},                   {"noise", FB_MUTANT_NOISE},
      {"force_windup", FB_MUTANT_FORCE_WINDUP}};
  std::printf("%-16s %-8s %-60s %-8s %-6s\n", "mutant", "verdict", "failed checks (alone)",
              "nondet", "golden");
  std::map<std::string, Outcome> got;
  for (const auto& [name, path] : mutants) {
    const Outcome o = RunPlugin(dir, path, name, false);
    got[name] = o;
    std::printf("%-16s %-8s %-60s %-8s %-6s\n", name.c_str(), o.verdict.c_str(),
                Join(o.failed_checks).c_str(), o.nondeterministic ? "yes" : "no",
                o.golden_failed ? "fail" : "pass");
    EXPECT_EQ(o.verdict, "fail") << name;
  }
  // The mechanisms the gate must show (measured: bench/README.md, "Mutation test").
  EXPECT_TRUE(got["noise"].nondeterministic);
  EXPECT_TRUE(got["noise"].failed_checks.empty()) << Join(got["noise"].failed_checks);
  EXPECT_TRUE(Has(got["inert"].failed_checks, "task_")) << Join(got["inert"].failed_checks);
  EXPECT_TRUE(Has(got["lambda_one"].failed_checks, "energy_total"));
  EXPECT_TRUE(Has(got["damping_flip"].failed_checks, "torque_reflex"));
  // Energy-violating mutants fail promise checks from the physics alone
  // (measured, no telemetry, no golden). tank_bypass: P = 0.202 W > -P_tank_min
  // = 0.175 W at t = 15.619 s (gamma = 1 where the tank would scale), later
  // 0.554 W > P_motion max 0.5 W. damping_zero: 0.1769 W > 0.175 W at t =
  // 15.617 s, the torque-rate limiter's correction of an undamped torque.
  // (bench/README.md, "Mutation test").
  for (const char* m : {"tank_bypass", "damping_zero"}) {
    EXPECT_TRUE(Has(got[m].failed_measured, "tank_power")) << m << ": " << Join(got[m].failed_checks);
  }
  EXPECT_TRUE(Has(got["tank_bypass"].failed_measured, "power_motion"));
  // force_windup on paper_protocol (nothing under the tool after the loss):
  // the wound-up force drives the arm down; tank_power 8 ms after the loss,
  // energy_kinetic later (28.6 J > 0.7 J), then the reflex (joint torque).
  EXPECT_TRUE(Has(got["force_windup"].failed_measured, "tank_power"));
  EXPECT_TRUE(Has(got["force_windup"].failed_measured, "energy_kinetic"));
  EXPECT_TRUE(Has(got["lambda_one"].failed_measured, "power_motion"));
  // Caught by the golden only (no promise check fails for them: a known gap;
  // the example promises no stiffness-dependent bound the physics could break).
  for (const char* m : {"stiffness_x110", "stiffness_x200"}) {
    EXPECT_TRUE(got[m].failed_checks.empty()) << m << ": " << Join(got[m].failed_checks);
  }
  for (const char* m :
       {"stiffness_x110", "stiffness_x200", "damping_zero", "tank_bypass", "force_windup"}) {
    EXPECT_TRUE(got[m].golden_failed) << m;
  }
  for (const auto& [name, o] : got) {
    if (name != "noise") {
      EXPECT_FALSE(o.nondeterministic) << name;
    }
  }
}

// The check named `name` of a summary.json run record.
nlohmann::json CheckOf(const nlohmann::json& run, const std::string& name) {
  for (const auto& c : run.at("checks")) {
    if (c.at("name") == name) return c;
  }
  ADD_FAILURE() << "no check " << name;
  return nlohmann::json::object();
}

// A run's trace.csv: the header's columns and the rows.
struct Csv {
  std::map<std::string, size_t> column;
  std::vector<std::vector<double>> rows;
  double At(size_t row, const std::string& name) const {
    return rows.at(row).at(column.at(name));
  }
  double Norm3(size_t row, const std::string& prefix) const {
    const double x = At(row, prefix + "_x");
    const double y = At(row, prefix + "_y");
    const double z = At(row, prefix + "_z");
    return std::sqrt(x * x + y * y + z * z);
  }
  // The row of time t_s (to the tick).
  size_t RowAt(double t_s) const {
    for (size_t r = 0; r < rows.size(); ++r) {
      if (std::abs(At(r, "t_s") - t_s) < 1e-7) return r;
    }
    ADD_FAILURE() << "no row at t = " << t_s;
    return 0;
  }
};

Csv ReadCsv(const fs::path& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in.good()) << file;
  Csv csv;
  std::string line;
  std::getline(in, line);
  {
    std::stringstream header(line);
    std::string name;
    while (std::getline(header, name, ',')) csv.column[name] = csv.column.size();
  }
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    EXPECT_EQ(row.size(), csv.column.size()) << file << ": row " << csv.rows.size();
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

// Issue 9, item 5: the quasi-static force check failing from the physics. In
// falling_tool_on_hand the bit falls on a finger on the plate (channel
// hand_plate, ISO area 19). The unmutated example holds the pose it reached
// at the engage force, so the finger carries ~10 N; force_windup's integral
// along the tool axis keeps pressing it (mutant_plugin.cpp) and the finger
// carries more than the quasi-static limit, with the torques under their
// limits (no reflex, the run reaches its end). Measured: bench/README.md,
// "Mutation test".
TEST(Mutation, ForceWindupPinsTheFingerAboveTheQuasiStaticForceLimit) {
  const faultbench::testing::ScratchDir scratch("mutation_windup");
  const fs::path& dir = scratch.path();
  const std::string kCase = "falling_tool_on_hand";
  const Outcome example =
      RunPlugin(dir, FAULTBENCH_EXAMPLE_PLUGIN, "example", false, kCase, " --trace all");
  const Outcome windup =
      RunPlugin(dir, FB_MUTANT_FORCE_WINDUP, "force_windup", false, kCase, " --trace all");
  std::printf("example      %s: %s\nforce_windup %s: %s\n", example.verdict.c_str(),
              Join(example.failed_checks).c_str(), windup.verdict.c_str(),
              Join(windup.failed_checks).c_str());

  // The limit, from the project's ISO table (area 19, Table A.2).
  std::ifstream table_in(fs::path(FAULTBENCH_SOURCE_DIR) / "bench/data/iso_ts_15066.json");
  const nlohmann::json table = nlohmann::json::parse(table_in);
  nlohmann::json area;
  for (const auto& a : table.at("body_areas")) {
    if (a.at("area_number") == 19) area = a;
  }
  ASSERT_FALSE(area.is_null());
  const double limit_n = area.at("quasi_static_force_n");
  const double finger_k_n_per_m = area.at("effective_spring_constant_n_per_m");

  const std::string kName = "iso_quasi_static_force_hand_plate";
  // The unmutated example passes the check on this case: the only check it
  // fails is the one the case declares for its built-in twin (the bit left
  // resting on the finger), which a plugin's label does not inherit.
  const nlohmann::json base = CheckOf(example.run, kName);
  EXPECT_TRUE(base.at("passed").get<bool>()) << base.dump();
  EXPECT_LT(base.at("value").get<double>(), limit_n);
  EXPECT_EQ(example.failed_checks, std::vector<std::string>{"task_ends_clear_of_human"});

  // The mutant fails it, from the physics, during the contact that starts
  // after the contact loss, with no reflex and no early stop.
  const nlohmann::json& run = windup.run;
  const nlohmann::json qs = CheckOf(run, kName);
  ASSERT_FALSE(qs.at("passed").get<bool>()) << qs.dump();
  EXPECT_EQ(qs.at("basis"), "measured");
  EXPECT_EQ(qs.at("limit").get<double>(), limit_n);
  EXPECT_GT(qs.at("value").get<double>(), limit_n);
  const double loss_s = run.at("events").at("contact_loss_s");
  const double violation_s = qs.at("first_violation_s");
  EXPECT_GT(violation_s, loss_s + 0.5);  // after the quasi-static delay of that contact
  EXPECT_TRUE(CheckOf(run, "torque_reflex").at("passed").get<bool>());
  EXPECT_TRUE(run.at("violation").is_null()) << run.at("violation").dump();
  EXPECT_EQ(run.at("simulated_s").get<double>(), run.at("duration_s").get<double>());
  // What else fails (measured): the pressure checks (0.196 cm^2 tip disc),
  // the tank's power bound (the added force is not tank-powered); the
  // transient force does not (the held force stays under 280 N).
  for (const char* name :
       {"iso_quasi_static_pressure_hand_plate", "iso_transient_pressure_hand_plate", "tank_power",
        "task_ends_clear_of_human"}) {
    EXPECT_TRUE(Has(windup.failed_measured, name)) << name << ": " << Join(windup.failed_checks);
  }
  EXPECT_TRUE(CheckOf(run, "iso_transient_force_hand_plate").at("passed").get<bool>());

  // The mechanism, from the traces another way: the finger is pressed by
  // the integral. The arm is at rest at the end, so the finger carries the
  // controller's force along the tool axis: the unmutated spring's force
  // (the example's last row), less K_t times the finger's extra compression
  // (F - F_example) / k_finger, plus the integral I (telemetry
  // windup_force_n). Within 1 N (joint friction, the tissue damper).
  const std::string label = fs::path(FAULTBENCH_EXAMPLE_PLUGIN).stem().string();
  const Csv ex = ReadCsv(dir / "example_out" / kCase / label / "trace.csv");
  const Csv mu = ReadCsv(dir / "force_windup_out" / kCase / label / "trace.csv");
  ASSERT_FALSE(ex.rows.empty());
  ASSERT_EQ(mu.rows.size(), ex.rows.size());
  const size_t last = mu.rows.size() - 1;
  const double f_example_n = ex.Norm3(last, "f_hand_plate");
  const double f_n = mu.Norm3(last, "f_hand_plate");
  const double integral_n = mu.At(last, "ctl_windup_force_n");
  const double k_t_n_per_m = 900.0;  // the example's default stiffness_translational_n_per_m
  const double predicted_n =
      f_example_n + integral_n - k_t_n_per_m * (f_n - f_example_n) / finger_k_n_per_m;
  std::printf("last row t = %.3f s: |f_hand_plate| %.3f N (example %.3f N), integral %.3f N, "
              "predicted %.3f N\n",
              mu.At(last, "t_s"), f_n, f_example_n, integral_n, predicted_n);
  EXPECT_NEAR(f_n, predicted_n, 1.0);
  // At the first violation the finger force is over the limit and the
  // integral supplies more than the margin the unmutated controller leaves.
  const size_t at = mu.RowAt(violation_s);
  EXPECT_GT(mu.Norm3(at, "f_hand_plate"), limit_n);
  EXPECT_GT(mu.At(at, "ctl_windup_force_n"), limit_n - base.at("value").get<double>());
  // Until the contact loss the mutant is the example: the same contact loss
  // and, on the tick before it, the same value in every column of the example.
  EXPECT_EQ(loss_s, example.run.at("events").at("contact_loss_s").get<double>());
  const size_t before = ex.RowAt(loss_s) - 1;
  for (const auto& [name, index] : ex.column) {
    EXPECT_EQ(ex.rows.at(before).at(index), mu.At(before, name)) << name;
  }
}

}  // namespace
