// Golden traces: the reviewed, diffable, peak-preserving reference of one
// case × controller run, its comparison with tolerances, and its writing
// (only by the explicit `bless` command; a test run never writes a golden).
//
// File format (text, `<golden_dir>/<case>/<controller>.golden`):
//
//   # faultbench golden v2 sha256:<64 hex digits>
//   {
//   "case_name": "nominal",
//   ...                               one key per line; "metrics" and
//   "signals": [                      "signals" one entry per line, so a
//    {"name": "tcp_x", ...},          bless shows up as a per-field diff
//   ...
//   ]
//   }
//   t_s,tcp_x_min,tcp_x_max,...
//   0,0.30689,0.30712,...
//
// Line 1 is the format tag and the SHA-256 of every byte after line 1: a
// hand edit or a flipped bit anywhere fails the read ("edited or corrupt
// (checksum ...); re-bless") before any content is trusted; v1 files (no
// checksum) are not read. Then one JSON object (keys in fixed order, up to
// the line that is exactly "}") with the metadata (GoldenMetadata), the
// window (window_s, window_ticks, windows), the run's metrics, the metric
// tolerances, the run's modelling parameters ("model", informational, one
// line per group; absent in goldens blessed before it) and the signal list with each signal's unit, tolerance and
// resolution. Then a CSV header `t_s,<sig>_min,<sig>_max,...` in signal-list
// order, and one row per window: the window's start time and, per signal,
// the smallest and largest value of the trace's rows in the window (the
// envelope), so decimation never hides a one-tick impact peak.
//
// Numbers in the rows are rounded to the signal's resolution (a power of ten
// at most abs/100, see GoldenResolution) and written in the shortest fixed
// form ("27.3", "0", "-0.00012"): rounding costs at most abs/200 of a band,
// and a diff shows only changes a reviewer could care about. Signals whose
// abs tolerance is 0 are written with 7 significant digits. Default window
// 25 ms: the shipped 40 s runs (39–48 default signals) give 390–680 kB, and
// 40 signals of pure noise 790 kB. At 20 ms they would be up to 850 kB, and
// with 7 significant digits everywhere 1.1–1.6 MB: over the limit.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "faultbench/common/trace.h"

namespace faultbench {

/// Default envelope window, s (25 control ticks at 1 kHz).
inline constexpr double kGoldenWindowS = 0.025;
/// Largest golden file accepted by ReadGolden and written by WriteGolden.
inline constexpr std::uintmax_t kGoldenMaxBytes = 1u << 20;

/// Tolerance band of one signal: a run value r matches a golden value g if
/// |r − g| ≤ abs + rel·|g|, at any window within ±shift_s.
struct GoldenTolerance {
  /// Absolute band, in the signal's unit (≥ 0).
  double abs = 0.0;
  /// Relative band, fraction of |golden| (≥ 0).
  double rel = 0.0;
  /// Time-shift tolerance, s (≥ 0): leading or lagging by up to this much
  /// (rounded up to whole windows) passes.
  double shift_s = 0.0;
};

/// Where a golden came from. Fields marked MUST MATCH make a comparison
/// valid; the others are informational and are shown on any failure.
struct GoldenMetadata {
  std::string case_name;                 ///< MUST MATCH
  std::string controller;                ///< MUST MATCH
  std::string faultbench_version;        ///< informational
  std::string git_commit;                ///< informational
  std::string bullet_version;            ///< informational
  std::string compiler;                  ///< informational
  double control_dt_s = 0.001;           ///< MUST MATCH, s
  int physics_substeps = 2;              ///< MUST MATCH
  std::string case_sha256;               ///< MUST MATCH: SHA-256 of the case file bytes
  std::string controller_params_sha256;  ///< MUST MATCH: SHA-256 of params.dump()
  std::uint64_t trace_rows = 0;          ///< MUST MATCH
  /// Informational: the run's effective modelling parameters (the summary's
  /// "model"; faults/README.md). Never compared: the case hash already
  /// covers the keys a case sets. Written as the header's "model" object,
  /// one line per group, after "metric_tolerances"; null (and not written)
  /// when unknown, e.g. in a golden blessed before the key existed.
  nlohmann::json model = nullptr;
};

/// One signal of a golden: its envelope per window.
struct GoldenSignal {
  std::string name;
  /// Unit of the signal's family ("N", "N·m", "m", "J", "W", "1").
  std::string unit;
  GoldenTolerance tolerance;
  /// Rounding step of the written values (GoldenResolution); 0 means 7
  /// significant digits.
  double resolution = 0.0;
  /// Smallest and largest value per window (already rounded as written).
  std::vector<double> min, max;
};

/// A golden trace in memory (what MakeGolden builds and ReadGolden reads).
struct Golden {
  GoldenMetadata metadata;
  /// Window length, s, and in control ticks (trace rows).
  double window_s = kGoldenWindowS;
  std::uint64_t window_ticks = 0;
  /// Start time of each window, s (t_s of its first row).
  std::vector<double> window_t_s;
  std::vector<GoldenSignal> signals;
  /// The run's metrics (MetricsToJson), as they were when blessed.
  nlohmann::json metrics = nlohmann::json::object();
  /// The metric tolerances used: name -> {"abs", "rel"} or "exact".
  nlohmann::json metric_tolerances = nlohmann::json::object();
};

/// Outcome of CompareToGolden.
struct GoldenComparison {
  bool pass = true;
  /// One message per failed field, metric or signal; on failure the last
  /// entry is the provenance line, so it is printed wherever failures are.
  std::vector<std::string> failures;
  /// "golden made with faultbench V, commit X, Bullet B, compiler Y; this
  /// run: ..." — for a reviewer to see on any failure.
  std::string provenance;
  /// {"pass": bool, "failures": [...], "provenance": "..."}.
  nlohmann::json ToJson() const;
  /// The failures one per line, provenance last (empty when passing).
  std::string Summary() const;
};

/// The default golden signals of a trace, in trace column order: every
/// `f_*` column, `m_ext_*`, `tcp_x/y/z`, `e_kin_j`, `p_ctrl_w`, `w_ctrl_j`,
/// `screw_rise_m`, and the `ctl_*` columns ending in `_j`, `_w`, `_n`, plus
/// `ctl_energy_scaling`, `ctl_damping_scaling`, `ctl_power_scaling`.
std::vector<std::string> SelectGoldenSignals(const std::vector<std::string>& columns);

/// Default tolerance of a golden signal by its family:
///   forces N (`f_*`, `ctl_*_n`):            abs 1.0,    rel 0.05, shift 0.02 s
///   moments N·m (`m_ext_*`):                abs 0.1,    rel 0.05, shift 0.02 s
///   positions m (`tcp_x/y/z`):              abs 0.001,  rel 0,    shift 0.02 s
///   screw rise m (`screw_rise_m`):          abs 0.0002, rel 0,    shift 0.02 s
///   energies J (`*_j`):                     abs 0.01,   rel 0.05, shift 0.02 s
///   powers W (`*_w`):                       abs 0.05,   rel 0.05, shift 0.02 s
///   scalings 1 (`ctl_*_scaling`):           abs 0.02,   rel 0,    shift 0.02 s
/// Throws InternalError for a name SelectGoldenSignals would not select.
GoldenTolerance DefaultGoldenTolerance(const std::string& signal);
/// Unit of a golden signal's family (as above).
std::string GoldenSignalUnit(const std::string& signal);
/// The tolerance of `signal`: its default with the fields given in
/// `overrides[signal]` replaced (overrides as ValidateToleranceOverrides
/// accepts; signals absent from it keep their default).
GoldenTolerance GoldenToleranceFor(const std::string& signal, const nlohmann::json& overrides);
/// Rounding step of written values: the largest power of ten ≤ abs/100, or
/// 0 (7 significant digits) when abs is 0.
double GoldenResolution(const GoldenTolerance& tolerance);

/// Checks a case's `golden_tolerances` object: {"<signal>": {"abs": a,
/// "rel": r, "shift_s": s}} with any subset of the three keys, each a finite
/// number ≥ 0. Throws InputError "<where>/golden_tolerances/<sig>: unknown
/// signal; known: a, b, ..." for a name not in `known_signals`, and
/// "<where>/golden_tolerances/<sig>/<key> = v: ..." for a bad key or value.
/// `known_signals` should be the union over the suite's controllers (the
/// `ctl_*` signals differ per controller); MakeGolden and CompareToGolden
/// check only the structure and apply overrides to the signals present.
void ValidateToleranceOverrides(const nlohmann::json& overrides,
                                const std::vector<std::string>& known_signals,
                                const std::string& where);

/// Tolerance of a run metric by its name: `_n` abs 0.5 + rel 0.05, `_j`
/// abs 0.01 + rel 0.05, `_s` abs 0.05, `_m` abs 0.0002, `_w` abs 0.05 +
/// rel 0.05; empty (exact) for any other name and for booleans, strings and
/// nulls. A null against a number is always a failure.
std::optional<GoldenTolerance> MetricTolerance(const std::string& metric);

/// Builds the golden of a run: envelopes of SelectGoldenSignals(trace) over
/// windows of `window_s` (a whole number of control ticks), rounded to each
/// signal's resolution, plus metrics and tolerances. `metrics` is
/// MetricsToJson of the run; `metadata.trace_rows` is set from the trace.
/// Throws InputError for malformed overrides; InternalError for a trace
/// without `t_s`, no rows, a window that is not a whole number of ticks, or
/// a non-finite value in a golden signal (such a run ends in an error
/// verdict and must not be blessed).
Golden MakeGolden(const Trace& trace, const nlohmann::json& metrics, const GoldenMetadata& metadata,
                  const nlohmann::json& tolerance_overrides, double window_s = kGoldenWindowS);

/// Compares a run with a golden. Fails (never throws for a mismatch) on:
/// a MUST MATCH metadata field that differs ("metadata case_sha256: golden
/// X, run Y", and the signals are then not compared) — except when only
/// the trace length differs: one of the two runs stopped early, the first
/// failure says so ("early stop: the run ends at t = ... s (R rows), the
/// golden's at t = ... s (G rows); the run stopped early: <early_stop>; ...",
/// or "the golden's run stopped early: ..."), the signals are compared over
/// the windows both cover completely and the metrics are not compared —, a
/// signal in one but not
/// the other, a window value of the run's envelope with no golden value of
/// the same side (min/max) within its band at any window within ±shift_s, or
/// a golden window value with no such run value (a missing peak), and a
/// metric outside its tolerance or null against a number. Tolerances are the
/// defaults with `tolerance_overrides` (the case's golden_tolerances; the case
/// file's hash is in the metadata, so they are the ones that were blessed).
/// The signals out of band are listed by the time they first leave their
/// band, earliest first (column order between equal times), after the
/// metadata and missing-signal failures and before the metrics.
/// `early_stop` is why the run ended before its duration (the run's status
/// message, e.g. the torque reflex), empty when it ran to the end.
/// Throws InputError only for malformed overrides.
GoldenComparison CompareToGolden(const Golden& golden, const Trace& trace,
                                 const nlohmann::json& metrics, const GoldenMetadata& run_meta,
                                 const nlohmann::json& tolerance_overrides,
                                 const std::string& early_stop = {});

/// The file text of a golden (deterministic: same golden, same bytes).
std::string GoldenToText(const Golden& golden);
/// Parses golden text; `source` names it in messages. Returns empty and sets
/// `*error` (if given; always valid UTF-8, other bytes written as \xNN) for a
/// bad format tag, a checksum that does not match the content ("edited or
/// corrupt (checksum ...); re-bless"), bad JSON, a missing field or one of
/// the wrong type (integers — substeps, rows, windows — must be written as
/// integers, 2.9 is not 2; numbers finite; metrics scalars; signal names
/// golden signals, each once), counts that disagree or exceed what the file
/// can hold (checked before anything is allocated), window_s that is not
/// window_ticks × control_dt_s, a CSV header that does not match the signal
/// list, a bad number (with line and column), fewer rows than the header's
/// window count or a short last row ("truncated"), or extra rows. The
/// tolerances and resolutions in the file are informational: CompareToGolden
/// uses the bench's and the case's.
std::optional<Golden> ParseGolden(const std::string& text, const std::string& source,
                                  std::string* error);

/// Writes GoldenToText to `path` atomically, creating its folder. Throws
/// InputError if the text is over kGoldenMaxBytes, IoError (file and the
/// system's reason) if the folder or the file cannot be written. Only the
/// `bless` command and the mismatch path (UnapprovedPath) call this.
void WriteGolden(const std::filesystem::path& path, const Golden& golden);

/// Reads a golden file. Returns empty with a specific `*error` for a missing
/// file ("no golden file <path>: bless it with `faultbench bless --case <case>
/// --controller <controller>`"), a file over kGoldenMaxBytes, or anything
/// ParseGolden rejects. These are failures of the run's golden check, not
/// bad input: nothing here throws InputError.
std::optional<Golden> ReadGolden(const std::filesystem::path& path, std::string* error);

/// `<golden_dir>/<case>/<controller>.golden`.
std::filesystem::path GoldenPath(const std::filesystem::path& golden_dir,
                                 const std::string& case_name, const std::string& controller);
/// `<golden_dir>/<case>/<controller>.unapproved.golden`: the run's golden,
/// written beside the approved one on a mismatch, for review.
std::filesystem::path UnapprovedPath(const std::filesystem::path& golden_dir,
                                     const std::string& case_name, const std::string& controller);

/// What a bless changes, for the reviewer: "new golden" or the provenance of
/// the golden it replaces, metadata fields that change, each metric before →
/// after, signals added or removed, and the signals whose envelope moves
/// beyond their band (largest change, time).
std::string DescribeBlessChange(const std::optional<Golden>& before, const Golden& after);

}  // namespace faultbench
