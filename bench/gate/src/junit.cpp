#include "faultbench/gate/junit.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "faultbench/common/error.h"
#include "faultbench/common/format.h"

namespace faultbench {
namespace {

// XML 1.0 allows tab, LF, CR and everything from U+0020 on (we write UTF-8
// through unchanged); other control characters are not representable even
// as character references and become U+FFFD.
std::string Escape(const std::string& text, bool attribute) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      case '\n': out += attribute ? "&#10;" : "\n"; break;
      case '\r': out += "&#13;"; break;
      case '\t': out += attribute ? "&#9;" : "\t"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          out += "\xEF\xBF\xBD";
        } else {
          out += ch;
        }
    }
  }
  return out;
}

// Margin of a check in % of its limit: (limit - value) / limit for an upper
// bound, (value - limit) / limit for a lower bound; "n/a" for a zero limit.
std::string CheckMarginText(const CheckResult& c) {
  if (c.limit == 0.0 || !std::isfinite(c.limit) || !std::isfinite(c.value)) return "n/a";
  const double margin = (c.lower_bound ? c.value - c.limit : c.limit - c.value) / std::abs(c.limit);
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%+.1f %%", 100.0 * margin);
  return buffer;
}

std::string Seconds(double s) {
  FB_CHECK(std::isfinite(s) && s >= 0.0, "wall time = " << s << " s: must be finite and >= 0");
  return FormatNumber(s);
}

}  // namespace

std::string JunitXml(const std::vector<RunResult>& runs, double wall_s) {
  int failures = 0, errors = 0;
  for (const RunResult& r : runs) {
    failures += r.verdict == Verdict::kFail ? 1 : 0;
    errors += r.verdict == Verdict::kError ? 1 : 0;
  }
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<testsuite name=\"faultbench\" tests=\"" << runs.size() << "\" failures=\"" << failures
      << "\" errors=\"" << errors << "\" skipped=\"0\" time=\"" << Seconds(wall_s) << "\">\n";
  for (const RunResult& r : runs) {
    xml << "  <testcase classname=\"" << Escape(r.case_name, true) << "\" name=\""
        << Escape(r.controller, true) << "\" time=\"" << Seconds(r.wall_s) << "\"";
    if (r.verdict == Verdict::kPass) {
      xml << "/>\n";
      continue;
    }
    std::string message, text;
    for (const std::string& reason : r.reasons) {
      message += (message.empty() ? "" : "; ") + reason;
      text += reason + "\n";
    }
    // Every failed check once more with its numbers: value, limit, margin
    // (how far inside the limit, in % of the limit; negative = violated).
    if (r.details) {
      for (const CheckResult& c : r.details->checks) {
        if (c.passed) continue;
        text += "check " + c.name + " (" + CheckBasisName(c.basis) + "): value " +
                FormatNumber(c.value) + " " + c.unit +
                ", limit " + FormatNumber(c.limit) + " " + c.unit + ", margin " +
                CheckMarginText(c) + (c.first_violation_s
                                          ? ", first at t = " + FormatNumber(*c.first_violation_s) + " s"
                                          : std::string()) +
                " (" + c.limit_source + ")\n";
      }
    }
    const std::string verdict = VerdictName(r.verdict);
    if (message.empty()) message = verdict + " (no reason given)";
    const char* tag = r.verdict == Verdict::kFail ? "failure" : "error";
    xml << ">\n    <" << tag << " message=\"" << Escape(message, true) << "\" type=\"" << verdict
        << "\">" << Escape(text, false) << "</" << tag << ">\n  </testcase>\n";
  }
  xml << "</testsuite>\n";
  return xml.str();
}

}  // namespace faultbench
