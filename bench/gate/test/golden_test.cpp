// Golden traces: envelope format, reading and writing, comparison with
// tolerances, and the bless summary. Synthetic 40 s traces at 1 kHz with a
// one-tick impact spike stand in for a run.
#include "faultbench/gate/golden.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "faultbench/common/data_paths.h"
#include "faultbench/common/error.h"
#include "faultbench/common/file_io.h"
#include "faultbench/common/sha256.h"
#include "faultbench/gate/run_metrics.h"

namespace faultbench {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

constexpr size_t kRows = 40000;      // 40 s at 1 kHz
constexpr size_t kSpikeRow = 15620;  // t = 15.62 s, inside window [15.600, 15.625)
constexpr double kSpikeN = 30.0;

struct TraceOptions {
  double plate_scale = 1.0;
  long spike_shift_ticks = 0;
  size_t rows = kRows;
  bool with_e_kin = true;
  bool extra_column = false;
  // From this time on, f_plate_peak is 5 N higher (out of its ±1.75 N band).
  double plate_offset_from_s = 1e9;
  // From this time on, tcp_z is 10 mm lower (out of its ±1 mm band).
  double tcp_offset_from_s = 1e9;
};

// Contact force: 0 before 5 s, then 15 N with a slow ripple, and one tick at
// 30 N (an impact the 1 kHz trace sees for 1 ms only).
double PlateForce(size_t row) {
  const double t = row * 1e-3;
  return t < 5.0 ? 0.0 : 15.0 + 0.5 * std::sin(2.0 * M_PI * 0.7 * t);
}

Trace MakeTrace(const TraceOptions& o = {}) {
  std::vector<std::string> columns = {
      "t_s", "phase", "q1", "f_plate_peak", "f_ext_z", "tcp_z", "ctl_e_total_j", "m_tool_x"};
  if (o.with_e_kin) columns.push_back("e_kin_j");
  if (o.extra_column) columns.push_back("p_ctrl_w");
  Trace trace(columns);
  const size_t spike = static_cast<size_t>(static_cast<long>(kSpikeRow) + o.spike_shift_ticks);
  for (size_t r = 0; r < o.rows; ++r) {
    const double t = r * 1e-3;
    auto row = trace.AppendRow();
    size_t i = 0;
    const double e_kin = 0.02 * std::pow(std::sin(0.3 * t), 2);
    row[i++] = t;
    row[i++] = t < 5.0 ? 1.0 : 2.0;
    row[i++] = 0.1 * t;
    row[i++] = o.plate_scale * (r == spike ? kSpikeN : PlateForce(r)) +
               (t >= o.plate_offset_from_s ? 5.0 : 0.0);
    row[i++] = t < 5.0 ? 0.0 : 15.0 * (1.0 - std::exp(-(t - 5.0) / 0.1));
    row[i++] = 0.3 - 0.01 * t / 40.0 + 0.0005 * std::sin(t) -
               (t >= o.tcp_offset_from_s ? 0.01 : 0.0);
    row[i++] = e_kin + 0.01;
    row[i++] = 0.2;
    if (o.with_e_kin) row[i++] = e_kin;
    if (o.extra_column) row[i++] = 1.0;
  }
  return trace;
}

GoldenMetadata Meta() {
  GoldenMetadata m;
  m.case_name = "contact_loss";
  m.controller = "energy_aware_impedance";
  m.faultbench_version = "0.4.0";
  m.git_commit = "f171219affa8";
  m.bullet_version = "3.24";
  m.compiler = "GNU 12.2.0";
  m.control_dt_s = 0.001;
  m.physics_substeps = 2;
  m.case_sha256 = std::string(64, 'a');
  m.controller_params_sha256 = std::string(64, 'b');
  return m;
}

nlohmann::json Metrics(double impact_n = 27.0) {
  RunMetrics m;
  m.impact_force_contact_loss_n = impact_n;
  m.impact_f_ext_contact_loss_n = 20.0;
  m.peak_f_ext_n = 15.7;
  m.max_e_total_j = 0.03;
  m.controller_work_j = -0.36;
  m.contact_loss_time_s = 15.6;
  m.screw_rise_m = 0.0245;
  return MetricsToJson(m);
}

const nlohmann::json kNoOverrides = nlohmann::json::object();

// A fresh folder under the test temp dir, removed when the test ends.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(fs::path(::testing::TempDir()) / ("golden_test_" + name)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// `text` with line 1 replaced by the v2 tag and the SHA-256 of the rest,
// computed here from the format's definition: what someone who edits a
// golden and recomputes its checksum would write. The parser must still
// reject every malformed content behind a valid checksum.
std::string Reseal(const std::string& text) {
  const size_t nl = text.find('\n');
  const std::string body = nl == std::string::npos ? std::string() : text.substr(nl + 1);
  return "# faultbench golden v2 sha256:" + Sha256Hex(body) + "\n" + body;
}

// True if `s` can be stored in a JSON summary (valid UTF-8).
bool StorableInJson(const std::string& s) {
  try {
    (void)nlohmann::json(s).dump();
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

const GoldenSignal& Signal(const Golden& g, const std::string& name) {
  for (const GoldenSignal& s : g.signals) {
    if (s.name == name) return s;
  }
  ADD_FAILURE() << "no signal " << name;
  return g.signals.front();
}

// The failures without the provenance line that ends them.
std::vector<std::string> Problems(const GoldenComparison& c) {
  if (c.pass) return c.failures;
  EXPECT_FALSE(c.failures.empty());
  if (c.failures.empty()) return {};
  EXPECT_EQ(c.failures.back(), c.provenance);
  return {c.failures.begin(), c.failures.end() - 1};
}

std::string Joined(const GoldenComparison& c) {
  std::string out;
  for (const std::string& f : Problems(c)) out += f + "\n";
  return out;
}

// A 40-signal trace with noisy values on every signal: the size bound's
// worst realistic case (the default selection of a real run is 39-48).
Trace FortySignalTrace() {
  std::vector<std::string> columns = {"t_s"};
  for (const char* body : {"ext", "tool"}) {
    for (const char* axis : {"_x", "_y", "_z"}) columns.push_back(std::string("f_") + body + axis);
  }
  for (const char* body : {"bench", "plate", "head", "recess", "human"}) {
    for (const char* axis : {"_x", "_y", "_z", "_peak"}) {
      columns.push_back(std::string("f_") + body + axis);
    }
  }
  for (const char* c : {"m_ext_x", "m_ext_y", "m_ext_z", "tcp_x", "tcp_y", "tcp_z", "e_kin_j",
                        "p_ctrl_w", "w_ctrl_j", "screw_rise_m", "ctl_e_total_j", "ctl_u_spring_j",
                        "ctl_p_task_w", "ctl_power_scaling"}) {
    columns.push_back(c);
  }
  Trace trace(columns);
  std::uint64_t state = 12345;  // local LCG: deterministic noise
  auto noise = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5;
  };
  for (size_t r = 0; r < kRows; ++r) {
    auto row = trace.AppendRow();
    row[0] = r * 1e-3;
    for (size_t c = 1; c < columns.size(); ++c) {
      const std::string& n = columns[c];
      const double scale = n[0] == 'f' ? 40.0 : n[0] == 'm' ? 2.0 : n[0] == 't' ? 0.6 : 1.5;
      row[c] = scale * (0.7 + noise());
    }
  }
  return trace;
}

// ------------------------------------------------------------ selection

TEST(GoldenSignals, DefaultSelectionAndFamilies) {
  const std::vector<std::string> columns = {"t_s",
                                            "phase",
                                            "q1",
                                            "tau_cmd1",
                                            "tcp_x",
                                            "tcp_qw",
                                            "ref_x",
                                            "f_ext_z",
                                            "m_ext_x",
                                            "f_tool_z",
                                            "m_tool_x",
                                            "f_plate_peak",
                                            "e_kin_j",
                                            "p_ctrl_w",
                                            "w_ctrl_j",
                                            "ctl_e_tank_j",
                                            "ctl_p_task_w",
                                            "ctl_f_error_n",
                                            "ctl_power_scaling",
                                            "ctl_tank_draw_switch",
                                            "ctl_torque_rate_saturated",
                                            "screw_rise_m",
                                            "screw_free"};
  EXPECT_EQ(
      SelectGoldenSignals(columns),
      (std::vector<std::string>{"tcp_x", "f_ext_z", "m_ext_x", "f_tool_z", "f_plate_peak",
                                "e_kin_j", "p_ctrl_w", "w_ctrl_j", "ctl_e_tank_j", "ctl_p_task_w",
                                "ctl_f_error_n", "ctl_power_scaling", "screw_rise_m"}));
  auto expect = [](const std::string& s, double abs, double rel, const char* unit) {
    const GoldenTolerance t = DefaultGoldenTolerance(s);
    EXPECT_DOUBLE_EQ(t.abs, abs) << s;
    EXPECT_DOUBLE_EQ(t.rel, rel) << s;
    EXPECT_DOUBLE_EQ(t.shift_s, 0.02) << s;
    EXPECT_EQ(GoldenSignalUnit(s), unit) << s;
  };
  expect("f_plate_peak", 1.0, 0.05, "N");
  expect("ctl_f_error_n", 1.0, 0.05, "N");
  expect("m_ext_x", 0.1, 0.05, "N·m");
  expect("tcp_z", 0.001, 0.0, "m");
  expect("screw_rise_m", 0.0002, 0.0, "m");
  expect("e_kin_j", 0.01, 0.05, "J");
  expect("ctl_e_tank_j", 0.01, 0.05, "J");
  expect("p_ctrl_w", 0.05, 0.05, "W");
  expect("ctl_power_scaling", 0.02, 0.0, "1");
  EXPECT_THROW(DefaultGoldenTolerance("q1"), InternalError);
  EXPECT_DOUBLE_EQ(GoldenResolution({1.0, 0.05, 0.02}), 0.01);
  EXPECT_DOUBLE_EQ(GoldenResolution({0.05, 0.05, 0.02}), 1e-4);
  EXPECT_DOUBLE_EQ(GoldenResolution({0.0, 0.05, 0.02}), 0.0);
}

// ----------------------------------------------------------- round trip

TEST(GoldenFile, RoundTripPassesAndIsDeterministic) {
  const ScratchDir scratch("round_trip");
  const fs::path& dir = scratch.path();
  const Trace trace = MakeTrace();
  const Golden made = MakeGolden(trace, Metrics(), Meta(), kNoOverrides);
  EXPECT_EQ(made.metadata.trace_rows, kRows);
  EXPECT_EQ(made.window_ticks, 25u);
  EXPECT_EQ(made.window_t_s.size(), 1600u);
  const fs::path path = GoldenPath(dir, "contact_loss", "energy_aware_impedance");
  EXPECT_EQ(path, dir / "contact_loss" / "energy_aware_impedance.golden");
  EXPECT_EQ(UnapprovedPath(dir, "contact_loss", "energy_aware_impedance"),
            dir / "contact_loss" / "energy_aware_impedance.unapproved.golden");
  WriteGolden(path, made);
  const std::string first = ReadText(path);
  WriteGolden(path, MakeGolden(trace, Metrics(), Meta(), kNoOverrides));
  EXPECT_EQ(ReadText(path), first) << "two writes differ";
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));

  // A golden that cannot be written is a system failure (IoError, exit 3)
  // naming the folder and the system's reason; the approved golden stays.
  {
    std::ofstream(dir / "not_a_folder") << "x";
    try {
      WriteGolden(dir / "not_a_folder" / "c.golden", made);
      ADD_FAILURE() << "no IoError";
    } catch (const IoError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr((dir / "not_a_folder").string()));
      EXPECT_THAT(e.what(), ::testing::HasSubstr("Not a directory"));
    }
    // The rename onto a folder fails after the temporary file was written:
    // it is removed, and the folder is untouched.
    const fs::path blocked = dir / "blocked.golden";
    fs::create_directories(blocked / "inside");
    EXPECT_THROW(WriteGolden(blocked, made), IoError);
    EXPECT_TRUE(fs::is_directory(blocked / "inside"));
    EXPECT_FALSE(fs::exists(blocked.string() + ".tmp"));
    EXPECT_EQ(ReadText(path), first);
  }

  std::string error;
  const std::optional<Golden> read = ReadGolden(path, &error);
  ASSERT_TRUE(read.has_value()) << error;
  EXPECT_EQ(GoldenToText(*read), first) << "read-back golden does not write the same bytes";
  const GoldenComparison c = CompareToGolden(*read, trace, Metrics(), Meta(), kNoOverrides);
  EXPECT_TRUE(c.pass) << Joined(c);
  EXPECT_TRUE(c.failures.empty());
  EXPECT_EQ(c.Summary(), "");
  EXPECT_EQ(c.ToJson()["pass"], true);

  // Layout: tag, JSON header, CSV header, one row per window.
  std::istringstream lines(first);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "# faultbench golden v2 sha256:" + Sha256Hex(first.substr(first.find('\n') + 1)));
  std::getline(lines, line);
  EXPECT_EQ(line, "{");
  std::getline(lines, line);
  EXPECT_EQ(line, "\"case_name\": \"contact_loss\",");
  EXPECT_THAT(first, HasSubstr("\nt_s,f_plate_peak_min,f_plate_peak_max,f_ext_z_min,"));
  EXPECT_THAT(first, HasSubstr("\n\"git_commit\": \"f171219affa8\",\n"));
  EXPECT_THAT(first, HasSubstr("\n \"impact_force_contact_loss_n\": 27.0,\n"));
  EXPECT_THAT(first, HasSubstr("\n {\"name\": \"f_plate_peak\", \"unit\": \"N\", \"abs\": 1.0, "
                               "\"rel\": 0.05, \"shift_s\": 0.02, \"resolution\": 0.01}"));
  EXPECT_THAT(first, HasSubstr("\n \"screw_free\": \"exact\""));
  EXPECT_THAT(first, HasSubstr("\n15.6,"));  // the spike's window row
}

TEST(GoldenFile, ModelParametersAreWrittenReadAndNeverCompared) {
  const ScratchDir scratch("model_parameters");
  const fs::path file = scratch.path() / "c.golden";
  auto read_text = [&](const std::string& text, std::string* error) {
    WriteText(file, text);
    return ReadGolden(file, error);
  };
  const Trace trace = MakeTrace();
  GoldenMetadata meta = Meta();
  meta.model = nlohmann::json::parse(
      R"({"contact": {"head": {"stiffness_n_per_m": 30000.0}}, "estimator": {"bandwidth_per_s": 100.0}})");
  const std::string text = GoldenToText(MakeGolden(trace, Metrics(), meta, kNoOverrides));
  // One line per group, after the metric tolerances.
  EXPECT_NE(text.find("\n},\n\"model\": {\n \"contact\": {\"head\":{\"stiffness_n_per_m\":"
                      "30000.0}},\n \"estimator\": {\"bandwidth_per_s\":100.0}\n},\n"
                      "\"signals\": ["),
            std::string::npos);
  std::string error;
  const std::optional<Golden> read = read_text(text, &error);
  ASSERT_TRUE(read.has_value()) << error;
  EXPECT_EQ(read->metadata.model, meta.model);
  EXPECT_EQ(GoldenToText(*read), text);
  // Not compared: the case hash covers the keys a case sets.
  GoldenMetadata other = Meta();
  other.model = {{"estimator", {{"bandwidth_per_s", 12.5}}}};
  const GoldenComparison c = CompareToGolden(*read, trace, Metrics(), other, kNoOverrides);
  EXPECT_TRUE(c.pass) << Joined(c);
  // A golden without the object (blessed before it existed) reads as null.
  const std::string old_text = GoldenToText(MakeGolden(trace, Metrics(), Meta(), kNoOverrides));
  EXPECT_EQ(old_text.find("\"model\""), std::string::npos);
  const std::optional<Golden> old_read = read_text(old_text, &error);
  ASSERT_TRUE(old_read.has_value()) << error;
  EXPECT_TRUE(old_read->metadata.model.is_null());
  // Anything but an object is unparsable.
  std::string bad = text;
  const size_t from = bad.find("\"model\": {");
  bad.replace(from, bad.find("\"signals\"") - from, "\"model\": 5,\n");
  EXPECT_FALSE(read_text(Reseal(bad), &error).has_value());
  EXPECT_THAT(error, HasSubstr("header/model = 5: must be an object (the run's modelling "
                               "parameters) (unparsable)"));
}

TEST(GoldenFile, FortySignalsFortySecondsStayUnderOneMebibyte) {
  const ScratchDir scratch("size");
  const fs::path& dir = scratch.path();
  const Trace trace = FortySignalTrace();
  ASSERT_EQ(SelectGoldenSignals(trace.columns()).size(), 40u);
  const Golden g = MakeGolden(trace, Metrics(), Meta(), kNoOverrides);
  const fs::path path = dir / "big.golden";
  WriteGolden(path, g);
  const std::uintmax_t size = fs::file_size(path);
  EXPECT_LT(size, kGoldenMaxBytes);
  // Every value noisy and non-zero: a real run (many zero contact forces) is
  // smaller. Record the size so a format change that bloats it shows.
  EXPECT_LT(size, 900u * 1024u) << size;
  std::string error;
  const std::optional<Golden> read = ReadGolden(path, &error);
  ASSERT_TRUE(read.has_value()) << error;
  EXPECT_TRUE(CompareToGolden(*read, trace, Metrics(), Meta(), kNoOverrides).pass);
}

// ------------------------------------------------------------- envelope

TEST(GoldenEnvelope, OneTickSpikeSurvivesInItsWindowMax) {
  const Golden g = MakeGolden(MakeTrace(), Metrics(), Meta(), kNoOverrides);
  const GoldenSignal& s = Signal(g, "f_plate_peak");
  const size_t w = kSpikeRow / g.window_ticks;
  ASSERT_EQ(w, 624u);
  EXPECT_DOUBLE_EQ(g.window_t_s[w], 15.6);
  EXPECT_EQ(s.max[w], kSpikeN);
  EXPECT_LT(s.min[w], 16.0);
  EXPECT_LT(s.max[w - 1], 16.0);
  EXPECT_LT(s.max[w + 1], 16.0);
  // Oracle: the envelope brackets every sample of its window.
  const Trace trace = MakeTrace();
  const size_t col = trace.ColumnIndex("tcp_z");
  const GoldenSignal& z = Signal(g, "tcp_z");
  for (size_t r = 0; r < kRows; ++r) {
    const size_t win = r / g.window_ticks;
    ASSERT_LE(z.min[win] - 5e-6, trace.at(r, col));
    ASSERT_GE(z.max[win] + 5e-6, trace.at(r, col));
  }
}

// ----------------------------------------------------------- comparison

TEST(GoldenCompare, ForceScaledBy120PercentFailsWithItsDeviation) {
  const Golden g = MakeGolden(MakeTrace(), Metrics(), Meta(), kNoOverrides);
  const GoldenComparison c =
      CompareToGolden(g, MakeTrace({.plate_scale = 1.2}), Metrics(), Meta(), kNoOverrides);
  EXPECT_FALSE(c.pass);
  ASSERT_EQ(Problems(c).size(), 1u) << Joined(c);
  // 15 N contact from 5 s becomes 18 N (band 1 + 0.05·15); the 30 N spike
  // becomes 36 N: the largest deviation, 6 N against a ±2.505 N band
  // (1 + 0.05·30 + half the 0.01 N resolution).
  EXPECT_EQ(c.failures[0],
            "f_plate_peak: leaves its band first at t = 5 s; largest deviation 6 N at t = 15.6 s "
            "(window max: run 36, golden 30, band ±2.505); out of band in 1400 of 1600 windows");
  EXPECT_THAT(c.Summary(), HasSubstr("golden made with faultbench 0.4.0, commit f171219affa8, "
                                     "Bullet 3.24, compiler GNU 12.2.0"));
  EXPECT_EQ(c.ToJson()["failures"].size(), 2u);
  EXPECT_EQ(c.ToJson()["failures"][1], c.provenance);
}

TEST(GoldenCompare, ForceScaledBy102PercentPasses) {
  const Golden g = MakeGolden(MakeTrace(), Metrics(), Meta(), kNoOverrides);
  const GoldenComparison c =
      CompareToGolden(g, MakeTrace({.plate_scale = 1.02}), Metrics(), Meta(), kNoOverrides);
  EXPECT_TRUE(c.pass) << Joined(c);
}

TEST(GoldenCompare, SpikeShiftedWithinShiftTolerancePasses) {
  const Golden g = MakeGolden(MakeTrace(), Metrics(), Meta(), kNoOverrides);
  for (long shift : {10L, -10L, 20L, -20L}) {
    const GoldenComparison c = CompareToGolden(g, MakeTrace({.spike_shift_ticks = shift}),
                                               Metrics(), Meta(), kNoOverrides);
    EXPECT_TRUE(c.pass) << "shift " << shift << " ms: " << Joined(c);
  }
}

TEST(GoldenCompare, SpikeShiftedBeyondShiftToleranceFails) {
  const Golden g = MakeGolden(MakeTrace(), Metrics(), Meta(), kNoOverrides);
  for (long shift : {60L, -60L}) {
    const GoldenComparison c = CompareToGolden(g, MakeTrace({.spike_shift_ticks = shift}),
                                               Metrics(), Meta(), kNoOverrides);
    EXPECT_FALSE(c.pass) << "shift " << shift;
    ASSERT_EQ(Problems(c).size(), 1u) << Joined(c);
    EXPECT_THAT(c.failures[0], HasSubstr("f_plate_peak: leaves its band first at t = "));
    // Both the vanished spike (window at 15.6 s) and the new one fail.
    EXPECT_THAT(c.failures[0], HasSubstr("window max: run "));
    EXPECT_THAT(c.failures[0], HasSubstr("out of band in 2 of 1600 windows"));
  }
}

// Two signals leave their bands at known times: the one that diverges
// first is listed first, though it comes later in column order.
TEST(GoldenCompare, SignalsAreListedByTheTimeTheyFirstLeaveTheirBand) {
  const Golden g = MakeGolden(MakeTrace(), Metrics(), Meta(), kNoOverrides);
  const GoldenComparison c = CompareToGolden(
      g, MakeTrace({.plate_offset_from_s = 30.0, .tcp_offset_from_s = 12.5}), Metrics(), Meta(),
      kNoOverrides);
  EXPECT_FALSE(c.pass);
  const std::vector<std::string> p = Problems(c);
  ASSERT_EQ(p.size(), 2u) << Joined(c);
  EXPECT_EQ(p[0].rfind("tcp_z: leaves its band first at t = 12.5 s; largest deviation ", 0), 0u)
      << p[0];
  EXPECT_EQ(p[1].rfind("f_plate_peak: leaves its band first at t = 30 s; largest deviation ", 0),
            0u)
      << p[1];
  // Swapped times, swapped order.
  const GoldenComparison d = CompareToGolden(
      g, MakeTrace({.plate_offset_from_s = 12.5, .tcp_offset_from_s = 30.0}), Metrics(), Meta(),
      kNoOverrides);
  ASSERT_EQ(Problems(d).size(), 2u) << Joined(d);
  EXPECT_THAT(Problems(d)[0], HasSubstr("f_plate_peak: leaves its band first at t = 12.5 s"));
  EXPECT_THAT(Problems(d)[1], HasSubstr("tcp_z: leaves its band first at t = 30 s"));
}

// A run that stopped early (the reflex) against the golden of a full run:
// the first failure says it is an early stop and why, the windows both
// cover are compared, the metrics are not; never "a different case".
TEST(GoldenCompare, AnEarlyStopSaysSoAndComparesWhatBothCover) {
  const Golden g = MakeGolden(MakeTrace(), Metrics(), Meta(), kNoOverrides);
  const std::string why =
      "torque reflex: joint 7 torque 12.8 N·m exceeds 12 N·m at t = 39.0105 s";
  GoldenComparison c =
      CompareToGolden(g, MakeTrace({.rows = 39011}), Metrics(35.0), Meta(), kNoOverrides, why);
  EXPECT_FALSE(c.pass);
  ASSERT_EQ(Problems(c).size(), 1u) << Joined(c);
  EXPECT_EQ(c.failures[0],
            "early stop: the run ends at t = 39.011 s (39011 rows), the golden's at t = 40 s "
            "(40000 rows); the run stopped early: " + why +
                "; signals compared over the 1560 windows both cover completely (up to t = 39 s), "
                "metrics not compared (they are of the whole run)");
  EXPECT_EQ(c.failures.back(), c.provenance);
  EXPECT_EQ(Joined(c).find("different case"), std::string::npos);
  // What diverged before the stop is still found, after the early-stop line.
  c = CompareToGolden(g, MakeTrace({.rows = 39011, .tcp_offset_from_s = 20.0}), Metrics(),
                      Meta(), kNoOverrides, why);
  ASSERT_EQ(Problems(c).size(), 2u) << Joined(c);
  EXPECT_THAT(c.failures[1], HasSubstr("tcp_z: leaves its band first at t = 20 s"));
  EXPECT_THAT(c.failures[1], HasSubstr("out of band in 760 of 1560 windows"));
  // The golden's run was the short one.
  const Golden short_golden =
      MakeGolden(MakeTrace({.rows = 20000}), Metrics(), Meta(), kNoOverrides);
  c = CompareToGolden(short_golden, MakeTrace(), Metrics(), Meta(), kNoOverrides);
  ASSERT_EQ(Problems(c).size(), 1u) << Joined(c);
  EXPECT_EQ(c.failures[0],
            "the golden's run stopped early: this run ends at t = 40 s (40000 rows), the "
            "golden's at t = 20 s (20000 rows); review the change and bless again; signals "
            "compared over the 800 windows both cover completely (up to t = 20 s), metrics not "
            "compared (they are of the whole run)");
}

TEST(GoldenCompare, MissingOrExtraSignalFails) {
  const Golden g = MakeGolden(MakeTrace(), Metrics(), Meta(), kNoOverrides);
  GoldenComparison c =
      CompareToGolden(g, MakeTrace({.with_e_kin = false}), Metrics(), Meta(), kNoOverrides);
  EXPECT_FALSE(c.pass);
  EXPECT_EQ(Joined(c), "e_kin_j: in the golden but not in the run's trace\n");
  c = CompareToGolden(g, MakeTrace({.extra_column = true}), Metrics(), Meta(), kNoOverrides);
  EXPECT_FALSE(c.pass);
  EXPECT_EQ(Joined(c), "p_ctrl_w: in the run's trace but not in the golden\n");
}

TEST(GoldenCompare, MetadataMismatchFailsNamingTheField) {
  const Golden g = MakeGolden(MakeTrace(), Metrics(), Meta(), kNoOverrides);
  GoldenMetadata m = Meta();
  m.case_sha256 = std::string(64, 'c');
  GoldenComparison c = CompareToGolden(g, MakeTrace(), Metrics(), m, kNoOverrides);
  EXPECT_FALSE(c.pass);
  EXPECT_EQ(c.failures.front(), "metadata case_sha256: golden \"" + std::string(64, 'a') +
                                    "\", run \"" + std::string(64, 'c') + "\"");
  EXPECT_THAT(Problems(c).back(), HasSubstr("signals and metrics not compared"));

  m = Meta();
  m.controller_params_sha256 = std::string(64, 'd');
  c = CompareToGolden(g, MakeTrace(), Metrics(), m, kNoOverrides);
  EXPECT_FALSE(c.pass);
  EXPECT_THAT(c.failures.front(), HasSubstr("metadata controller_params_sha256: golden \"bbbb"));

  // A shorter trace of the same case is an early stop, not another case
  // (GoldenCompare.AnEarlyStopSaysSoAndComparesWhatBothCover).
  c = CompareToGolden(g, MakeTrace({.rows = 39000}), Metrics(), Meta(), kNoOverrides);
  EXPECT_FALSE(c.pass);
  EXPECT_THAT(c.failures.front(), HasSubstr("early stop: the run ends at t = 39 s (39000 rows)"));
  // With another field wrong too, the signals are not compared.
  m = Meta();
  m.case_sha256 = std::string(64, 'c');
  c = CompareToGolden(g, MakeTrace({.rows = 39000}), Metrics(), m, kNoOverrides);
  ASSERT_EQ(Problems(c).size(), 3u) << Joined(c);
  EXPECT_EQ(c.failures[1], "metadata trace_rows: golden 40000, run 39000");
  EXPECT_THAT(c.failures[2], HasSubstr("the golden was made for a different case"));

  m = Meta();
  m.physics_substeps = 4;
  c = CompareToGolden(g, MakeTrace(), Metrics(), m, kNoOverrides);
  EXPECT_EQ(c.failures.front(), "metadata physics_substeps: golden 2, run 4");

  // Informational fields never fail, but show in the summary.
  m = Meta();
  m.git_commit = "0123456789ab";
  m.compiler = "Clang 16.0.6";
  c = CompareToGolden(g, MakeTrace(), Metrics(), m, kNoOverrides);
  EXPECT_TRUE(c.pass) << Joined(c);
  EXPECT_EQ(c.provenance,
            "golden made with faultbench 0.4.0, commit f171219affa8, Bullet 3.24, compiler GNU "
            "12.2.0; this run: faultbench 0.4.0, commit 0123456789ab, Bullet 3.24, compiler "
            "Clang 16.0.6");
}

TEST(GoldenCompare, MetricOutsideToleranceFailsNamingIt) {
  const Golden g = MakeGolden(MakeTrace(), Metrics(27.0), Meta(), kNoOverrides);
  GoldenComparison c = CompareToGolden(g, MakeTrace(), Metrics(35.0), Meta(), kNoOverrides);
  EXPECT_FALSE(c.pass);
  // band 0.5 + 0.05·27 = 1.85 N
  EXPECT_EQ(Joined(c),
            "metric impact_force_contact_loss_n: run 35, golden 27, deviation 8 (band ±1.85)\n");
  c = CompareToGolden(g, MakeTrace(), Metrics(28.5), Meta(), kNoOverrides);
  EXPECT_TRUE(c.pass) << Joined(c);
}

TEST(GoldenCompare, NullAgainstNumberAndBooleansFail) {
  const Golden g = MakeGolden(MakeTrace(), Metrics(), Meta(), kNoOverrides);
  nlohmann::json run = Metrics();
  run["impact_force_after_push_n"] = 27.3;
  run["impact_force_contact_loss_n"] = nullptr;
  GoldenComparison c = CompareToGolden(g, MakeTrace(), run, Meta(), kNoOverrides);
  EXPECT_FALSE(c.pass);
  EXPECT_THAT(Joined(c), HasSubstr("metric impact_force_after_push_n: run 27.3, golden null "
                                   "(the event happened in one and not the other)\n"));
  EXPECT_THAT(Joined(c), HasSubstr("metric impact_force_contact_loss_n: run null, golden 27.0 "
                                   "(the event happened in one and not the other)\n"));
  run = Metrics();
  run["screw_free"] = true;
  c = CompareToGolden(g, MakeTrace(), run, Meta(), kNoOverrides);
  EXPECT_EQ(Joined(c), "metric screw_free: run true, golden false (compared exactly)\n");
  run = Metrics();
  run.erase("peak_f_ext_n");
  c = CompareToGolden(g, MakeTrace(), run, Meta(), kNoOverrides);
  EXPECT_EQ(Joined(c), "metric peak_f_ext_n: in the golden but not in the run\n");
}

TEST(GoldenTolerances, OverrideWidensOneSignal) {
  const Golden g = MakeGolden(MakeTrace(), Metrics(), Meta(), kNoOverrides);
  const Trace scaled = MakeTrace({.plate_scale = 1.2});
  ASSERT_FALSE(CompareToGolden(g, scaled, Metrics(), Meta(), kNoOverrides).pass);
  const nlohmann::json overrides = {{"f_plate_peak", {{"rel", 0.25}}}};
  const GoldenTolerance t = GoldenToleranceFor("f_plate_peak", overrides);
  EXPECT_DOUBLE_EQ(t.abs, 1.0);
  EXPECT_DOUBLE_EQ(t.rel, 0.25);
  EXPECT_DOUBLE_EQ(t.shift_s, 0.02);
  const GoldenComparison c = CompareToGolden(g, scaled, Metrics(), Meta(), overrides);
  EXPECT_TRUE(c.pass) << Joined(c);
  // The widened tolerance is what a golden made with it records.
  const Golden wide = MakeGolden(MakeTrace(), Metrics(), Meta(), overrides);
  EXPECT_DOUBLE_EQ(Signal(wide, "f_plate_peak").tolerance.rel, 0.25);
  EXPECT_DOUBLE_EQ(Signal(wide, "f_ext_z").tolerance.rel, 0.05);
  // A wider shift tolerance lets the 60 ms shift pass.
  const nlohmann::json shift = {{"f_plate_peak", {{"shift_s", 0.075}}}};
  EXPECT_TRUE(
      CompareToGolden(g, MakeTrace({.spike_shift_ticks = 60}), Metrics(), Meta(), shift).pass);
}

TEST(GoldenTolerances, ValidationMessages) {
  const std::vector<std::string> known = {"f_plate_peak", "tcp_z"};
  const std::string where = "faults/cases/x.json: ";
  auto expect_message = [&](const nlohmann::json& overrides, const std::string& message) {
    try {
      ValidateToleranceOverrides(overrides, known, where);
      ADD_FAILURE() << "no InputError for " << overrides.dump();
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  expect_message({{"f_nope", {{"abs", 1.0}}}},
                 "faults/cases/x.json: /golden_tolerances/f_nope: unknown signal; known: "
                 "f_plate_peak, tcp_z");
  expect_message({{"tcp_z", {{"abs", -1.0}}}},
                 "faults/cases/x.json: /golden_tolerances/tcp_z/abs = -1.0: must be >= 0 (the "
                 "signal's unit)");
  expect_message({{"tcp_z", {{"width", 1.0}}}},
                 "faults/cases/x.json: /golden_tolerances/tcp_z/width = 1.0: unknown key; "
                 "allowed: abs, rel, shift_s");
  expect_message({{"tcp_z", 3}},
                 "faults/cases/x.json: /golden_tolerances/tcp_z = 3: must be an object "
                 "(tolerances of one signal: abs, rel, shift_s)");
  expect_message(nlohmann::json::array(),
                 "faults/cases/x.json: /golden_tolerances = []: must be an object: signal "
                 "name -> {abs, rel, shift_s}");
  expect_message({{"tcp_z", {{"abs", std::numeric_limits<double>::infinity()}}}},
                 "faults/cases/x.json: /golden_tolerances/tcp_z/abs = null: must be a finite "
                 "number >= 0 (the signal's unit)");
  EXPECT_NO_THROW(
      ValidateToleranceOverrides({{"tcp_z", {{"abs", 0.002}, {"shift_s", 0.05}}}}, known, where));
  // MakeGolden and CompareToGolden reject a malformed structure too.
  EXPECT_THROW(MakeGolden(MakeTrace(), Metrics(), Meta(), {{"tcp_z", {{"rel", "big"}}}}),
               InputError);
}

TEST(GoldenTolerances, MetricTolerancesBySuffix) {
  EXPECT_DOUBLE_EQ(MetricTolerance("peak_f_ext_n")->abs, 0.5);
  EXPECT_DOUBLE_EQ(MetricTolerance("peak_f_ext_n")->rel, 0.05);
  EXPECT_DOUBLE_EQ(MetricTolerance("max_e_total_j")->abs, 0.01);
  EXPECT_DOUBLE_EQ(MetricTolerance("contact_loss_time_s")->abs, 0.05);
  EXPECT_DOUBLE_EQ(MetricTolerance("contact_loss_time_s")->rel, 0.0);
  EXPECT_FALSE(MetricTolerance("screw_free").has_value());
  const Golden g = MakeGolden(MakeTrace(), Metrics(), Meta(), kNoOverrides);
  EXPECT_EQ(g.metric_tolerances["contact_loss_time_s"],
            (nlohmann::json{{"abs", 0.05}, {"rel", 0.0}}));
  EXPECT_EQ(g.metric_tolerances["screw_free"], "exact");
}

// ------------------------------------------------------- reading errors

class GoldenReadErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = GoldenPath(scratch_.path(), "contact_loss", "energy_aware_impedance");
    WriteGolden(path_, MakeGolden(MakeTrace(), Metrics(), Meta(), kNoOverrides));
    text_ = ReadText(path_);
  }
  std::string ReadError() {
    std::string error;
    EXPECT_FALSE(ReadGolden(path_, &error).has_value());
    EXPECT_TRUE(StorableInJson(error)) << error;
    return error;
  }
  void WriteSealed(const std::string& text) { WriteText(path_, Reseal(text)); }
  const ScratchDir scratch_{::testing::UnitTest::GetInstance()->current_test_info()->name()};
  fs::path path_;
  std::string text_;
};

TEST_F(GoldenReadErrors, MissingFile) {
  fs::remove(path_);
  EXPECT_EQ(ReadError(), "no golden file " + path_.string() +
                             ": bless it with `faultbench bless --case contact_loss "
                             "--controller energy_aware_impedance`");
}

TEST_F(GoldenReadErrors, TruncatedByWholeLines) {
  // Cut the last three rows.
  std::string cut = text_;
  for (int i = 0; i < 3; ++i) cut.resize(cut.rfind('\n', cut.size() - 2) + 1);
  WriteSealed(cut);
  EXPECT_EQ(ReadError(), path_.string() + ": 1597 of the header's 1600 window rows: truncated");
}

TEST_F(GoldenReadErrors, TruncatedInsideTheLastRow) {
  const size_t last_row = text_.rfind('\n', text_.size() - 2) + 1;
  WriteSealed(text_.substr(0, last_row + 20));
  EXPECT_THAT(ReadError(), HasSubstr(": short last row ("));
  EXPECT_THAT(ReadError(), HasSubstr(" fields): truncated"));
  // A cut that keeps every field but not the end of the line: the last
  // number may be cut short.
  WriteSealed(text_.substr(0, text_.size() - 2));
  EXPECT_THAT(ReadError(), HasSubstr(": last row has no end of line: truncated"));
  // Cut inside the JSON header.
  WriteSealed(text_.substr(0, 300));
  EXPECT_EQ(ReadError(), path_.string() + ": header JSON is not closed by a '}' line: truncated");
}

TEST_F(GoldenReadErrors, GarbageInARowNamesLineAndColumn) {
  // Replace the first value of the spike's window row (t = 15.6).
  const size_t row = text_.find("\n15.6,") + 1;
  const size_t line_no =
      static_cast<size_t>(std::count(text_.begin(), text_.begin() + row, '\n')) + 1;
  const size_t field = text_.find(',', row) + 1;
  const size_t field_end = text_.find(',', field);
  std::string bad = text_;
  bad.replace(field, field_end - field, "garbage");
  WriteSealed(bad);
  EXPECT_EQ(ReadError(), path_.string() + ": line " + std::to_string(line_no) +
                             ", column 2 (f_plate_peak_min): bad number 'garbage' (unparsable)");
}

TEST_F(GoldenReadErrors, BadTagAndBadJson) {
  WriteText(path_, "t_s,a_min,a_max\n0,1,2\n");
  EXPECT_EQ(ReadError(), path_.string() +
                             ": line 1: expected '# faultbench golden v2 sha256:<sha256>', got "
                             "'t_s,a_min,a_max': not a faultbench golden file "
                             "(unparsable)");
  std::string bad = text_;
  bad.replace(bad.find("\"case_name\": "), 13, "\"case_name\" ");
  WriteSealed(bad);
  EXPECT_THAT(ReadError(), HasSubstr(": bad header JSON: "));
  bad = text_;
  bad.replace(bad.find("\"window_ticks\""), 14, "\"window_tix\"");
  WriteSealed(bad);
  EXPECT_THAT(ReadError(), HasSubstr(": header/window_ticks is missing (unparsable)"));
  bad = text_;
  bad.replace(bad.find("t_s,f_plate_peak_min"), 20, "t_s,f_plate_peak_MIN");
  WriteSealed(bad);
  EXPECT_THAT(ReadError(), HasSubstr(": CSV column 2 is 'f_plate_peak_MIN', the signal list says "
                                     "'f_plate_peak_min' (unparsable)"));
  WriteSealed(text_ + text_.substr(text_.rfind('\n', text_.size() - 2) + 1));
  EXPECT_THAT(ReadError(), HasSubstr(": more rows than the header's 1600 windows (unparsable)"));
}

TEST_F(GoldenReadErrors, CrlfLineEnds) {
  std::string crlf;
  for (char ch : text_) {
    if (ch == '\n') crlf += '\r';
    crlf += ch;
  }
  WriteText(path_, crlf);
  EXPECT_EQ(ReadError(), path_.string() +
                             ": line 1 ends in CR LF: the file was converted on checkout (mark "
                             "*.golden -text in .gitattributes) (unparsable)");
}

TEST_F(GoldenReadErrors, OverOneMebibyte) {
  WriteText(path_, text_ + std::string(kGoldenMaxBytes, '0'));
  EXPECT_EQ(ReadError(), path_.string() + ": golden file is " +
                             std::to_string(text_.size() + kGoldenMaxBytes) +
                             " bytes, over the 1048576-byte (1 MiB) limit");
}

// A header field replaced by `value` in the text (the first `"key": ...,` line).
std::string WithHeaderField(const std::string& text, const std::string& key,
                            const std::string& value) {
  const std::string prefix = "\n\"" + key + "\": ";
  const size_t at = text.find(prefix);
  EXPECT_NE(at, std::string::npos) << key;
  const size_t begin = at + prefix.size();
  const size_t end = text.find(",\n", begin);
  return text.substr(0, begin) + value + text.substr(end);
}

TEST_F(GoldenReadErrors, HandEditFailsTheChecksum) {
  // One digit of the spike's window row changed, checksum left as it was.
  std::string bad = text_;
  const size_t row = bad.find("\n15.6,") + 1;
  bad[row + 3] = bad[row + 3] == '9' ? '8' : '9';
  WriteText(path_, bad);
  const std::string recorded = text_.substr(text_.find("sha256:") + 7, 12);
  const std::string content = Sha256Hex(bad.substr(bad.find('\n') + 1)).substr(0, 12);
  EXPECT_EQ(ReadError(), path_.string() + ": edited or corrupt (checksum " + recorded +
                             "... in line 1, content " + content + "...); re-bless");
  // The checksum itself edited.
  bad = text_;
  bad.replace(bad.find("sha256:") + 7, 1, "Z");
  WriteText(path_, bad);
  EXPECT_THAT(ReadError(), HasSubstr(": edited or corrupt (checksum: line 1 should end in "
                                     "sha256: and 64 lower-case hex digits, got ' sha256:Z"));
  // A v1 file (no checksum).
  WriteText(path_, "# faultbench golden v1" + text_.substr(text_.find('\n')));
  EXPECT_EQ(ReadError(), path_.string() +
                             ": line 1: format v1 (no checksum) is no longer read: re-bless it "
                             "with `faultbench bless`");
}

TEST_F(GoldenReadErrors, NonUtf8ByteFailsWithAStorableMessage) {
  std::string bad = text_;
  bad.replace(bad.find("f171219affa8"), 1, "\xff");
  // Unsealed: the checksum catches it.
  WriteText(path_, bad);
  EXPECT_THAT(ReadError(), HasSubstr(": edited or corrupt (checksum "));
  // Sealed again: the JSON reader rejects it, and the message (which quotes
  // the byte) is still valid UTF-8.
  WriteSealed(bad);
  const std::string error = ReadError();
  EXPECT_THAT(error, HasSubstr(": bad header JSON: "));
  EXPECT_THAT(error, HasSubstr("\\xff"));
  // In a CSV field: a bad number, byte escaped.
  bad = text_;
  const size_t row = bad.find("\n15.6,") + 1;
  bad.replace(row + 5, 1, "\xc3");
  WriteSealed(bad);
  EXPECT_THAT(ReadError(), HasSubstr("): bad number '"));
  EXPECT_THAT(ReadError(), HasSubstr("\\xc3"));
}

TEST_F(GoldenReadErrors, HugeCountsFailBeforeAllocating) {
  // Far more rows than the file can hold: no bad_alloc, a named field.
  WriteSealed(WithHeaderField(WithHeaderField(text_, "trace_rows", "18446744073709551615"),
                              "windows", "18446744073709551615"));
  EXPECT_THAT(ReadError(), HasSubstr(": header/trace_rows = 18446744073709551615: must be an "
                                     "integer in [1, "));
  WriteSealed(WithHeaderField(text_, "windows", "4000000000000"));
  EXPECT_THAT(ReadError(), HasSubstr(": header/windows = 4000000000000: must be an integer in [1, "));
  WriteSealed(WithHeaderField(text_, "trace_rows", "-1"));
  EXPECT_THAT(ReadError(), HasSubstr(": header/trace_rows = -1: must be an integer in [1, "));
}

TEST_F(GoldenReadErrors, IntegerFieldsAreNotTruncated) {
  WriteSealed(WithHeaderField(text_, "physics_substeps", "2.9"));
  EXPECT_THAT(ReadError(), HasSubstr(": header/physics_substeps = 2.9: must be an integer in "
                                     "[1, 1000000] (unparsable)"));
  WriteSealed(WithHeaderField(text_, "physics_substeps", "2.0"));
  EXPECT_THAT(ReadError(), HasSubstr(": header/physics_substeps = 2.0: must be an integer"));
  WriteSealed(WithHeaderField(text_, "window_ticks", "25.5"));
  EXPECT_THAT(ReadError(), HasSubstr(": header/window_ticks = 25.5: must be an integer"));
  WriteSealed(WithHeaderField(text_, "control_dt_s", "\"0.001\""));
  EXPECT_THAT(ReadError(), HasSubstr(": header/control_dt_s = \"0.001\": must be a finite number"));
  WriteSealed(WithHeaderField(text_, "window_s", "0.5"));
  EXPECT_THAT(ReadError(), HasSubstr(": header: window_s = 0.5 is not window_ticks 25 x "
                                     "control_dt_s 0.001 (unparsable)"));
  WriteSealed(WithHeaderField(text_, "case_name", "7"));
  EXPECT_THAT(ReadError(), HasSubstr(": header/case_name = 7: must be a string (unparsable)"));
  std::string bad = text_;
  bad.replace(bad.find("\"impact_force_contact_loss_n\": 27.0"), 35,
              "\"impact_force_contact_loss_n\": [[[[27.0]]]]");
  WriteSealed(bad);
  EXPECT_THAT(ReadError(), HasSubstr(": header/metrics/impact_force_contact_loss_n: must be a "
                                     "number, string, boolean or null (unparsable)"));
}

TEST(GoldenTrust, TheGoldensOwnResolutionAndTolerancesAreNotTrusted) {
  // An all-zero golden that claims a resolution of 1e300 and abs 1e300 on
  // every signal, with a valid checksum: it reads, and it must not pass.
  const Trace trace = MakeTrace();
  std::string text = GoldenToText(MakeGolden(trace, Metrics(), Meta(), kNoOverrides));
  for (const char* key : {"\"resolution\": ", "\"abs\": "}) {
    for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
      const size_t begin = at + std::string(key).size();
      text.replace(begin, text.find_first_of(",}", begin) - begin, "1e300");
    }
  }
  const size_t csv = text.find("\nt_s,") + 1;
  const size_t rows = text.find('\n', csv) + 1;
  std::string zeroed = text.substr(0, rows);
  std::istringstream in(text.substr(rows));
  for (std::string line; std::getline(in, line);) {
    const size_t comma = line.find(',');
    zeroed += line.substr(0, comma);
    for (size_t c = comma; c != std::string::npos; c = line.find(',', c + 1)) zeroed += ",0";
    zeroed += "\n";
  }
  std::string error;
  const std::optional<Golden> g = ParseGolden(Reseal(zeroed), "zero.golden", &error);
  ASSERT_TRUE(g.has_value()) << error;
  ASSERT_DOUBLE_EQ(g->signals.front().resolution, 1e300);
  const GoldenComparison c = CompareToGolden(*g, trace, Metrics(), Meta(), kNoOverrides);
  EXPECT_FALSE(c.pass);
  EXPECT_THAT(c.Summary(), HasSubstr("f_plate_peak: leaves its band first at t = 5 s"));
  EXPECT_THAT(c.Summary(), HasSubstr("band ±1.005)"));  // the bench's 1 N + 0.005 N rounding
}

// Seeded random corruption of a shipped golden: every single-byte change and
// every bit flip is a failed read (never a pass, never an exception), with a
// message that names the file and can be stored in a JSON summary.
TEST(GoldenTrust, RandomByteChangesAndBitFlipsOfAShippedGoldenAllFail) {
  const fs::path shipped = DataFile("golden/nominal/cartesian_impedance.golden");
  const std::string original = ReadText(shipped);
  ASSERT_GT(original.size(), 1000u);
  std::string error;
  ASSERT_TRUE(ParseGolden(original, "shipped", &error).has_value()) << error;
  std::mt19937_64 rng(20261216);
  std::uniform_int_distribution<size_t> position(0, original.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255), bit(0, 7);
  size_t checksum_failures = 0;
  for (int i = 0; i < 240; ++i) {
    std::string mutant = original;
    const size_t at = position(rng);
    if (i < 200) {
      char c = original[at];
      while (c == original[at]) c = static_cast<char>(byte(rng));
      mutant[at] = c;
    } else {
      mutant[at] = static_cast<char>(mutant[at] ^ (1 << bit(rng)));
    }
    error.clear();
    std::optional<Golden> read;
    EXPECT_NO_THROW(read = ParseGolden(mutant, "mutant.golden", &error)) << "mutant " << i;
    EXPECT_FALSE(read.has_value()) << "mutant " << i << " at byte " << at << " reads";
    EXPECT_EQ(error.rfind("mutant.golden: ", 0), 0u) << error;
    EXPECT_TRUE(StorableInJson(error)) << "mutant " << i;
    checksum_failures += error.find("edited or corrupt") != std::string::npos;
  }
  // Only a change in the tag itself can fail another way.
  EXPECT_GE(checksum_failures, 230u);
}

// ----------------------------------------------------------------- bless

TEST(GoldenBless, DescribesNewAndChangedGoldens) {
  const Golden before = MakeGolden(MakeTrace(), Metrics(27.0), Meta(), kNoOverrides);
  const std::string fresh = DescribeBlessChange(std::nullopt, before);
  EXPECT_THAT(fresh, HasSubstr("bless contact_loss x energy_aware_impedance: new golden (1600 "
                               "windows of 0.025 s, 5 signals)"));
  EXPECT_THAT(fresh, HasSubstr("\n    impact_force_contact_loss_n: 27.0\n"));

  GoldenMetadata m = Meta();
  m.git_commit = "0123456789ab";
  const Golden after = MakeGolden(MakeTrace({.plate_scale = 1.2}), Metrics(35.0), m, kNoOverrides);
  const std::string change = DescribeBlessChange(before, after);
  EXPECT_THAT(change, HasSubstr("replaces the golden made with faultbench 0.4.0, commit "
                                "f171219affa8"));
  EXPECT_THAT(change, HasSubstr("\n  metadata git_commit: \"f171219affa8\" -> \"0123456789ab\"\n"));
  EXPECT_THAT(change, HasSubstr("\n    impact_force_contact_loss_n: 27.0 -> 35.0 (+8)\n"));
  EXPECT_THAT(change, HasSubstr("\n    peak_f_ext_n: 15.7 -> 15.7 (unchanged)\n"));
  EXPECT_THAT(change, HasSubstr("\n  f_plate_peak: largest change 6 N at t = 15.6 s (before 30, "
                                "after 36, band ±2.505)\n"));
  EXPECT_THAT(change, ::testing::Not(HasSubstr("tcp_z: largest change")));
  EXPECT_THAT(DescribeBlessChange(before, before),
              HasSubstr("envelopes: every signal within its band of the old golden"));
}

}  // namespace
}  // namespace faultbench
