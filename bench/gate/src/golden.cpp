#include "faultbench/gate/golden.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>

#include "faultbench/common/error.h"
#include "faultbench/common/format.h"
#include "faultbench/common/file_io.h"
#include "faultbench/common/golden_tolerance_shape.h"
#include "faultbench/common/strict_json.h"
#include "faultbench/common/sha256.h"

namespace faultbench {
namespace {

// Line 1 of a golden: the tag and the SHA-256 of every byte after line 1.
constexpr std::string_view kFormatTag = "# faultbench golden v2";
constexpr std::string_view kChecksumKey = " sha256:";
constexpr std::string_view kOldFormatTag = "# faultbench golden v1";

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}
bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// ---------------------------------------------------------------- families

struct Family {
  const char* unit;
  GoldenTolerance tolerance;
};

// The documented defaults of golden.h, one place.
constexpr Family kForce{"N", {1.0, 0.05, 0.02}};
constexpr Family kMoment{"N·m", {0.1, 0.05, 0.02}};
constexpr Family kPosition{"m", {0.001, 0.0, 0.02}};
constexpr Family kScrewRise{"m", {0.0002, 0.0, 0.02}};
constexpr Family kEnergy{"J", {0.01, 0.05, 0.02}};
constexpr Family kPower{"W", {0.05, 0.05, 0.02}};
constexpr Family kScaling{"1", {0.02, 0.0, 0.02}};

bool IsScalingName(std::string_view name) {
  return name == "ctl_energy_scaling" || name == "ctl_damping_scaling" ||
         name == "ctl_power_scaling";
}

// Family of a column, or empty if it is not a golden signal.
std::optional<Family> FamilyOf(std::string_view c) {
  if (StartsWith(c, "f_")) return kForce;
  if (StartsWith(c, "m_ext_")) return kMoment;
  if (c == "tcp_x" || c == "tcp_y" || c == "tcp_z") return kPosition;
  if (c == "screw_rise_m") return kScrewRise;
  if (c == "e_kin_j" || c == "w_ctrl_j") return kEnergy;
  if (c == "p_ctrl_w") return kPower;
  if (StartsWith(c, "ctl_")) {
    if (IsScalingName(c)) return kScaling;
    if (EndsWith(c, "_n")) return kForce;
    if (EndsWith(c, "_j")) return kEnergy;
    if (EndsWith(c, "_w")) return kPower;
  }
  return std::nullopt;
}

Family FamilyOrThrow(const std::string& signal) {
  const std::optional<Family> f = FamilyOf(signal);
  FB_CHECK(f.has_value(), "'" << signal << "' is not a golden signal");
  return *f;
}

// ----------------------------------------------------------------- numbers

// Shortest fixed text of `v` rounded to `resolution` (a power of ten), or 7
// significant digits for resolution 0. No trailing zeros, never "-0".
std::string FormatValue(double v, double resolution) {
  char buffer[400];
  std::to_chars_result r;
  if (resolution > 0.0) {
    const int decimals = std::max(0, static_cast<int>(-std::lround(std::log10(resolution))));
    if (resolution >= 1.0) v = std::nearbyint(v / resolution) * resolution;
    r = std::to_chars(buffer, buffer + sizeof(buffer), v, std::chars_format::fixed, decimals);
  } else {
    r = std::to_chars(buffer, buffer + sizeof(buffer), v, std::chars_format::general, 7);
  }
  FB_CHECK(r.ec == std::errc(), "to_chars failed for " << v);
  std::string s(buffer, r.ptr);
  if (s.find('.') != std::string::npos && s.find('e') == std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

bool ParseDouble(std::string_view text, double* out) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, *out);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(*out);
}

double Requantize(double v, double resolution) {
  double out = 0.0;
  const bool ok = ParseDouble(FormatValue(v, resolution), &out);
  FB_CHECK(ok, "golden value " << v << " does not read back");
  return out;
}

// Window start times are written to the microsecond.
constexpr double kTimeResolutionS = 1e-6;

// Numbers in messages: 4 significant digits.
std::string Short(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  std::ostringstream out;
  out.precision(4);
  out << v;
  return out.str();
}

// ----------------------------------------------------------- tolerances

// The structure (signal -> {abs, rel, shift_s}, each >= 0) is checked by the
// same routine as the case-file loader's; `where` is "<file>: ".
void CheckOverrideStructure(const nlohmann::json& overrides, const std::string& where) {
  CheckGoldenToleranceShape(overrides, where + "/golden_tolerances");
}

// Band of golden value g: the tolerance plus the rounding of the written value.
double Band(const GoldenTolerance& t, double resolution, double g) {
  const double rounding = resolution > 0.0 ? 0.5 * resolution : 5e-7 * std::abs(g);
  return t.abs + t.rel * std::abs(g) + rounding;
}

size_t ShiftWindows(double shift_s, double window_s) {
  return static_cast<size_t>(std::ceil(shift_s / window_s - 1e-9));
}

// --------------------------------------------------------------- envelope

struct Envelope {
  std::vector<double> min, max;
};

Envelope MakeEnvelope(const Trace& trace, size_t column, size_t window_ticks) {
  Envelope e;
  const size_t rows = trace.num_rows();
  for (size_t start = 0; start < rows; start += window_ticks) {
    const size_t end = std::min(rows, start + window_ticks);
    double lo = trace.at(start, column), hi = lo;
    bool nan = std::isnan(lo);
    for (size_t r = start + 1; r < end; ++r) {
      const double v = trace.at(r, column);
      nan = nan || std::isnan(v);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    const double q = std::numeric_limits<double>::quiet_NaN();
    e.min.push_back(nan ? q : lo);
    e.max.push_back(nan ? q : hi);
  }
  return e;
}

// ----------------------------------------------------------- comparison

struct SeriesCheck {
  size_t failed = 0;
  /// Per window: 1 if this side is out of band there.
  std::vector<char> out_of_band;
  size_t first = 0;
  size_t worst = 0;
  double worst_dev = -1.0, worst_run = 0.0, worst_golden = 0.0, worst_band = 0.0;
};

// One side (min or max) of one signal: every run window value needs a golden
// value within band at a window within ±k, and every golden window value a
// run value (so a peak that vanished fails as well as one that appeared).
void CheckSeries(const std::vector<double>& run, const std::vector<double>& golden,
                 const GoldenTolerance& tol, double resolution, size_t k, SeriesCheck* out) {
  const size_t n = std::min(run.size(), golden.size());
  out->out_of_band.assign(n, 0);
  auto consider = [&](size_t i, double r, double g, double band) {
    double dev = std::abs(r - g);
    if (std::isnan(dev)) dev = std::numeric_limits<double>::infinity();
    if (out->failed == 0 || i < out->first) out->first = i;
    if (dev > out->worst_dev) {
      out->worst_dev = dev;
      out->worst = i;
      out->worst_run = r;
      out->worst_golden = g;
      out->worst_band = band;
    }
  };
  for (size_t i = 0; i < n; ++i) {
    const size_t lo = i >= k ? i - k : 0, hi = std::min(n - 1, i + k);
    // Run value against nearby golden values.
    double best = std::numeric_limits<double>::infinity();
    size_t best_j = i;
    for (size_t j = lo; j <= hi; ++j) {
      const double excess = std::abs(run[i] - golden[j]) - Band(tol, resolution, golden[j]);
      if (excess < best) best = excess, best_j = j;
    }
    bool fail = !(best <= 0.0);
    double fr = run[i], fg = golden[best_j], fb = Band(tol, resolution, golden[best_j]);
    // Golden value against nearby run values.
    const double band_i = Band(tol, resolution, golden[i]);
    best = std::numeric_limits<double>::infinity();
    best_j = i;
    for (size_t j = lo; j <= hi; ++j) {
      const double excess = std::abs(run[j] - golden[i]) - band_i;
      if (excess < best) best = excess, best_j = j;
    }
    if (!(best <= 0.0) && (!fail || std::abs(run[best_j] - golden[i]) > std::abs(fr - fg))) {
      fail = true;
      fr = run[best_j];
      fg = golden[i];
      fb = band_i;
    }
    if (fail) {
      consider(i, fr, fg, fb);
      ++out->failed;
      out->out_of_band[i] = 1;
    }
  }
}

std::string TimeText(double t) { return FormatNumber(std::nearbyint(t / 1e-6) * 1e-6); }

// ------------------------------------------------------------------ text

nlohmann::json MetadataJson(const GoldenMetadata& m) {
  return {{"case_name", m.case_name},
          {"controller", m.controller},
          {"faultbench_version", m.faultbench_version},
          {"git_commit", m.git_commit},
          {"bullet_version", m.bullet_version},
          {"compiler", m.compiler},
          {"control_dt_s", m.control_dt_s},
          {"physics_substeps", m.physics_substeps},
          {"case_sha256", m.case_sha256},
          {"controller_params_sha256", m.controller_params_sha256},
          {"trace_rows", m.trace_rows}};
}

// Metadata keys in file order: what must match first, then provenance.
constexpr const char* kMetadataKeys[] = {
    "case_name",    "controller",       "case_sha256", "controller_params_sha256",
    "control_dt_s", "physics_substeps", "trace_rows",  "faultbench_version",
    "git_commit",   "bullet_version",   "compiler"};

std::string Provenance(const GoldenMetadata& m) {
  return "faultbench " + m.faultbench_version + ", commit " + m.git_commit + ", Bullet " +
         m.bullet_version + ", compiler " + m.compiler;
}

std::string Quote(const std::string& s) { return nlohmann::json(s).dump(); }

// Splits text into lines; `*complete` is false when the last line has no
// end of line.
std::vector<std::string_view> SplitLines(std::string_view text, bool* complete) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  while (start < text.size()) {
    const size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) {
      lines.push_back(text.substr(start));
      *complete = false;
      return lines;
    }
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  *complete = true;
  return lines;
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

std::string Clip(std::string_view s) {
  return s.size() <= 40 ? std::string(s) : std::string(s.substr(0, 40)) + "...";
}

// Length of the valid UTF-8 sequence at s[i] (1-4), or 0 if it is not one
// (overlong forms, surrogates and code points over U+10FFFF are invalid).
size_t Utf8SequenceLength(std::string_view s, size_t i) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  size_t n = 0;
  unsigned int cp = 0;
  if (c >= 0xC2 && c <= 0xDF) n = 2, cp = c & 0x1Fu;
  else if (c >= 0xE0 && c <= 0xEF) n = 3, cp = c & 0x0Fu;
  else if (c >= 0xF0 && c <= 0xF4) n = 4, cp = c & 0x07u;
  else return 0;
  if (i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0u) != 0x80u) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3Fu);
  }
  if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF))) return 0;
  if (cp >= 0xD800 && cp <= 0xDFFF) return 0;
  return n;
}

// `s` as valid UTF-8 without control characters: every invalid byte and
// every control byte but tab is written as \xNN, so a message about a
// corrupt file can always be stored in a JSON summary.
std::string Printable(std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const size_t n = Utf8SequenceLength(s, i);
    if (n == 0 || (n == 1 && ((c < 0x20 && c != '\t') || c == 0x7F))) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xFu];
      ++i;
    } else {
      out.append(s.substr(i, n));
      i += n;
    }
  }
  return out;
}

// Typed fields of the header JSON. A wrong type, a fraction where an integer
// is stored or a value out of range is a HeaderError naming the field.
struct HeaderError {
  std::string message;
};

const nlohmann::json& Field(const nlohmann::json& object, const char* key,
                            const std::string& where) {
  if (!object.is_object()) throw HeaderError{where + " is not a JSON object"};
  const auto it = object.find(key);
  if (it == object.end()) throw HeaderError{where + "/" + key + " is missing"};
  return *it;
}

std::string ClippedDump(const nlohmann::json& value) {
  if (value.is_structured()) return value.is_object() ? "an object" : "an array";
  return Clip(value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

std::string StringField(const nlohmann::json& object, const char* key, const std::string& where) {
  const nlohmann::json& v = Field(object, key, where);
  if (!v.is_string()) {
    throw HeaderError{where + "/" + key + " = " + ClippedDump(v) + ": must be a string"};
  }
  return v.get<std::string>();
}

double FiniteField(const nlohmann::json& object, const char* key, const std::string& where) {
  const nlohmann::json& v = Field(object, key, where);
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw HeaderError{where + "/" + key + " = " + ClippedDump(v) + ": must be a finite number"};
  }
  return v.get<double>();
}

// An integer in [lo, hi], written without a fraction or exponent.
std::uint64_t IntegerField(const nlohmann::json& object, const char* key, const std::string& where,
                           std::uint64_t lo, std::uint64_t hi) {
  const nlohmann::json& v = Field(object, key, where);
  if (!v.is_number_unsigned() || v.get<std::uint64_t>() < lo || v.get<std::uint64_t>() > hi) {
    throw HeaderError{where + "/" + key + " = " + ClippedDump(v) + ": must be an integer in [" +
                      std::to_string(lo) + ", " + std::to_string(hi) + "]"};
  }
  return v.get<std::uint64_t>();
}

std::string CsvHeader(const std::vector<GoldenSignal>& signals) {
  std::string h = "t_s";
  for (const GoldenSignal& s : signals) h += "," + s.name + "_min," + s.name + "_max";
  return h;
}

nlohmann::json MetricTolerancesJson(const nlohmann::json& metrics) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, value] : metrics.items()) {
    const std::optional<GoldenTolerance> t = MetricTolerance(name);
    if (t && (value.is_number() || value.is_null())) {
      out[name] = {{"abs", t->abs}, {"rel", t->rel}};
    } else {
      out[name] = "exact";
    }
  }
  return out;
}

}  // namespace

// ================================================================ public

nlohmann::json GoldenComparison::ToJson() const {
  return {{"pass", pass}, {"failures", failures}, {"provenance", provenance}};
}

std::string GoldenComparison::Summary() const {
  std::string out;
  for (const std::string& f : failures) out += f + "\n";
  return out;
}

std::vector<std::string> SelectGoldenSignals(const std::vector<std::string>& columns) {
  std::vector<std::string> out;
  for (const std::string& c : columns) {
    if (FamilyOf(c)) out.push_back(c);
  }
  return out;
}

GoldenTolerance DefaultGoldenTolerance(const std::string& signal) {
  return FamilyOrThrow(signal).tolerance;
}

std::string GoldenSignalUnit(const std::string& signal) { return FamilyOrThrow(signal).unit; }

GoldenTolerance GoldenToleranceFor(const std::string& signal, const nlohmann::json& overrides) {
  GoldenTolerance t = DefaultGoldenTolerance(signal);
  if (!overrides.is_object() || !overrides.contains(signal)) return t;
  const nlohmann::json& o = overrides.at(signal);
  if (o.contains("abs")) t.abs = o.at("abs").get<double>();
  if (o.contains("rel")) t.rel = o.at("rel").get<double>();
  if (o.contains("shift_s")) t.shift_s = o.at("shift_s").get<double>();
  return t;
}

double GoldenResolution(const GoldenTolerance& tolerance) {
  if (!(tolerance.abs > 0.0)) return 0.0;
  // Snap the exponent so abs = 1 gives exactly 0.01, not 0.00999...
  const double exponent = std::floor(std::log10(tolerance.abs / 100.0) + 1e-9);
  return std::pow(10.0, exponent);
}

void ValidateToleranceOverrides(const nlohmann::json& overrides,
                                const std::vector<std::string>& known_signals,
                                const std::string& where) {
  CheckOverrideStructure(overrides, where);
  const std::set<std::string> known(known_signals.begin(), known_signals.end());
  for (const auto& [signal, entry] : overrides.items()) {
    if (known.count(signal) == 0) {
      throw InputError(where + "/golden_tolerances/" + JsonPointerToken(signal) +
                       ": unknown signal; known: " +
                       Join(std::vector<std::string>(known.begin(), known.end())));
    }
  }
}

std::optional<GoldenTolerance> MetricTolerance(const std::string& metric) {
  if (EndsWith(metric, "_n")) return GoldenTolerance{0.5, 0.05, 0.0};
  if (EndsWith(metric, "_j")) return GoldenTolerance{0.01, 0.05, 0.0};
  if (EndsWith(metric, "_s")) return GoldenTolerance{0.05, 0.0, 0.0};
  if (EndsWith(metric, "_m")) return GoldenTolerance{0.0002, 0.0, 0.0};
  if (EndsWith(metric, "_w")) return GoldenTolerance{0.05, 0.05, 0.0};
  return std::nullopt;
}

Golden MakeGolden(const Trace& trace, const nlohmann::json& metrics, const GoldenMetadata& metadata,
                  const nlohmann::json& tolerance_overrides, double window_s) {
  CheckOverrideStructure(tolerance_overrides, metadata.case_name + ": ");
  FB_CHECK(metrics.is_object(), "golden metrics must be a JSON object");
  FB_CHECK(trace.HasColumn("t_s"), "golden of a trace without t_s");
  FB_CHECK(trace.num_rows() > 0, "golden of an empty trace");
  FB_CHECK(metadata.control_dt_s > 0.0, "control_dt_s = " << metadata.control_dt_s);
  const double ticks = window_s / metadata.control_dt_s;
  const double rounded = std::nearbyint(ticks);
  FB_CHECK(rounded >= 1.0 && std::abs(ticks - rounded) < 1e-6,
           "golden window " << window_s << " s is not a whole number of " << metadata.control_dt_s
                            << " s ticks");
  Golden g;
  g.metadata = metadata;
  g.metadata.trace_rows = trace.num_rows();
  g.window_s = window_s;
  g.window_ticks = static_cast<std::uint64_t>(rounded);
  const size_t t_col = trace.ColumnIndex("t_s");
  for (size_t r = 0; r < trace.num_rows(); r += g.window_ticks) {
    g.window_t_s.push_back(Requantize(trace.at(r, t_col), kTimeResolutionS));
  }
  for (const std::string& name : SelectGoldenSignals(trace.columns())) {
    GoldenSignal s;
    s.name = name;
    s.unit = GoldenSignalUnit(name);
    s.tolerance = GoldenToleranceFor(name, tolerance_overrides);
    s.resolution = GoldenResolution(s.tolerance);
    Envelope e = MakeEnvelope(trace, trace.ColumnIndex(name), g.window_ticks);
    for (size_t i = 0; i < e.min.size(); ++i) {
      FB_CHECK(std::isfinite(e.min[i]) && std::isfinite(e.max[i]),
               "golden signal " << name << " is not finite at t = " << g.window_t_s[i]
                                << " s; a run that diverged cannot be blessed");
      s.min.push_back(Requantize(e.min[i], s.resolution));
      s.max.push_back(Requantize(e.max[i], s.resolution));
    }
    g.signals.push_back(std::move(s));
  }
  g.metrics = metrics;
  g.metric_tolerances = MetricTolerancesJson(metrics);
  return g;
}

GoldenComparison CompareToGolden(const Golden& golden, const Trace& trace,
                                 const nlohmann::json& metrics, const GoldenMetadata& run_meta,
                                 const nlohmann::json& tolerance_overrides,
                                 const std::string& early_stop) {
  CheckOverrideStructure(tolerance_overrides, run_meta.case_name + ": ");
  GoldenComparison c;
  c.provenance =
      "golden made with " + Provenance(golden.metadata) + "; this run: " + Provenance(run_meta);
  auto fail = [&c](std::string message) {
    c.pass = false;
    c.failures.push_back(std::move(message));
  };

  // Metadata that makes the comparison valid. The run's row count is the
  // trace's own.
  GoldenMetadata run = run_meta;
  run.trace_rows = trace.num_rows();
  const nlohmann::json gm = MetadataJson(golden.metadata), rm = MetadataJson(run);
  std::vector<std::string> mismatched;
  for (const char* key : {"case_name", "controller", "case_sha256", "controller_params_sha256",
                          "control_dt_s", "physics_substeps", "trace_rows"}) {
    if (gm.at(key) != rm.at(key)) {
      mismatched.push_back(key);
      fail(std::string("metadata ") + key + ": golden " + gm.at(key).dump() + ", run " +
           rm.at(key).dump());
    }
  }
  // On any failure the provenance is the last line, so a reviewer reading
  // only the failures still sees what made the golden.
  auto finish = [&c]() {
    if (!c.pass) c.failures.push_back(c.provenance);
    return c;
  };
  // Only the length differs: one of the two runs stopped early (the reflex,
  // an error). That is not another case: say so, and compare the windows
  // both cover completely, so the reviewer sees whether the run had already
  // left its golden before it stopped.
  const bool only_length = mismatched.size() == 1 && mismatched[0] == "trace_rows";
  if (!c.pass && !only_length) {
    fail(
        "signals and metrics not compared: the golden was made for a different case, "
        "controller or bench setting; review the change and bless again");
    return finish();
  }
  size_t windows = golden.window_t_s.size();
  if (only_length) {
    c.failures.clear();
    const std::uint64_t run_rows = run.trace_rows, golden_rows = golden.metadata.trace_rows;
    const double dt = golden.metadata.control_dt_s;
    windows = std::min<size_t>(windows, static_cast<size_t>(std::min(run_rows, golden_rows) /
                                                             golden.window_ticks));
    const std::string ends = "ends at t = " + TimeText(static_cast<double>(run_rows) * dt) +
                             " s (" + std::to_string(run_rows) + " rows), the golden's at t = " +
                             TimeText(static_cast<double>(golden_rows) * dt) + " s (" +
                             std::to_string(golden_rows) + " rows)";
    const std::string compared =
        "; signals compared over the " + std::to_string(windows) +
        " windows both cover completely (up to t = " +
        TimeText(static_cast<double>(windows * golden.window_ticks) * dt) +
        " s), metrics not compared (they are of the whole run)";
    if (run_rows < golden_rows) {
      fail("early stop: the run " + ends +
           (early_stop.empty() ? std::string() : "; the run stopped early: " + early_stop) +
           compared);
    } else {
      fail("the golden's run stopped early: this run " + ends +
           "; review the change and bless again" + compared);
    }
  }

  // Signals present on one side only.
  const std::vector<std::string> run_signals = SelectGoldenSignals(trace.columns());
  const std::set<std::string> run_set(run_signals.begin(), run_signals.end());
  std::set<std::string> golden_set;
  for (const GoldenSignal& s : golden.signals) {
    golden_set.insert(s.name);
    if (run_set.count(s.name) == 0) fail(s.name + ": in the golden but not in the run's trace");
  }
  for (const std::string& name : run_signals) {
    if (golden_set.count(name) == 0) fail(name + ": in the run's trace but not in the golden");
  }

  // Envelopes. A developer fixes the earliest divergence first (the later
  // ones often follow from it), so the signals out of band are listed by
  // the time they first leave their band, earliest first (column order
  // between equal times).
  std::vector<std::pair<size_t, std::string>> out_of_band;
  for (const GoldenSignal& s : golden.signals) {
    if (run_set.count(s.name) == 0) continue;
    const GoldenTolerance tol = GoldenToleranceFor(s.name, tolerance_overrides);
    Envelope e = MakeEnvelope(trace, trace.ColumnIndex(s.name), golden.window_ticks);
    FB_CHECK(e.min.size() == golden.window_t_s.size() || only_length,
             "run has " << e.min.size() << " windows, golden " << golden.window_t_s.size());
    FB_CHECK(e.min.size() >= windows, "run has " << e.min.size() << " windows, " << windows
                                                 << " compared");
    e.min.resize(windows);
    e.max.resize(windows);
    const std::vector<double> golden_min(s.min.begin(), s.min.begin() + windows);
    const std::vector<double> golden_max(s.max.begin(), s.max.begin() + windows);
    const size_t k = ShiftWindows(tol.shift_s, golden.window_s);
    // The rounding allowance is the bench's own resolution for this
    // tolerance, never the one written in the golden (a golden that claimed
    // a huge resolution would otherwise widen every band).
    const double resolution = GoldenResolution(tol);
    SeriesCheck lo, hi;
    CheckSeries(e.min, golden_min, tol, resolution, k, &lo);
    CheckSeries(e.max, golden_max, tol, resolution, k, &hi);
    if (lo.failed + hi.failed == 0) continue;
    size_t first = 0;
    if (lo.failed > 0 && hi.failed > 0) {
      first = std::min(lo.first, hi.first);
    } else {
      first = lo.failed > 0 ? lo.first : hi.first;
    }
    const bool max_worse = hi.failed > 0 && (lo.failed == 0 || hi.worst_dev >= lo.worst_dev);
    const SeriesCheck& w = max_worse ? hi : lo;
    size_t out_windows = 0;
    for (size_t i = 0; i < windows; ++i) out_windows += lo.out_of_band[i] | hi.out_of_band[i];
    out_of_band.emplace_back(
        first, s.name + ": leaves its band first at t = " + TimeText(golden.window_t_s[first]) +
                   " s; largest deviation " + Short(w.worst_dev) + " " + s.unit +
                   " at t = " + TimeText(golden.window_t_s[w.worst]) + " s (window " +
                   (max_worse ? "max" : "min") + ": run " + Short(w.worst_run) + ", golden " +
                   Short(w.worst_golden) + ", band ±" + Short(w.worst_band) + "); out of band in " +
                   std::to_string(out_windows) + " of " + std::to_string(windows) + " windows");
  }
  std::stable_sort(out_of_band.begin(), out_of_band.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [first, message] : out_of_band) fail(std::move(message));
  if (only_length) return finish();

  // Metrics.
  std::set<std::string> names;
  for (const auto& [name, v] : golden.metrics.items()) names.insert(name);
  if (metrics.is_object()) {
    for (const auto& [name, v] : metrics.items()) names.insert(name);
  }
  for (const std::string& name : names) {
    const bool in_golden = golden.metrics.contains(name);
    const bool in_run = metrics.is_object() && metrics.contains(name);
    if (!in_run) {
      fail("metric " + name + ": in the golden but not in the run");
      continue;
    }
    if (!in_golden) {
      fail("metric " + name + ": in the run but not in the golden");
      continue;
    }
    const nlohmann::json& g = golden.metrics.at(name);
    const nlohmann::json& r = metrics.at(name);
    const std::optional<GoldenTolerance> tol = MetricTolerance(name);
    if (g.is_number() && r.is_number() && tol) {
      const double gv = g.get<double>(), rv = r.get<double>();
      const double band = tol->abs + tol->rel * std::abs(gv);
      if (!(std::abs(rv - gv) <= band)) {
        fail("metric " + name + ": run " + Short(rv) + ", golden " + Short(gv) + ", deviation " +
             Short(std::abs(rv - gv)) + " (band ±" + Short(band) + ")");
      }
    } else if (g != r) {
      fail("metric " + name + ": run " + r.dump() + ", golden " + g.dump() +
           (g.is_null() != r.is_null() ? " (the event happened in one and not the other)"
                                       : " (compared exactly)"));
    }
  }
  return finish();
}

std::string GoldenToText(const Golden& g) {
  std::string out = "{\n";
  const nlohmann::json meta = MetadataJson(g.metadata);
  for (const char* key : kMetadataKeys) {
    out += Quote(key) + ": " + meta.at(key).dump() + ",\n";
  }
  out += "\"window_s\": " + nlohmann::json(g.window_s).dump() + ",\n";
  out += "\"window_ticks\": " + nlohmann::json(g.window_ticks).dump() + ",\n";
  out += "\"windows\": " + std::to_string(g.window_t_s.size()) + ",\n";
  auto object_lines = [&out](const char* key, const nlohmann::json& object) {
    out += Quote(key) + ": {";
    bool first = true;
    for (const auto& [name, value] : object.items()) {
      out += first ? "\n " : ",\n ";
      out += Quote(name) + ": " + value.dump();
      first = false;
    }
    out += "\n},\n";
  };
  object_lines("metrics", g.metrics);
  object_lines("metric_tolerances", g.metric_tolerances);
  if (g.metadata.model.is_object()) object_lines("model", g.metadata.model);
  out += "\"signals\": [";
  for (size_t i = 0; i < g.signals.size(); ++i) {
    const GoldenSignal& s = g.signals[i];
    out += i == 0 ? "\n " : ",\n ";
    out += "{\"name\": " + Quote(s.name) + ", \"unit\": " + Quote(s.unit) +
           ", \"abs\": " + nlohmann::json(s.tolerance.abs).dump() +
           ", \"rel\": " + nlohmann::json(s.tolerance.rel).dump() +
           ", \"shift_s\": " + nlohmann::json(s.tolerance.shift_s).dump() +
           ", \"resolution\": " + nlohmann::json(s.resolution).dump() + "}";
  }
  out += "\n]\n}\n";
  out += CsvHeader(g.signals) + "\n";
  for (size_t w = 0; w < g.window_t_s.size(); ++w) {
    out += FormatValue(g.window_t_s[w], kTimeResolutionS);
    for (const GoldenSignal& s : g.signals) {
      out += ',';
      out += FormatValue(s.min[w], s.resolution);
      out += ',';
      out += FormatValue(s.max[w], s.resolution);
    }
    out += '\n';
  }
  return std::string(kFormatTag) + std::string(kChecksumKey) + Sha256Hex(out) + "\n" + out;
}

std::optional<Golden> ParseGolden(const std::string& text, const std::string& source,
                                  std::string* error) {
  auto failed = [&](const std::string& message) -> std::optional<Golden> {
    if (error != nullptr) *error = Printable(source + ": " + message);
    return std::nullopt;
  };
  bool complete = true;
  const std::vector<std::string_view> lines = SplitLines(text, &complete);
  for (size_t i = 0; i < lines.size(); ++i) {
    if (!lines[i].empty() && lines[i].back() == '\r') {
      return failed("line " + std::to_string(i + 1) +
                    " ends in CR LF: the file was converted on checkout (mark *.golden -text in "
                    ".gitattributes) (unparsable)");
    }
  }
  const std::string_view tag_line = lines.empty() ? std::string_view() : lines[0];
  if (tag_line == kOldFormatTag) {
    return failed("line 1: format v1 (no checksum) is no longer read: re-bless it with "
                  "`faultbench bless`");
  }
  if (!StartsWith(tag_line, kFormatTag)) {
    return failed("line 1: expected '" + std::string(kFormatTag) + kChecksumKey.data() +
                  "<sha256>', got '" + Clip(tag_line) +
                  "': not a faultbench golden file (unparsable)");
  }
  // The checksum covers every byte after line 1; a hand edit (or any bit
  // flip) anywhere in the file fails here, before its content is trusted.
  const std::string_view recorded = tag_line.substr(kFormatTag.size());
  const std::string actual = Sha256Hex(std::string_view(text).substr(
      std::min(text.size(), tag_line.size() + 1)));
  const bool well_formed = StartsWith(recorded, kChecksumKey) &&
                           recorded.size() == kChecksumKey.size() + 64 &&
                           recorded.substr(kChecksumKey.size()).find_first_not_of(
                               "0123456789abcdef") == std::string_view::npos;
  if (!well_formed) {
    return failed("edited or corrupt (checksum: line 1 should end in" + std::string(kChecksumKey) +
                  " and 64 lower-case hex digits, got '" + Clip(recorded) + "'); re-bless");
  }
  if (recorded.substr(kChecksumKey.size()) != actual) {
    return failed("edited or corrupt (checksum " +
                  std::string(recorded.substr(kChecksumKey.size(), 12)) +
                  "... in line 1, content " + actual.substr(0, 12) + "...); re-bless");
  }
  if (lines.size() < 2 || lines[1] != "{") {
    return failed("line 2: expected '{' opening the header JSON (unparsable)");
  }
  size_t close = 1;
  while (close < lines.size() && lines[close] != "}") ++close;
  if (close >= lines.size()) return failed("header JSON is not closed by a '}' line: truncated");
  std::string json_text;
  for (size_t i = 1; i <= close; ++i) json_text.append(lines[i]).push_back('\n');

  Golden g;
  const std::string where = "lines 2-" + std::to_string(close + 1) + ": header";
  // Rows the file can hold: a header count above this is corrupt, and is
  // rejected before anything is allocated for it.
  const std::uint64_t max_rows = lines.size();
  std::uint64_t windows = 0;
  try {
    const nlohmann::json h = nlohmann::json::parse(json_text);
    GoldenMetadata& m = g.metadata;
    m.case_name = StringField(h, "case_name", where);
    m.controller = StringField(h, "controller", where);
    m.faultbench_version = StringField(h, "faultbench_version", where);
    m.git_commit = StringField(h, "git_commit", where);
    m.bullet_version = StringField(h, "bullet_version", where);
    m.compiler = StringField(h, "compiler", where);
    m.control_dt_s = FiniteField(h, "control_dt_s", where);
    if (!(m.control_dt_s > 0.0)) {
      throw HeaderError{where + "/control_dt_s = " + ClippedDump(h.at("control_dt_s")) +
                        ": must be > 0"};
    }
    m.physics_substeps = static_cast<int>(IntegerField(h, "physics_substeps", where, 1, 1000000));
    m.case_sha256 = StringField(h, "case_sha256", where);
    m.controller_params_sha256 = StringField(h, "controller_params_sha256", where);
    g.window_ticks = IntegerField(h, "window_ticks", where, 1, max_rows * 1000000);
    // At most one row per window and one window per line of the file.
    m.trace_rows = IntegerField(h, "trace_rows", where, 1, max_rows * g.window_ticks);
    windows = IntegerField(h, "windows", where, 1, max_rows);
    g.window_s = FiniteField(h, "window_s", where);
    const std::uint64_t expected_windows =
        m.trace_rows / g.window_ticks + (m.trace_rows % g.window_ticks != 0 ? 1 : 0);
    if (windows != expected_windows) {
      return failed("header: windows = " + std::to_string(windows) +
                    ", window_ticks = " + std::to_string(g.window_ticks) + " and trace_rows = " +
                    std::to_string(m.trace_rows) + " do not agree (unparsable)");
    }
    const double window_from_ticks = static_cast<double>(g.window_ticks) * m.control_dt_s;
    if (!(std::abs(g.window_s - window_from_ticks) <= 1e-9 * window_from_ticks)) {
      return failed("header: window_s = " + Short(g.window_s) + " is not window_ticks " +
                    std::to_string(g.window_ticks) + " x control_dt_s " + Short(m.control_dt_s) +
                    " (unparsable)");
    }
    g.window_t_s.reserve(windows);
    if (h.contains("model")) {
      // Informational (GoldenMetadata::model); absent in older goldens.
      if (!h.at("model").is_object()) {
        throw HeaderError{where + "/model = " + ClippedDump(h.at("model")) +
                          ": must be an object (the run's modelling parameters)"};
      }
      m.model = h.at("model");
    }
    g.metrics = Field(h, "metrics", where);
    g.metric_tolerances = Field(h, "metric_tolerances", where);
    if (!g.metrics.is_object() || !g.metric_tolerances.is_object()) {
      return failed("header: metrics and metric_tolerances must be objects (unparsable)");
    }
    for (const auto& [name, value] : g.metrics.items()) {
      if (value.is_structured()) {
        throw HeaderError{where + "/metrics/" + Clip(name) +
                          ": must be a number, string, boolean or null"};
      }
    }
    const nlohmann::json& signals = Field(h, "signals", where);
    if (!signals.is_array()) throw HeaderError{where + "/signals: must be an array"};
    std::set<std::string> names;
    for (size_t i = 0; i < signals.size(); ++i) {
      const nlohmann::json& js = signals[i];
      const std::string at = where + "/signals/" + std::to_string(i);
      GoldenSignal s;
      s.name = StringField(js, "name", at);
      if (!FamilyOf(s.name)) {
        throw HeaderError{at + "/name = '" + Clip(s.name) + "': not a golden signal"};
      }
      if (!names.insert(s.name).second) {
        throw HeaderError{at + "/name = '" + Clip(s.name) + "': listed twice"};
      }
      s.unit = StringField(js, "unit", at);
      // Informational: the comparison takes tolerances and resolution from
      // the bench and the case, never from the golden.
      s.tolerance.abs = FiniteField(js, "abs", at);
      s.tolerance.rel = FiniteField(js, "rel", at);
      s.tolerance.shift_s = FiniteField(js, "shift_s", at);
      s.resolution = FiniteField(js, "resolution", at);
      s.min.reserve(windows);
      s.max.reserve(windows);
      g.signals.push_back(std::move(s));
    }
  } catch (const HeaderError& e) {
    return failed(e.message + " (unparsable)");
  } catch (const nlohmann::json::exception& e) {
    return failed("lines 2-" + std::to_string(close + 1) + ": bad header JSON: " + e.what() +
                  " (unparsable)");
  }

  // CSV header.
  const size_t header_line = close + 1;
  if (header_line >= lines.size()) return failed("no CSV header after the JSON: truncated");
  const std::string expected = CsvHeader(g.signals);
  if (lines[header_line] != expected) {
    const std::vector<std::string_view> got = SplitFields(lines[header_line]);
    const std::vector<std::string_view> want = SplitFields(expected);
    size_t i = 0;
    while (i < got.size() && i < want.size() && got[i] == want[i]) ++i;
    return failed("line " + std::to_string(header_line + 1) + ": CSV column " +
                  std::to_string(i + 1) + " is '" +
                  Clip(i < got.size() ? got[i] : std::string_view("(none)")) + "', the signal " +
                  "list says '" + Clip(i < want.size() ? want[i] : std::string_view("(none)")) +
                  "' (unparsable)");
  }
  const std::vector<std::string_view> columns = SplitFields(expected);

  // Rows.
  const size_t first_row = header_line + 1;
  const size_t rows = lines.size() - first_row;
  for (size_t w = 0; w < rows; ++w) {
    const size_t line_no = first_row + w + 1;
    const bool last = w + 1 == rows;
    if (w >= windows) {
      return failed("line " + std::to_string(line_no) + ": more rows than the header's " +
                    std::to_string(windows) + " windows (unparsable)");
    }
    const std::vector<std::string_view> fields = SplitFields(lines[first_row + w]);
    if (fields.size() < columns.size() && last) {
      return failed("line " + std::to_string(line_no) + ": short last row (" +
                    std::to_string(fields.size()) + " of " + std::to_string(columns.size()) +
                    " fields): truncated");
    }
    if (fields.size() != columns.size()) {
      return failed("line " + std::to_string(line_no) + ": " + std::to_string(fields.size()) +
                    " fields, expected " + std::to_string(columns.size()) + " (unparsable)");
    }
    if (last && !complete) {
      return failed("line " + std::to_string(line_no) + ": last row has no end of line: truncated");
    }
    for (size_t f = 0; f < fields.size(); ++f) {
      double v = 0.0;
      if (!ParseDouble(fields[f], &v)) {
        return failed("line " + std::to_string(line_no) + ", column " + std::to_string(f + 1) +
                      " (" + std::string(columns[f]) + "): bad number '" + Clip(fields[f]) +
                      "' (unparsable)");
      }
      if (f == 0) {
        g.window_t_s.push_back(v);
      } else {
        GoldenSignal& s = g.signals[(f - 1) / 2];
        ((f - 1) % 2 == 0 ? s.min : s.max).push_back(v);
      }
    }
  }
  if (rows < windows) {
    return failed(std::to_string(rows) + " of the header's " + std::to_string(windows) +
                  " window rows: truncated");
  }
  return g;
}

void WriteGolden(const std::filesystem::path& path, const Golden& golden) {
  const std::string text = GoldenToText(golden);
  if (text.size() > kGoldenMaxBytes) {
    throw InputError(path.string() + ": golden would be " + std::to_string(text.size()) +
                     " bytes, over the " + std::to_string(kGoldenMaxBytes) +
                     "-byte limit; use a longer window or fewer signals");
  }
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) throw IoError(path.parent_path().string() + ": cannot create folder: " + ec.message());
  // Every write, the fsync and the close checked; a golden is never left
  // half-written where a later run would read it (it fails its checksum,
  // but the approved one it replaced would be gone).
  WriteFileAtomically(path, text);
}

std::optional<Golden> ReadGolden(const std::filesystem::path& path, std::string* error) {
  auto failed = [&](const std::string& message) -> std::optional<Golden> {
    if (error != nullptr) *error = message;
    return std::nullopt;
  };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    std::string controller = path.filename().string();
    if (EndsWith(controller, ".golden")) controller.resize(controller.size() - 7);
    return failed("no golden file " + path.string() + ": bless it with `faultbench bless --case " +
                  path.parent_path().filename().string() + " --controller " + controller + "`");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return failed(path.string() + ": cannot read golden file: " + ec.message());
  if (size > kGoldenMaxBytes) {
    return failed(path.string() + ": golden file is " + std::to_string(size) + " bytes, over the " +
                  std::to_string(kGoldenMaxBytes) + "-byte (1 MiB) limit");
  }
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return failed(path.string() + ": cannot read golden file");
  return ParseGolden(text, path.string(), error);
}

std::filesystem::path GoldenPath(const std::filesystem::path& golden_dir,
                                 const std::string& case_name, const std::string& controller) {
  return golden_dir / case_name / (controller + ".golden");
}

std::filesystem::path UnapprovedPath(const std::filesystem::path& golden_dir,
                                     const std::string& case_name, const std::string& controller) {
  return golden_dir / case_name / (controller + ".unapproved.golden");
}

std::string DescribeBlessChange(const std::optional<Golden>& before, const Golden& after) {
  const GoldenMetadata& m = after.metadata;
  std::string out = "bless " + m.case_name + " x " + m.controller + ": ";
  if (!before) {
    out += "new golden (" + std::to_string(after.window_t_s.size()) + " windows of " +
           FormatNumber(after.window_s) + " s, " + std::to_string(after.signals.size()) +
           " signals), made with " + Provenance(m) + "\n  metrics:\n";
    for (const auto& [name, value] : after.metrics.items()) {
      out += "    " + name + ": " + value.dump() + "\n";
    }
    return out;
  }
  out += "replaces the golden made with " + Provenance(before->metadata) + "; new one made with " +
         Provenance(m) + "\n";
  const nlohmann::json bm = MetadataJson(before->metadata), am = MetadataJson(m);
  for (const char* key : kMetadataKeys) {
    if (bm.at(key) != am.at(key)) {
      out += std::string("  metadata ") + key + ": " + bm.at(key).dump() + " -> " +
             am.at(key).dump() + "\n";
    }
  }
  out += "  metrics (before -> after):\n";
  std::set<std::string> names;
  for (const auto& [name, v] : before->metrics.items()) names.insert(name);
  for (const auto& [name, v] : after.metrics.items()) names.insert(name);
  for (const std::string& name : names) {
    const nlohmann::json b = before->metrics.contains(name) ? before->metrics.at(name) : "(absent)";
    const nlohmann::json a = after.metrics.contains(name) ? after.metrics.at(name) : "(absent)";
    out += "    " + name + ": " + b.dump() + " -> " + a.dump();
    if (a == b) {
      out += " (unchanged)";
    } else if (a.is_number() && b.is_number()) {
      const double d = a.get<double>() - b.get<double>();
      out += std::string(" (") + (d >= 0 ? "+" : "") + Short(d) + ")";
    }
    out += "\n";
  }
  std::set<std::string> old_names, new_names;
  for (const GoldenSignal& s : before->signals) old_names.insert(s.name);
  for (const GoldenSignal& s : after.signals) new_names.insert(s.name);
  for (const GoldenSignal& s : after.signals) {
    if (old_names.count(s.name) == 0) out += "  signal added: " + s.name + "\n";
  }
  for (const GoldenSignal& s : before->signals) {
    if (new_names.count(s.name) == 0) out += "  signal removed: " + s.name + "\n";
  }
  if (before->window_t_s.size() != after.window_t_s.size() ||
      before->window_ticks != after.window_ticks) {
    out += "  envelopes: window grid changed (" + std::to_string(before->window_t_s.size()) +
           " -> " + std::to_string(after.window_t_s.size()) + " windows), not compared\n";
    return out;
  }
  bool any = false;
  for (const GoldenSignal& a : after.signals) {
    const auto it = std::find_if(before->signals.begin(), before->signals.end(),
                                 [&](const GoldenSignal& b) { return b.name == a.name; });
    if (it == before->signals.end()) continue;
    double worst = -1.0, worst_b = 0.0, worst_a = 0.0, worst_band = 0.0;
    size_t worst_w = 0;
    for (size_t w = 0; w < a.min.size(); ++w) {
      for (const auto& [bv, av] :
           {std::pair{it->min[w], a.min[w]}, std::pair{it->max[w], a.max[w]}}) {
        const double band = Band(a.tolerance, a.resolution, bv);
        const double d = std::abs(av - bv);
        if (d > band && d > worst)
          worst = d, worst_b = bv, worst_a = av, worst_band = band, worst_w = w;
      }
    }
    if (worst >= 0.0) {
      any = true;
      out += "  " + a.name + ": largest change " + Short(worst) + " " + a.unit +
             " at t = " + TimeText(after.window_t_s[worst_w]) + " s (before " + Short(worst_b) +
             ", after " + Short(worst_a) + ", band ±" + Short(worst_band) + ")\n";
    }
  }
  if (!any) out += "  envelopes: every signal within its band of the old golden\n";
  return out;
}

}  // namespace faultbench
