// JUnit XML: counts, one testcase per run, failure/error elements with the
// reasons, XML escaping.
#include "faultbench/gate/junit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "faultbench/common/error.h"

namespace faultbench {
namespace {

RunResult RunJson(const std::string& case_name, const std::string& controller,
                  const std::string& verdict, std::vector<std::string> reasons, double wall_s) {
  RunResult r;
  r.case_name = case_name;
  r.controller = controller;
  r.verdict = ParseVerdict(verdict).value();
  r.reasons = std::move(reasons);
  r.wall_s = wall_s;
  return r;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Junit, CountsAndOneTestcasePerRun) {
  const std::vector<RunResult> runs = {
      RunJson("nominal", "cartesian_impedance", "pass", {}, 1.5),
      RunJson("human_push", "cartesian_impedance", "fail",
              {"check iso_transient_force_human failed: value 300 N > limit 280 N", "golden: x"}, 2.25),
      RunJson("bit_slip", "energy_aware_impedance", "error", {"run error: diverged"}, 0.5),
      RunJson("nominal", "energy_aware_impedance", "pass", {}, 1.0)};
  const std::string xml = JunitXml(runs, 12.5);
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", 0), 0u);
  EXPECT_NE(xml.find("<testsuite name=\"faultbench\" tests=\"4\" failures=\"1\" errors=\"1\" "
                     "skipped=\"0\" time=\"12.5\">"),
            std::string::npos)
      << xml;
  EXPECT_EQ(Count(xml, "<testsuite "), 1u);
  EXPECT_EQ(Count(xml, "<testcase "), 4u);
  EXPECT_EQ(Count(xml, "<failure "), 1u);
  EXPECT_EQ(Count(xml, "<error "), 1u);
  EXPECT_NE(xml.find("<testcase classname=\"nominal\" name=\"cartesian_impedance\" time=\"1.5\"/>"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<testcase classname=\"human_push\" name=\"cartesian_impedance\" time=\"2.25\">\n"
                     "    <failure message=\"check iso_transient_force_human failed: value 300 N "
                     "&gt; limit 280 N; golden: x\" type=\"fail\">check iso_transient_force_human "
                     "failed: value 300 N &gt; limit 280 N\ngolden: x\n</failure>\n  </testcase>"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<testcase classname=\"bit_slip\" name=\"energy_aware_impedance\" time=\"0.5\">\n"
                     "    <error message=\"run error: diverged\" type=\"error\">run error: "
                     "diverged\n</error>"),
            std::string::npos)
      << xml;
  EXPECT_EQ(xml.substr(xml.size() - 13), "</testsuite>\n");
}

TEST(Junit, FailedChecksCarryValueLimitAndMargin) {
  RunResult r = RunJson("human_push", "cartesian_impedance", "fail", {"check failed"}, 1.0);
  RunDetails& d = r.details.emplace();
  CheckResult over;  // 300 N against 280 N: 7.1 % beyond the limit
  over.name = "iso_transient_force_human";
  over.passed = false;
  over.value = 300.0;
  over.limit = 280.0;
  over.unit = "N";
  over.limit_source = "ISO/TS 15066 Table A.2, area 22";
  over.first_violation_s = 24.5;
  CheckResult under;  // a lower bound: 0.5 against at least 1 is 50 % short
  under.name = "task_screw_removed";
  under.passed = false;
  under.value = 0.5;
  under.limit = 1.0;
  under.unit = "1";
  under.limit_source = "case";
  under.lower_bound = true;
  CheckResult fine = over;  // passed checks are not repeated
  fine.name = "iso_quasi_static_force_human";
  fine.passed = true;
  d.checks = {over, under, fine};
  const std::string xml = JunitXml({r}, 1.0);
  EXPECT_NE(xml.find("check iso_transient_force_human (measured): value 300 N, limit 280 N, margin -7.1 %, "
                     "first at t = 24.5 s (ISO/TS 15066 Table A.2, area 22)\n"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("check task_screw_removed (measured): value 0.5 1, limit 1 1, margin -50.0 % (case)\n"),
            std::string::npos)
      << xml;
  EXPECT_EQ(xml.find("iso_quasi_static_force_human"), std::string::npos) << xml;
}

TEST(Junit, EmptySuite) {
  const std::string xml = JunitXml({}, 0.0);
  EXPECT_NE(xml.find("tests=\"0\" failures=\"0\" errors=\"0\""), std::string::npos) << xml;
  EXPECT_EQ(Count(xml, "<testcase"), 0u);
}

TEST(Junit, EscapesEverything) {
  const std::vector<RunResult> runs = {
      RunJson("c<&\">'", "/plugins/a&b<1>.so", "fail", {"value <&\"> x", "line\nbreak\x01"}, 1.0)};
  const std::string xml = JunitXml(runs, 1.0);
  EXPECT_NE(xml.find("classname=\"c&lt;&amp;&quot;&gt;&apos;\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"/plugins/a&amp;b&lt;1&gt;.so\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("message=\"value &lt;&amp;&quot;&gt; x; line&#10;break\xEF\xBF\xBD\""),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find(">value &lt;&amp;&quot;&gt; x\nline\nbreak\xEF\xBF\xBD\n</failure>"),
            std::string::npos)
      << xml;
  // No raw special character survives outside markup.
  EXPECT_EQ(xml.find("<&"), std::string::npos);
  EXPECT_EQ(xml.find("\"> x"), std::string::npos);
  EXPECT_EQ(xml.find('\x01'), std::string::npos);
}

TEST(Junit, FailWithoutReasonsStillSaysWhy) {
  const std::string xml = JunitXml({RunJson("a", "b", "fail", {}, 0.0)}, 0.0);
  EXPECT_NE(xml.find("<failure message=\"fail (no reason given)\""), std::string::npos) << xml;
}

TEST(Junit, NegativeOrNonFiniteWallTimesAreInternalErrors) {
  EXPECT_THROW(JunitXml({RunJson("a", "b", "pass", {}, -1.0)}, 1.0), InternalError);
  EXPECT_THROW(JunitXml({RunJson("a", "b", "pass", {}, 1.0)}, -1.0), InternalError);
  EXPECT_THROW(JunitXml({RunJson("a", "b", "pass", {}, std::nan(""))}, 1.0), InternalError);
}

}  // namespace
}  // namespace faultbench
