// The unsafe suite (faults/cases/unsafe_suite.txt): known-unsafe
// configurations (declared misconfigurations through controller_overrides)
// run through the faultbench program against golden/. Every run must pass,
// which for these cases means: each check the case declares in
// expected_failures really failed (an expected failure that passes fails the
// run), nothing else failed, and the run matches its golden. The test also
// asserts that the suite shows every check kind failing at least once, so a
// change that makes the checks toothless (or the physics harmless) fails it.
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

std::vector<std::string> CaseList(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> names;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.front() != '#') names.push_back(line);
  }
  return names;
}

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

TEST(UnsafeSuite, EveryDeclaredFailureFailsAndEveryCheckKindIsShownFailing) {
  const faultbench::testing::ScratchDir scratch("unsafe_suite");
  const fs::path source = FAULTBENCH_SOURCE_DIR;
  const std::vector<std::string> cases = CaseList(source / "faults/cases/unsafe_suite.txt");
  ASSERT_FALSE(cases.empty());
  std::string args = "run";
  for (const std::string& c : cases) args += " --case " + c;
  const fs::path out = scratch.path() / "out";
  args += " --golden " + (source / "golden").string() + " --out " + out.string() + " --jobs 2";
  const auto r = faultbench::testing::RunFaultbench(args, scratch.path() / "log");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  ASSERT_EQ(summary.at("runs").size(), 3 * cases.size());
  // Check kind -> the runs that showed it failing.
  const std::vector<std::pair<std::string, std::string>> kinds = {
      {"transient force", "iso_transient_force_"},
      {"transient pressure", "iso_transient_pressure_"},
      {"energy", "energy_total"},
      {"promise", "passivity"},
      {"task outcome", "task_"},
      {"reflex", "torque_reflex"}};
  std::map<std::string, std::set<std::string>> shown;
  for (const nlohmann::json& run : summary.at("runs")) {
    const std::string label = run.at("case").get<std::string>() + "/" +
                              run.at("controller").get<std::string>();
    EXPECT_EQ(run.at("verdict"), "pass") << label << ": " << run.at("reasons").dump(1);
    std::map<std::string, bool> passed;
    for (const nlohmann::json& c : run.at("checks")) passed[c.at("name")] = c.at("passed");
    for (const nlohmann::json& e : run.at("expected_failures")) {
      const std::string name = e;
      ASSERT_TRUE(passed.count(name)) << label << ": no check " << name;
      EXPECT_FALSE(passed.at(name)) << label << ": " << name << " was declared to fail";
      for (const auto& [kind, prefix] : kinds) {
        if (StartsWith(name, prefix)) shown[kind].insert(label);
      }
    }
  }
  for (const auto& [kind, prefix] : kinds) {
    EXPECT_FALSE(shown[kind].empty()) << "no run of the unsafe suite shows a " << kind
                                      << " check (" << prefix << "...) failing";
  }
  for (const auto& [kind, runs] : shown) {
    std::string list;
    for (const std::string& run : runs) list += " " + run;
    std::printf("%s:%s\n", kind.c_str(), list.c_str());
  }
}

}  // namespace
