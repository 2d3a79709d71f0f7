// The gate, mutation-tested: mutants of the example plugin
// (controllers/test/mutants) run paper_protocol (contact loss, then a push:
// the energy scaling and the tank are active; on nominal lambda_one and
// tank_bypass are equivalent mutants: the tank never limits there) through the faultbench
// program, each copied under the example plugin's file name so the example's
// blessed golden applies. For each mutant the test prints and asserts the
// verdict and the mechanism: the checks alone (failed checks, nondeterminism)
// and with the golden.
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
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
};

Outcome RunPlugin(const fs::path& dir, const fs::path& plugin, const std::string& tag,
                  bool bless) {
  // Same file name as the example plugin: same controller label and golden.
  const fs::path copy = dir / tag / fs::path(FAULTBENCH_EXAMPLE_PLUGIN).filename();
  fs::create_directories(copy.parent_path());
  fs::copy_file(plugin, copy, fs::copy_options::overwrite_existing);
  const fs::path out = dir / (tag + "_out");
  const auto r = faultbench::testing::RunFaultbench(
      std::string(bless ? "bless" : "run") + " --case paper_protocol --controller " + copy.string() +
          " --golden " + (dir / "golden").string() + " --out " + out.string(),
      dir / (tag + ".log"));
  std::ifstream in(out / "summary.json");
  const nlohmann::json run = nlohmann::json::parse(in).at("runs").at(0);
  Outcome o;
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
      {"inert", FB_MUTANT_INERT},                   {"noise", FB_MUTANT_NOISE}};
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
  EXPECT_TRUE(Has(got["lambda_one"].failed_measured, "power_motion"));
  // Caught by the golden only (no promise check fails for them: a known gap;
  // the example promises no stiffness-dependent bound the physics could break).
  for (const char* m : {"stiffness_x110", "stiffness_x200"}) {
    EXPECT_TRUE(got[m].failed_checks.empty()) << m << ": " << Join(got[m].failed_checks);
  }
  for (const char* m : {"stiffness_x110", "stiffness_x200", "damping_zero", "tank_bypass"}) {
    EXPECT_TRUE(got[m].golden_failed) << m;
  }
  for (const auto& [name, o] : got) {
    if (name != "noise") {
      EXPECT_FALSE(o.nondeterministic) << name;
    }
  }
}

}  // namespace
