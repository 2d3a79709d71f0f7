// JUnit XML of a suite run, for CI systems that show test results.
#pragma once

#include <string>
#include <vector>

#include "faultbench/gate/run_result.h"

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
/// Reads each run's case, controller, verdict, reasons and wall_s.
/// `wall_s` is the suite's wall time, s. Throws InternalError if a wall
/// time (the suite's or a run's) is negative or not finite.
std::string JunitXml(const std::vector<RunResult>& runs, double wall_s);

}  // namespace faultbench
