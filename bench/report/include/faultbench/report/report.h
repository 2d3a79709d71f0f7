// The compliance report of a finished output folder: OUT/report.html (one
// self-contained file: inline CSS and SVG, no script, no network, print CSS
// with a page per run), OUT/summary.md (for CI job summaries: < 1 MiB, no
// SVG) and the manifest (manifest.h). It reads the suite and per-run
// summaries, the plot files, the goldens, case files and the ISO table; it
// never runs or re-judges anything. Same inputs and SOURCE_DATE_EPOCH give
// the same bytes.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace faultbench {

struct ReportOptions {
  /// The finished output folder (summary.json, <case>/<controller>/...).
  std::filesystem::path out;
  /// Another finished output folder to compare with (metric deltas, verdict
  /// changes); empty for none.
  std::filesystem::path baseline;
  /// Contact area per channel the pressure checks used, cm².
  std::map<std::string, double> contact_area_cm2;
  /// The report's date, s since 1970 (UTC).
  long long date_epoch_s = 0;
  /// "draft" or "for review".
  std::string status = "draft";
};

struct ReportResult {
  std::filesystem::path html, markdown;
  /// SHA-256 of manifest.sha256.
  std::string report_id;
  size_t html_bytes = 0, markdown_bytes = 0;
};

/// The report date: SOURCE_DATE_EPOCH when set (an integer ≥ 0, else
/// InputError "SOURCE_DATE_EPOCH = '<v>': must be ..."), else the current
/// time.
long long ReportDateEpoch();

/// Writes OUT/manifest.sha256, OUT/report.html, OUT/summary.md and
/// OUT/report.sha256. Throws InputError naming the file and field for an
/// incomplete output folder (missing summary field, plot file, golden).
ReportResult WriteReport(const ReportOptions& options);

/// Prints OUT/report.html to OUT/report.pdf with headless Chromium (network
/// off). Throws InputError saying how to install it when `chromium` is not
/// on PATH, and naming the command when it fails.
std::filesystem::path WritePdf(const std::filesystem::path& out);

}  // namespace faultbench
