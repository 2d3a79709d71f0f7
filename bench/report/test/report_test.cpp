// Unit tests of the report layer on synthetic output folders (no physics).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "faultbench/common/error.h"
#include "faultbench/common/sha256.h"
#include "faultbench/gate/golden.h"
#include "faultbench/gate/safety.h"
#include "faultbench/report/manifest.h"
#include "faultbench/report/plot_file.h"
#include "faultbench/report/report.h"
#include "faultbench/report/svg.h"
#include "scratch_dir.h"

namespace faultbench {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
void WriteAll(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// A 2 s run at 1 kHz: a palm contact from 0.5 s with a one-tick spike of
// `spike_n` at t = 1.234 s.
Trace SyntheticTrace(double spike_n) {
  Trace t({"t_s", "phase", "f_human_x", "f_human_y", "f_human_z", "f_human_peak", "f_ext_x",
           "f_ext_y", "f_ext_z", "e_kin_j", "ctl_u_spring_j", "p_ctrl_w", "tcp_z", "screw_rise_m"});
  for (int k = 0; k < 2000; ++k) {
    auto row = t.AppendRow();
    const double time = k * 1e-3;
    const double f = time > 0.5 ? 20.0 + 5.0 * std::sin(time) : 0.0;
    row[0] = time;
    row[1] = time < 1.0 ? 0 : 4;
    row[2] = f;
    row[5] = k == 1234 ? spike_n : f;
    row[8] = 0.8 * f;
    row[9] = 0.01 * time;
    row[10] = 0.02;
    row[11] = 0.1 * std::cos(time);
    row[12] = 0.3 - 0.01 * time;
    row[13] = 0.001 * time;
  }
  return t;
}

nlohmann::json Check(const std::string& name, bool passed, double value, double limit,
                     const std::string& unit, nlohmann::json first) {
  return {{"name", name},   {"passed", passed}, {"value", value}, {"limit", limit},
          {"unit", unit},   {"limit_source", "ISO/TS 15066 Table A.2, area 22 (Hands and fingers: Palm, dominant)"},
          {"first_violation_s", first}, {"detail", "max at t = 1.234 s"}, {"lower_bound", false},
          {"basis", "measured"}};
}

// Writes a finished output folder with one run human_push/ctrl that fails
// its transient force check and its golden (the golden was made from a
// trace without the spike).
struct Folder {
  fs::path root, out, golden_file;
  Folder() {
    root = fs::temp_directory_path() / ("fb_report_test_" + std::to_string(::getpid()));
    fs::remove_all(root);
    out = root / "out";
    fs::create_directories(out / "human_push" / "ctrl");
    setenv("FAULTBENCH_DATA_DIR", FAULTBENCH_SOURCE_DIR, 1);
    const Trace trace = SyntheticTrace(300.0);
    trace.WriteCsv(out / "human_push" / "ctrl" / "trace.csv");
    const std::string sha = trace.Fingerprint();
    WritePlotFile(trace, PlotFocus{{1.234}, true}, out / "human_push" / "ctrl" / "plot.csv");
    GoldenMetadata meta;
    meta.case_name = "human_push";
    meta.controller = "ctrl";
    meta.case_sha256 = Sha256Hex(ReadAll(fs::path(FAULTBENCH_SOURCE_DIR) / "faults/cases/human_push.json"));
    meta.controller_params_sha256 = Sha256Hex("{}");
    golden_file = root / "golden" / "human_push" / "ctrl.golden";
    WriteGolden(golden_file, MakeGolden(SyntheticTrace(25.0), nlohmann::json::object(), meta,
                                        nlohmann::json::object()));
    nlohmann::json run = {
        {"case", "human_push"}, {"controller", "ctrl"}, {"status", "completed"}, {"message", ""},
        {"violation", nullptr}, {"duration_s", 2.0}, {"simulated_s", 2.0}, {"wall_s", 0.1},
        {"trace", "trace.csv"}, {"trace_mode", "all"}, {"trace_not_written", nullptr},
        {"plot", "plot.csv"}, {"plot_mode", "all"}, {"plot_not_written", nullptr},
        {"trace_sha256", sha},
        {"events", {{"engage_start_s", 0.5}, {"unscrew_start_s", nullptr}, {"contact_loss_s", nullptr},
                    {"screw_end_s", nullptr}, {"release_s", nullptr}, {"interaction_start_s", 1.0}}},
        {"faults", {{{"fired_at_s", 1.2}}}},
        {"event_metrics",
         {{{"kind", "task"}, {"name", "interaction_start"}, {"label", nullptr}, {"fault_index", nullptr},
           {"time_s", 1.0}, {"until_s", 1.2}, {"impact_force_n", 0.0}, {"impact_f_ext_n", 0.0},
           {"peak_human_force_n", 0.0}},
          {{"kind", "fault"}, {"name", "human_push"}, {"label", "palm"}, {"fault_index", 0},
           {"time_s", 1.2}, {"until_s", nullptr}, {"impact_force_n", 12.5}, {"impact_f_ext_n", 11.25},
           {"peak_human_force_n", 300.0}}}},
        {"metrics", {{"peak_human_force_n", 300.0}}},
        {"checks", {Check("iso_transient_force_human", false, 300.0, 280.0, "N", 1.234),
                    Check("iso_quasi_static_force_human", true, 25.0, 140.0, "N", nullptr),
                    Check("iso_quasi_static_pressure_human", true, 4.0, 260.0, "N/cm^2", nullptr)}},
        {"notes", {"iso_transfer_energy_human not checked: no limit"}},
        {"golden", {{"pass", false}, {"file", golden_file.string()}, {"provenance", "p"},
                    {"failures", {"f_human_peak: leaves its band first at t = 1.225 s; largest deviation 275 N"}}}},
        {"verdict", "fail"},
        {"reasons", {"iso_transient_force_human: 300 N > 280 N at t = 1.234 s"}},
        {"expected_failures", nlohmann::json::array()}};
    WriteAll(out / "human_push" / "ctrl" / "summary.json", run.dump(2));
    nlohmann::json suite = {{"faultbench_version", "0.1.0"}, {"git_commit", "abc"}, {"bullet_version", "3.24"},
                            {"compiler", "GNU"}, {"iso_table", std::string(FAULTBENCH_SOURCE_DIR) + "/bench/data/iso_ts_15066.json"},
                            {"iso_edition_note", "secondary sources"}, {"golden_dir", (root / "golden").string()},
                            {"blessed", false}, {"jobs", 1}, {"wall_s", 0.2}, {"control_dt_s", 0.001},
                            {"physics_substeps", 2}, {"interrupted", false}, {"runs", {run}}};
    WriteAll(out / "summary.json", suite.dump(2));
  }
  ~Folder() { fs::remove_all(root); }
  // As a run under --trace failed that passed would leave it: no trace.csv,
  // its summaries saying why.
  void MakeLean() {
    fs::remove(out / "human_push" / "ctrl" / "trace.csv");
    for (const fs::path& file : {out / "summary.json", out / "human_push" / "ctrl" / "summary.json"}) {
      nlohmann::json j = nlohmann::json::parse(ReadAll(file));
      nlohmann::json& run = j.contains("runs") ? j["runs"][0] : j;
      run["trace"] = nullptr;
      run["trace_mode"] = "failed";
      run["trace_not_written"] = "--trace failed (the default): the run passed";
      WriteAll(file, j.dump(2));
    }
  }
  ReportResult Render(long long date = 1700000000) const {
    ReportOptions o;
    o.out = out;
    o.contact_area_cm2 = {{"human", 6.0}};
    o.date_epoch_s = date;
    return WriteReport(o);
  }
};

TEST(Decimation, ASingleSampleSpikeSurvivesEveryColumnCount) {
  std::vector<double> t, v;
  for (int i = 0; i < 40000; ++i) {
    t.push_back(i * 1e-3);
    v.push_back(i == 23456 ? 100.0 : std::sin(i * 1e-3));
  }
  for (int columns : {7, 100, 686, 1000}) {
    const ColumnEnvelope e = DecimateMinMax(t, v, v, 0.0, 40.0, columns);
    // Oracle: the spike's column by direct arithmetic.
    const auto c = static_cast<size_t>(23.456 / 40.0 * columns);
    EXPECT_EQ(e.hi[c], 100.0) << columns;
    double others = -1e9;
    for (size_t i = 0; i < e.hi.size(); ++i) {
      if (i != c) others = std::max(others, e.hi[i]);
    }
    EXPECT_LE(others, 1.0) << columns;
  }
}

TEST(Decimation, TheSvgPathReachesTheSpike) {
  std::vector<double> t, v;
  for (int i = 0; i < 40000; ++i) {
    t.push_back(i * 1e-3);
    v.push_back(i == 23456 ? 100.0 : 0.0);
  }
  SvgPlot plot;
  plot.t1_s = 40.0;
  plot.y_min = 0.0;
  plot.y_max = 100.0;
  plot.series.push_back({"x", "#000", &t, &v, &v});
  const std::string svg = plot.Render();
  // The plot area is y = 26 (top, value 100) to height - 34 (value 0).
  // The series path (found by hand: libstdc++'s recursive std::regex
  // overflows the stack on a path this long under AddressSanitizer).
  const std::string open = "<path d=\"", close = "\" fill=\"none\"";
  size_t at = 0, end = std::string::npos;
  while ((at = svg.find(open, at)) != std::string::npos) {
    at += open.size();
    end = svg.find('"', at);
    ASSERT_NE(end, std::string::npos);
    if (svg.compare(end, close.size(), close) == 0) break;
  }
  ASSERT_NE(at, std::string::npos) << "no series path";
  const std::string d = svg.substr(at, end - at);
  EXPECT_NE(d.find(",26.0"), std::string::npos) << d;
}

// Index of the plot-section window that starts at `t_s` (-1 if none).
long WindowAt(const PlotSection& p, double t_s) {
  for (size_t i = 0; i < p.t_s.size(); ++i) {
    if (std::abs(p.t_s[i] - t_s) < 1e-9) return static_cast<long>(i);
  }
  return -1;
}

TEST(PlotFile, RoundTripKeepsTheEnvelopeOfEachWindow) {
  const Trace trace = SyntheticTrace(300.0);
  const testing::ScratchDir dir("plot_roundtrip");
  const fs::path file = dir / "plot.csv";
  WritePlotFile(trace, PlotFocus{{1.234}, true}, file);
  const PlotData p = ReadPlotFile(file);
  fs::remove(file);
  EXPECT_EQ(p.plot.window_ticks, 0u);  // windows vary
  // The windows tile the run: each starts where the one before ended.
  size_t ticks = 0;
  for (size_t i = 0; i < p.plot.t_s.size(); ++i) {
    EXPECT_NEAR(p.plot.t_s[i], ticks * 1e-3, 1e-9) << i;
    ticks += p.plot.ticks[i];
  }
  EXPECT_EQ(ticks, 2000u);
  // Fine (5 ms) around the focus: the window of ticks 1230..1234 holds the spike.
  const long spike = WindowAt(p.plot, 1.230);
  ASSERT_GE(spike, 0);
  EXPECT_EQ(p.plot.ticks[spike], kPlotFineWindowTicks);
  EXPECT_EQ(p.plot.max.at("f_human_peak")[spike], 300.0);
  EXPECT_NEAR(p.plot.min.at("f_human_peak")[spike], 20.0 + 5.0 * std::sin(1.230), 1e-5);
  // Coarse (25 ms) far from every focus time (1.234 s; the signals' extremes
  // at 0, 1.0 (phase), 1.571 (sin) and 1.999 s): 0.4 s and 0.5 s. The contact starts
  // after 0.5 s: max over ticks 500..524 is the force at 0.524 s.
  for (const double t : {0.4, 0.5}) {
    const long w = WindowAt(p.plot, t);
    ASSERT_GE(w, 0) << t;
    EXPECT_EQ(p.plot.ticks[w], kPlotCoarseWindowTicks) << t;
  }
  EXPECT_EQ(p.plot.max.at("f_human_peak")[WindowAt(p.plot, 0.4)], 0.0);
  EXPECT_EQ(p.plot.min.at("f_human_peak")[WindowAt(p.plot, 0.5)], 0.0);
  EXPECT_NEAR(p.plot.max.at("f_human_peak")[WindowAt(p.plot, 0.5)], 20.0 + 5.0 * std::sin(0.524), 1e-5);
  // Fine within 0.3 s of a focus time, not beyond: after the extremes at
  // t = 0, the 25 ms window that holds 0.3 s is fine, the next is not.
  EXPECT_GE(WindowAt(p.plot, 0.295), 0);
  EXPECT_LT(WindowAt(p.plot, 0.330), 0);
  EXPECT_GE(WindowAt(p.plot, 0.325), 0);
  // e_total = e_kin(k-1) + u_spring(k), at 0.05 s (fine: the extremes at 0).
  const long w50 = WindowAt(p.plot, 0.050);
  ASSERT_GE(w50, 0);
  EXPECT_NEAR(p.plot.max.at("e_total_j")[w50], 0.01 * 0.053 + 0.02, 1e-7);
  EXPECT_EQ(p.golden.window_ticks, 25u);
  EXPECT_EQ(p.golden.max.at("f_human_peak")[49], 300.0);
}

TEST(PlotFile, APassingRunKeepsOnlyTheGoldenSignalTheReportDraws) {
  const std::string all = PlotFileText(SyntheticTrace(300.0), PlotFocus{{}, true});
  const std::string lean = PlotFileText(SyntheticTrace(300.0), PlotFocus{{}, false});
  const testing::ScratchDir dir("plot_lean");
  const fs::path file = dir / "plot.csv";
  WriteAll(file, lean);
  const PlotData p = ReadPlotFile(file);
  fs::remove(file);
  EXPECT_EQ(p.golden.names, std::vector<std::string>{"f_ext_z"});
  EXPECT_LT(lean.size(), all.size());
  // The plot section does not depend on it.
  EXPECT_EQ(lean.substr(0, lean.find("# section golden")), all.substr(0, all.find("# section golden")));
}

TEST(PlotFile, FocusOfAJudgedRunIsItsEventsFaultsAndChecks) {
  RunResult r;
  RunDetails& d = r.details.emplace();
  d.events.engage_start_s = 0.5;
  d.events.contact_loss_s = 9.5;
  d.fault_fired_at_s = {9.25, std::nullopt};
  d.faults = {{"bit_slip", "/faults/0", "slip"}, {"human_push", "/faults/1", ""}};
  CheckResult c;
  c.name = "iso_transient_force_human";
  c.first_violation_s = 22.5;
  c.detail = "largest force 300 N at t = 22.625 s";
  d.checks = {c};
  CheckResult quiet;
  quiet.name = "energy_total";
  quiet.detail = "no time here";
  d.checks.push_back(quiet);
  d.golden.emplace().comparison.pass = true;
  PlotFocus f = PlotFocusOf(r);
  EXPECT_EQ(f.times_s, (std::vector<double>{0.5, 9.5, 9.25, 22.5, 22.625}));
  EXPECT_FALSE(f.all_golden_signals);
  d.golden->comparison.pass = false;
  EXPECT_TRUE(PlotFocusOf(r).all_golden_signals);
  d.golden->blessed = true;
  EXPECT_FALSE(PlotFocusOf(r).all_golden_signals);
  EXPECT_TRUE(PlotFocusOf(RunResult{}).times_s.empty());
  EXPECT_EQ(TimeInDetail("max 3 N at t = 1.5 s, then at t = 2.25 s"), 2.25);
  EXPECT_FALSE(TimeInDetail("at t = soon").has_value());
}

TEST(PlotFile, WindowsThatDoNotFollowOrHaveNoTicksAreRejected) {
  const testing::ScratchDir dir("plot_ticks");
  const fs::path file = dir / "plot.csv";
  const std::string good = PlotFileText(SyntheticTrace(1.0), PlotFocus{});
  // Line 4 is the first window "0,5,...", line 5 the second "0.005,5,...".
  const size_t l4 = good.find('\n', good.find('\n', good.find('\n') + 1) + 1) + 1;
  const size_t l5 = good.find('\n', l4) + 1;
  std::string text = good;
  text.replace(l4, good.find(',', l4) - l4 + 2, "0,0");
  WriteAll(file, text);
  try {
    ReadPlotFile(file);
    FAIL() << "accepted 0 ticks";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ":4: column 2: ticks 0 must be a whole number >= 1");
  }
  text = good;
  text.replace(l5, good.find(',', l5) - l5, "0");
  WriteAll(file, text);
  try {
    ReadPlotFile(file);
    FAIL() << "accepted a window starting where the one before did";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() + ":5: column 1: window start 0 s does not follow the previous window's");
  }
  fs::remove(file);
}

// A column that is the same in every window is written once, in the
// header; read back, every window has it. Oracle: the envelopes computed
// here from the trace, and the same file with the constants spelled out in
// every row (the v2 layout), read to the same data.
TEST(PlotFile, ConstantColumnsAreWrittenOnceAndReadIntoEveryWindow) {
  const Trace trace = SyntheticTrace(300.0);
  const std::string text = PlotFileText(trace, PlotFocus{{}, true});
  const size_t header_start = text.find('\n', text.find('\n') + 1) + 1;
  const std::string header = text.substr(header_start, text.find('\n', header_start) - header_start);
  // f_human_y/z are 0 throughout (|f_human| is not: f_human_x is the force),
  // ctl_u_spring_j is 0.02: e_total_j's min is not constant (e_kin rises).
  EXPECT_EQ(header.find("f_human_n_min"), header.find("f_human_n_min,"));
  EXPECT_EQ(header.find("e_total_j_min="), std::string::npos) << header;
  EXPECT_EQ(header.find("f_human_n_min="), std::string::npos) << header;
  const testing::ScratchDir dir("plot_constants");
  // A trace with a column that is 0 and one that is 7.5 in every row.
  Trace flat({"t_s", "f_human_x", "f_human_y", "f_human_z", "f_human_peak", "tcp_z", "phase"});
  for (int k = 0; k < 1000; ++k) {
    auto row = flat.AppendRow();
    row[0] = k * 1e-3;
    row[1] = k == 400 ? 12.0 : 0.0;
    row[4] = k == 400 ? 12.0 : 0.0;
    row[5] = 7.5;
    row[6] = k < 500 ? 1 : 2;
  }
  const std::string flat_text = PlotFileText(flat, PlotFocus{});
  EXPECT_NE(flat_text.find(",tcp_z_min=7.5,tcp_z_max=7.5,"), std::string::npos) << flat_text.substr(0, 300);
  EXPECT_EQ(flat_text.find("f_human_peak_max="), std::string::npos);
  EXPECT_NE(flat_text.find("f_human_peak_min=0,"), std::string::npos) << flat_text.substr(0, 300);
  WriteAll(dir / "v3.csv", flat_text);
  const PlotData p = ReadPlotFile(dir / "v3.csv");
  ASSERT_EQ(p.plot.names, (std::vector<std::string>{"f_human_n", "f_human_peak", "tcp_z", "phase"}));
  const size_t windows = p.plot.t_s.size();
  ASSERT_GT(windows, 40u);
  EXPECT_EQ(p.plot.min.at("tcp_z"), std::vector<double>(windows, 7.5));
  EXPECT_EQ(p.plot.max.at("tcp_z"), std::vector<double>(windows, 7.5));
  EXPECT_EQ(p.plot.min.at("f_human_peak"), std::vector<double>(windows, 0.0));
  // The varying columns against the trace, window by window.
  size_t begin = 0;
  for (size_t w = 0; w < windows; ++w) {
    double hi = 0.0, phase_lo = 9.0;
    for (size_t r = begin; r < begin + p.plot.ticks[w]; ++r) {
      hi = std::max(hi, flat.at(r, 4));
      phase_lo = std::min(phase_lo, flat.at(r, 6));
    }
    EXPECT_EQ(p.plot.max.at("f_human_peak")[w], hi) << w;
    EXPECT_EQ(p.plot.min.at("phase")[w], phase_lo) << w;
    begin += p.plot.ticks[w];
  }
  EXPECT_EQ(begin, 1000u);
  // The same data in the v2 layout: every value in every row.
  std::string v2 = "# faultbench plot v2\n# section plot windows=" + std::to_string(windows) +
                   "\nt_s,ticks,f_human_n_min,f_human_n_max,f_human_peak_min,f_human_peak_max,"
                   "tcp_z_min,tcp_z_max,phase_min,phase_max\n";
  for (size_t w = 0; w < windows; ++w) {
    char row[256];
    std::snprintf(row, sizeof(row), "%.10g,%zu,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g\n", p.plot.t_s[w],
                  p.plot.ticks[w], p.plot.min.at("f_human_n")[w], p.plot.max.at("f_human_n")[w],
                  p.plot.min.at("f_human_peak")[w], p.plot.max.at("f_human_peak")[w], p.plot.min.at("tcp_z")[w],
                  p.plot.max.at("tcp_z")[w], p.plot.min.at("phase")[w], p.plot.max.at("phase")[w]);
    v2 += row;
  }
  v2 += flat_text.substr(flat_text.find("# section golden"));
  WriteAll(dir / "v2.csv", v2);
  const PlotData q = ReadPlotFile(dir / "v2.csv");
  EXPECT_EQ(q.plot.names, p.plot.names);
  EXPECT_EQ(q.plot.t_s, p.plot.t_s);
  for (const std::string& n : p.plot.names) {
    EXPECT_EQ(q.plot.min.at(n), p.plot.min.at(n)) << n;
    EXPECT_EQ(q.plot.max.at(n), p.plot.max.at(n)) << n;
  }
  // A bad constant, a signal twice.
  std::string bad = flat_text;
  bad.replace(bad.find("tcp_z_min=7.5"), 13, "tcp_z_min=7x5");
  WriteAll(dir / "bad.csv", bad);
  try {
    ReadPlotFile(dir / "bad.csv");
    FAIL() << "accepted a bad constant";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "bad.csv").string() + ":3: header column 'tcp_z_min=7x5': bad constant value");
  }
  bad = flat_text;
  bad.replace(bad.find("tcp_z_min=7.5,tcp_z_max=7.5"), 27, "phase_min=7.5,phase_max=7.5");
  WriteAll(dir / "twice.csv", bad);
  try {
    ReadPlotFile(dir / "twice.csv");
    FAIL() << "accepted a signal twice";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "twice.csv").string() + ":3: signal 'phase' is in the header twice");
  }
}

TEST(PlotFile, ABadNumberIsReportedWithFileAndLine) {
  const fs::path file = fs::temp_directory_path() / "fb_plot_bad.csv";
  std::string text = PlotFileText(SyntheticTrace(1.0), PlotFocus{});
  const size_t third = text.find('\n', text.find('\n', text.find('\n') + 1) + 1);
  text.replace(third + 1, 1, "x");
  WriteAll(file, text);
  try {
    ReadPlotFile(file);
    FAIL() << "accepted a bad number";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ":4: column 1: bad number or wrong column count");
  }
  WriteAll(file, "# something else\n");
  try {
    ReadPlotFile(file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":1: not a faultbench plot file"), std::string::npos) << e.what();
  }
  fs::remove(file);
}

TEST(Report, TwoRenderingsWithTheSameDateAreByteIdentical) {
  Folder f;
  f.Render();
  const std::string a = ReadAll(f.out / "report.html"), ma = ReadAll(f.out / "summary.md");
  f.Render();
  EXPECT_EQ(a, ReadAll(f.out / "report.html"));
  EXPECT_EQ(ma, ReadAll(f.out / "summary.md"));
  f.Render(1700000000 + 86400);
  const std::string c = ReadAll(f.out / "report.html");
  EXPECT_NE(a, c);
  EXPECT_NE(c.find("2023-11-15"), std::string::npos);
  EXPECT_NE(a.find("2023-11-14 22:13:20 UTC"), std::string::npos);
}

TEST(Report, AFailingRunShowsItsDecidingWindowAndFirstOutOfBandSignal) {
  Folder f;
  const ReportResult r = f.Render();
  const std::string html = ReadAll(r.html);
  EXPECT_NE(html.find("class=\"plot-decider\" data-check=\"iso_transient_force_human\""), std::string::npos);
  EXPECT_NE(html.find("deciding sample: 300 N at t = 1.234 s"), std::string::npos);
  EXPECT_NE(html.find("class=\"plot-golden\" data-signal=\"f_human_peak\""), std::string::npos);
  EXPECT_NE(html.find("first out of band t = 1.225 s"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"run\" data-run=\"human_push/ctrl\">"), std::string::npos);
  // The calculation trace names each check with its basis.
  EXPECT_NE(html.find("<tr><td>iso_transient_force_human (measured)</td>"), std::string::npos);
  // The contact table has a quasi-static pressure column, filled per channel.
  EXPECT_NE(html.find("<th>quasi-static force</th><th>quasi-static pressure</th>"), std::string::npos);
  EXPECT_NE(html.find(">4 N/cm^2<br><small>limit 260"), std::string::npos);
  // The impacts per event: each fault and task event with its window.
  EXPECT_NE(html.find("<h3>Impacts per event</h3>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>task: interaction_start</td><td>1 s</td><td>1.2 s</td><td>0 N</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr><td>fault: human_push (fault 1) <code>palm</code></td><td>1.2 s</td>"
                      "<td>end of run</td><td>12.5 N</td><td>11.25 N</td><td>300 N</td></tr>"),
            std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));  // no other URL
  const std::string md = ReadAll(r.markdown);
  EXPECT_NE(md.find("- **human_push/ctrl** (fail): iso_transient_force_human: 300 N > 280 N"), std::string::npos) << md;
  EXPECT_EQ(md.find("<svg"), std::string::npos);
}

TEST(Verify, PassesFreshAndNamesTheFileAfterOneChangedByte) {
  Folder f;
  f.Render();
  VerifyResult v = VerifyOutput(f.out);
  EXPECT_TRUE(v.problems.empty()) << v.problems.front();
  EXPECT_TRUE(v.traces_not_written.empty());
  EXPECT_GE(v.files_checked, 8u);
  for (const fs::path& file : {f.out / "human_push/ctrl/trace.csv", f.golden_file, f.out / "summary.json"}) {
    const std::string original = ReadAll(file);
    std::string changed = original;
    changed[changed.size() / 2] ^= 1;
    WriteAll(file, changed);
    v = VerifyOutput(f.out);
    ASSERT_EQ(v.problems.size(), 1u) << file;
    EXPECT_EQ(v.problems[0].rfind(file.string() + ": SHA-256 mismatch (manifest.sha256 ", 0), 0u) << v.problems[0];
    WriteAll(file, original);
    EXPECT_TRUE(VerifyOutput(f.out).problems.empty());
  }
  fs::remove(f.out / "human_push/ctrl/plot.csv");
  v = VerifyOutput(f.out);
  ASSERT_EQ(v.problems.size(), 1u);
  EXPECT_EQ(v.problems[0], (f.out / "human_push/ctrl/plot.csv").string() + ": missing (listed in manifest.sha256)");
}

TEST(Report, ALeanFolderIsRenderedFromItsPlotFileAndVerifiedWithoutTheTrace) {
  Folder f;
  f.MakeLean();
  const std::string html = ReadAll(f.Render().html);
  EXPECT_NE(html.find("No full-rate trace: --trace failed (the default): the run passed. "), std::string::npos);
  EXPECT_NE(html.find("class=\"plot-decider\" data-check=\"iso_transient_force_human\""), std::string::npos);
  EXPECT_NE(html.find("class=\"plot-golden\" data-signal=\"f_human_peak\""), std::string::npos);
  const std::string manifest = ReadAll(f.out / "manifest.sha256");
  EXPECT_EQ(manifest.find("trace.csv"), std::string::npos) << manifest;
  const VerifyResult v = VerifyOutput(f.out);
  EXPECT_TRUE(v.problems.empty()) << v.problems.front();
  EXPECT_EQ(v.traces_not_written,
            std::vector<std::string>{"human_push/ctrl: --trace failed (the default): the run passed"});
}

TEST(Verify, AChangedReportIsNamed) {
  Folder f;
  f.Render();
  WriteAll(f.out / "summary.md", ReadAll(f.out / "summary.md") + " ");
  const VerifyResult v = VerifyOutput(f.out);
  ASSERT_EQ(v.problems.size(), 1u);
  EXPECT_EQ(v.problems[0].rfind((f.out / "summary.md").string() + ": SHA-256 mismatch (report.sha256 ", 0), 0u);
}

TEST(SummaryReader, AMissingFieldNamesFileAndPointer) {
  Folder f;
  nlohmann::json s = nlohmann::json::parse(ReadAll(f.out / "summary.json"));
  s["runs"][0]["checks"][1].erase("limit");
  WriteAll(f.out / "summary.json", s.dump());
  try {
    f.Render();
    FAIL() << "rendered an incomplete summary";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (f.out / "summary.json").string() +
                                         ": /runs/0/checks/1/limit: missing (the report needs it)");
  }
  s["runs"][0]["checks"][1]["limit"] = "140";
  WriteAll(f.out / "summary.json", s.dump());
  try {
    f.Render();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (f.out / "summary.json").string() +
                                         ": /runs/0/checks/1/limit = \"140\": must be a number or null");
  }
  s["runs"][0]["checks"][1]["limit"] = 140;
  s["runs"][0]["checks"][1]["basis"] = "guessed";
  WriteAll(f.out / "summary.json", s.dump());
  try {
    f.Render();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              (f.out / "summary.json").string() +
                  ": /runs/0/checks/1/basis = \"guessed\": must be measured, reported or mixed");
  }
}

// The writer (CheckResult::ToJson) writes a value that is not finite as
// null; the report's reader of summary.json takes it back as NaN and shows
// it as "nan" (the gate's reader, RunResult::FromJson: run_result_test
// RunResult.RoundTripsThroughJson).
TEST(SummaryReader, ANonFiniteCheckValueWrittenAsNullRoundTrips) {
  Folder f;
  CheckResult c{"iso_quasi_static_force_human", false, std::numeric_limits<double>::infinity(),
                140.0, "N", "ISO/TS 15066 Table A.2", 1.5, "diverged", false};
  const nlohmann::json written = c.ToJson();
  ASSERT_TRUE(written.at("value").is_null());
  nlohmann::json run = nlohmann::json::parse(ReadAll(f.out / "human_push/ctrl/summary.json"));
  run["checks"][1] = written;
  WriteAll(f.out / "human_push/ctrl/summary.json", run.dump(2));
  nlohmann::json s = nlohmann::json::parse(ReadAll(f.out / "summary.json"));
  s["runs"][0]["checks"][1] = written;
  WriteAll(f.out / "summary.json", s.dump(2));
  const ReportResult r = f.Render();
  const std::string html = ReadAll(r.html);
  EXPECT_NE(html.find(">nan N<br><small>limit 140"), std::string::npos);
  EXPECT_EQ(html.find("\"nan\""), std::string::npos);  // no NaN coordinate in any SVG
}

TEST(SummaryReader, APerRunSummaryThatDiffersIsNamed) {
  Folder f;
  const fs::path own = f.out / "human_push/ctrl/summary.json";
  nlohmann::json r = nlohmann::json::parse(ReadAll(own));
  r["verdict"] = "pass";
  WriteAll(own, r.dump());
  try {
    f.Render();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), own.string() + ": differs from " + (f.out / "summary.json").string() +
                                         " /runs/0 (the output folder was changed after the run)");
  }
}

TEST(ReportDate, SourceDateEpochIsValidated) {
  setenv("SOURCE_DATE_EPOCH", "12x", 1);
  try {
    ReportDateEpoch();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "SOURCE_DATE_EPOCH = '12x': must be a whole number of seconds since 1970-01-01 UTC (>= 0)");
  }
  setenv("SOURCE_DATE_EPOCH", "86400", 1);
  EXPECT_EQ(ReportDateEpoch(), 86400);
  unsetenv("SOURCE_DATE_EPOCH");
}

}  // namespace
}  // namespace faultbench

namespace faultbench {
namespace {

TEST(Decimation, SparseWindowsFillTheColumnsUpToTheNextWindow) {
  // Three 25 ms windows drawn over 75 ms in 30 columns: 10 columns each.
  const std::vector<double> t = {0.0, 0.025, 0.05}, lo = {1, 2, 3}, hi = {4, 5, 6};
  const ColumnEnvelope e = DecimateMinMax(t, lo, hi, 0.0, 0.075, 30);
  for (size_t c = 0; c < 30; ++c) {
    const size_t w = c < 10 ? 0 : c < 20 ? 1 : 2;
    if (w == 2 && c > 20) {
      EXPECT_TRUE(std::isnan(e.lo[c])) << c;  // the last window covers its own column only
      continue;
    }
    EXPECT_EQ(e.lo[c], lo[w]) << c;
    EXPECT_EQ(e.hi[c], hi[w]) << c;
  }
}

}  // namespace
}  // namespace faultbench

namespace faultbench {
namespace {

TEST(Report, RegressionShowsVerdictChangesAndMetricDeltasAgainstTheBaseline) {
  Folder now;
  // The baseline: a copy whose run passed with a smaller peak.
  const fs::path base = now.root / "base";
  fs::create_directories(base / "human_push" / "ctrl");
  nlohmann::json s = nlohmann::json::parse(ReadAll(now.out / "summary.json"));
  s["runs"][0]["verdict"] = "pass";
  s["runs"][0]["metrics"]["peak_human_force_n"] = 250.0;
  WriteAll(base / "summary.json", s.dump());
  WriteAll(base / "human_push" / "ctrl" / "summary.json", s["runs"][0].dump());
  ReportOptions o;
  o.out = now.out;
  o.baseline = base;
  o.contact_area_cm2 = {{"human", 6.0}};
  const std::string html = ReadAll(WriteReport(o).html);
  EXPECT_NE(html.find("<b>pass → fail</b>"), std::string::npos);
  EXPECT_NE(html.find("peak_human_force_n: 250.0 → 300.0 (Δ 50)"), std::string::npos);
  EXPECT_NE(html.find("1 verdict change(s)"), std::string::npos);
}

}  // namespace
}  // namespace faultbench
