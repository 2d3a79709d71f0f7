#include "faultbench/report/plot_file.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "faultbench/common/error.h"
#include "faultbench/gate/golden.h"

namespace faultbench {
namespace {

constexpr const char* kTag = "# faultbench plot v1";

std::vector<double> Magnitude(const Trace& trace, const std::string& prefix) {
  const size_t x = trace.ColumnIndex(prefix + "_x"), y = trace.ColumnIndex(prefix + "_y"),
               z = trace.ColumnIndex(prefix + "_z");
  std::vector<double> out(trace.num_rows());
  for (size_t r = 0; r < out.size(); ++r) {
    out[r] = std::sqrt(trace.at(r, x) * trace.at(r, x) + trace.at(r, y) * trace.at(r, y) +
                       trace.at(r, z) * trace.at(r, z));
  }
  return out;
}

void AppendNumber(std::string* out, double v) {
  char buffer[40];
  if (v == 0.0) v = 0.0;  // no "-0"
  std::snprintf(buffer, sizeof(buffer), "%.7g", v);
  *out += buffer;
}

void AppendSection(std::string* out, const char* name, size_t window_ticks,
                   const std::vector<double>& t,
                   const std::vector<std::pair<std::string, std::vector<double>>>& signals) {
  const size_t rows = t.size();
  const size_t windows = (rows + window_ticks - 1) / window_ticks;
  *out += "# section " + std::string(name) + " window_ticks=" + std::to_string(window_ticks) +
          " windows=" + std::to_string(windows) + "\nt_s";
  for (const auto& [n, v] : signals) *out += "," + n + "_min," + n + "_max";
  *out += "\n";
  for (size_t w = 0; w < windows; ++w) {
    const size_t begin = w * window_ticks, end = std::min(rows, begin + window_ticks);
    char buffer[40];
    std::snprintf(buffer, sizeof(buffer), "%.10g", t[begin]);
    *out += buffer;
    for (const auto& [n, v] : signals) {
      double lo = v[begin], hi = v[begin];
      for (size_t r = begin + 1; r < end; ++r) {
        lo = std::min(lo, v[r]);
        hi = std::max(hi, v[r]);
      }
      *out += ",";
      AppendNumber(out, lo);
      *out += ",";
      AppendNumber(out, hi);
    }
    *out += "\n";
  }
}

[[noreturn]] void Bad(const std::filesystem::path& file, size_t line, const std::string& what) {
  throw InputError(file.string() + ":" + std::to_string(line) + ": " + what);
}

}  // namespace

std::vector<std::pair<std::string, std::vector<double>>> PlotSignals(const Trace& trace) {
  std::vector<std::pair<std::string, std::vector<double>>> out;
  for (const std::string& c : trace.columns()) {
    if (c.size() > 7 && c.starts_with("f_") && c.ends_with("_peak")) {
      const std::string ch = c.substr(2, c.size() - 7);
      if (!trace.HasColumn("f_" + ch + "_x")) continue;
      out.emplace_back("f_" + ch + "_n", Magnitude(trace, "f_" + ch));
      out.emplace_back(c, trace.Column(c));
    }
  }
  if (trace.HasColumn("f_ext_x")) {
    out.emplace_back("f_ext_n", Magnitude(trace, "f_ext"));
    out.emplace_back("f_ext_z", trace.Column("f_ext_z"));
  }
  if (trace.HasColumn("f_tool_x")) out.emplace_back("f_tool_n", Magnitude(trace, "f_tool"));
  if (trace.HasColumn("e_kin_j")) {
    const std::vector<double> e_kin = trace.Column("e_kin_j");
    out.emplace_back("e_kin_j", e_kin);
    if (trace.HasColumn("ctl_u_spring_j")) {
      std::vector<double> e_total = trace.Column("ctl_u_spring_j");
      for (size_t r = 0; r < e_total.size(); ++r) e_total[r] += e_kin[r == 0 ? 0 : r - 1];
      out.emplace_back("e_total_j", std::move(e_total));
    }
  }
  for (const char* c : {"ctl_e_tank_j", "p_ctrl_w", "tcp_z", "screw_rise_m", "phase"}) {
    if (trace.HasColumn(c)) out.emplace_back(c, trace.Column(c));
  }
  return out;
}

std::string PlotFileText(const Trace& trace) {
  FB_CHECK(trace.HasColumn("t_s"), "plot file: trace has no t_s column");
  const std::vector<double> t = trace.Column("t_s");
  std::string out = std::string(kTag) + "\n";
  out.reserve(4u << 20);
  AppendSection(&out, "fine", kPlotFineWindowTicks, t, PlotSignals(trace));
  std::vector<std::pair<std::string, std::vector<double>>> golden;
  for (const std::string& s : SelectGoldenSignals(trace.columns())) {
    golden.emplace_back(s, trace.Column(s));
  }
  const auto golden_ticks = static_cast<size_t>(std::lround(kGoldenWindowS / 1e-3));
  AppendSection(&out, "golden", golden_ticks, t, golden);
  return out;
}

void WritePlotFile(const Trace& trace, const std::filesystem::path& path) {
  const std::string text = PlotFileText(trace);
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw InputError(path.string() + ": cannot write the plot file");
}

PlotData ReadPlotFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the plot file (written by `faultbench run` beside trace.csv)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  PlotData data;
  size_t pos = 0, line_no = 0;
  auto next_line = [&](std::string_view* line) {
    if (pos >= text.size()) return false;
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    *line = std::string_view(text).substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    return true;
  };
  std::string_view line;
  if (!next_line(&line) || line != kTag) {
    Bad(path, 1, "not a faultbench plot file: line 1 must be '" + std::string(kTag) + "'");
  }
  for (int s = 0; s < 2; ++s) {
    PlotSection& section = s == 0 ? data.fine : data.golden;
    const std::string name = s == 0 ? "fine" : "golden";
    const std::string prefix = "# section " + name + " window_ticks=";
    if (!next_line(&line) || !line.starts_with(prefix)) {
      Bad(path, line_no, "expected '" + prefix + "N windows=M'");
    }
    size_t windows = 0;
    {
      const std::string rest(line.substr(prefix.size()));
      unsigned long ticks = 0, count = 0;
      char tail = 0;
      if (std::sscanf(rest.c_str(), "%lu windows=%lu%c", &ticks, &count, &tail) != 2 || ticks == 0) {
        Bad(path, line_no, "bad section line '" + std::string(line) + "'");
      }
      section.window_ticks = ticks;
      windows = count;
    }
    if (!next_line(&line) || !line.starts_with("t_s")) Bad(path, line_no, "expected the header 't_s,...'");
    std::vector<std::vector<double>*> columns;
    {
      std::string_view rest = line.substr(3);
      std::vector<std::string> fields;
      while (!rest.empty()) {
        if (rest[0] != ',') Bad(path, line_no, "bad header");
        rest.remove_prefix(1);
        const size_t comma = rest.find(',');
        fields.emplace_back(rest.substr(0, comma));
        rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma);
      }
      if (fields.size() % 2 != 0) Bad(path, line_no, "header has an odd number of signal columns");
      for (size_t i = 0; i < fields.size(); i += 2) {
        const std::string& lo = fields[i];
        if (!lo.ends_with("_min") || fields[i + 1] != lo.substr(0, lo.size() - 4) + "_max") {
          Bad(path, line_no, "header column '" + lo + "' must be followed by its _max column");
        }
        const std::string n = lo.substr(0, lo.size() - 4);
        section.names.push_back(n);
        section.min[n].reserve(windows);
        section.max[n].reserve(windows);
      }
      for (const std::string& n : section.names) {
        columns.push_back(&section.min[n]);
        columns.push_back(&section.max[n]);
      }
    }
    section.t_s.reserve(windows);
    for (size_t w = 0; w < windows; ++w) {
      if (!next_line(&line)) Bad(path, line_no, "truncated: " + std::to_string(w) + " of " + std::to_string(windows) + " rows of section " + name);
      const char* p = line.data();
      const char* end = p + line.size();
      for (size_t c = 0; c <= columns.size(); ++c) {
        double v = 0.0;
        const auto [ptr, ec] = std::from_chars(p, end, v);
        if (ec != std::errc() || (ptr != end && *ptr != ',') || (c == columns.size()) != (ptr == end)) {
          Bad(path, line_no, "column " + std::to_string(c + 1) + ": bad number or wrong column count");
        }
        (c == 0 ? section.t_s : *columns[c - 1]).push_back(v);
        p = ptr + 1;
      }
    }
  }
  if (next_line(&line)) Bad(path, line_no, "extra text after the last section");
  return data;
}

}  // namespace faultbench
