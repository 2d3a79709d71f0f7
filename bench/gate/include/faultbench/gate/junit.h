// JUnit XML of a suite run, for CI systems that show test results.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace faultbench {

/// One <testsuite name="faultbench" tests=N failures=F errors=E skipped="0"
/// time=wall_s> with one <testcase classname="<case>" name="<controller>"
/// time="<run wall_s>"> per run, in the given order. A "fail" run gets a
/// <failure message="reason; reason; ..."> with one reason per line as its
/// text (the failing checks and golden failures), an "error" run an
/// <error message="..."> likewise; a "pass" run nothing. Every text and
/// attribute is XML-escaped (& < > " '; characters XML 1.0 cannot carry
/// become U+FFFD; line breaks in attributes become &#10;).
///
/// Each run is a JSON object with "case" (string), "controller" (string),
/// "verdict" ("pass", "fail" or "error"), "reasons" (array of strings) and
/// "wall_s" (number >= 0, s). `wall_s` is the suite's wall time, s. Throws
/// InternalError naming the run and key if a run lacks one of them or has
/// the wrong type or an unknown verdict (the records are the bench's own).
std::string JunitXml(const std::vector<nlohmann::json>& runs, double wall_s);

}  // namespace faultbench
