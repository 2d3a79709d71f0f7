#include "faultbench/gate/junit.h"

#include <cmath>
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

std::string Seconds(double s) {
  FB_CHECK(std::isfinite(s) && s >= 0.0, "wall time = " << s << " s: must be finite and >= 0");
  return FormatNumber(s);
}

struct Run {
  std::string case_name, controller, verdict;
  std::vector<std::string> reasons;
  double wall_s = 0.0;
};

Run ReadRun(const nlohmann::json& run, size_t index) {
  const std::string where = "junit: run " + std::to_string(index);
  FB_CHECK(run.is_object(), where << " must be an object, got " << run.dump());
  const auto str = [&](const char* key) {
    FB_CHECK(run.contains(key) && run.at(key).is_string(),
             where << ": \"" << key << "\" must be a string");
    return run.at(key).get<std::string>();
  };
  Run r;
  r.case_name = str("case");
  r.controller = str("controller");
  r.verdict = str("verdict");
  FB_CHECK(r.verdict == "pass" || r.verdict == "fail" || r.verdict == "error",
           where << ": verdict \"" << r.verdict << "\" must be pass, fail or error");
  FB_CHECK(run.contains("reasons") && run.at("reasons").is_array(),
           where << ": \"reasons\" must be an array of strings");
  for (const nlohmann::json& reason : run.at("reasons")) {
    FB_CHECK(reason.is_string(), where << ": \"reasons\" must be an array of strings");
    r.reasons.push_back(reason.get<std::string>());
  }
  FB_CHECK(run.contains("wall_s") && run.at("wall_s").is_number(),
           where << ": \"wall_s\" must be a number");
  r.wall_s = run.at("wall_s").get<double>();
  return r;
}

}  // namespace

std::string JunitXml(const std::vector<nlohmann::json>& runs, double wall_s) {
  std::vector<Run> parsed;
  int failures = 0, errors = 0;
  for (size_t i = 0; i < runs.size(); ++i) {
    parsed.push_back(ReadRun(runs[i], i));
    failures += parsed.back().verdict == "fail" ? 1 : 0;
    errors += parsed.back().verdict == "error" ? 1 : 0;
  }
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<testsuite name=\"faultbench\" tests=\"" << parsed.size() << "\" failures=\"" << failures
      << "\" errors=\"" << errors << "\" skipped=\"0\" time=\"" << Seconds(wall_s) << "\">\n";
  for (const Run& r : parsed) {
    xml << "  <testcase classname=\"" << Escape(r.case_name, true) << "\" name=\""
        << Escape(r.controller, true) << "\" time=\"" << Seconds(r.wall_s) << "\"";
    if (r.verdict == "pass") {
      xml << "/>\n";
      continue;
    }
    std::string message, text;
    for (const std::string& reason : r.reasons) {
      message += (message.empty() ? "" : "; ") + reason;
      text += reason + "\n";
    }
    if (message.empty()) message = r.verdict == "fail" ? "fail (no reason given)" : "error (no reason given)";
    const char* tag = r.verdict == "fail" ? "failure" : "error";
    xml << ">\n    <" << tag << " message=\"" << Escape(message, true) << "\" type=\"" << r.verdict
        << "\">" << Escape(text, false) << "</" << tag << ">\n  </testcase>\n";
  }
  xml << "</testsuite>\n";
  return xml.str();
}

}  // namespace faultbench
