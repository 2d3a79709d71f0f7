// The SHA-256 manifest of an output folder: every input the report used
// (case files, goldens, URDF, ISO table) and every output of the run (suite
// and per-run summaries, the traces that were written, plot files,
// junit.xml), written as
// OUT/manifest.sha256; its own SHA-256 is the report id. The report files
// cannot list their own hash, so OUT/report.sha256 holds the hashes of
// manifest.sha256, report.html and summary.md. `faultbench verify OUT`
// recomputes both.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace faultbench {

struct ManifestEntry {
  /// What the file is, one word ("trace", "golden", "case", "run-summary", ...).
  std::string role;
  /// As written: relative to the output folder for files inside it,
  /// absolute for files outside it.
  std::string path;
  std::string sha256;
  std::uintmax_t bytes = 0;
};

/// SHA-256 (hex) of a file's bytes. Throws InputError naming the file if it
/// cannot be read.
std::string FileSha256Hex(const std::filesystem::path& file);

/// Text of manifest.sha256: a tag line, then "<sha256>  <bytes>  <role>
/// <path>" per entry, in the given order.
std::string ManifestText(const std::vector<ManifestEntry>& entries);

/// The result of VerifyOutput: empty `problems` means everything matches.
struct VerifyResult {
  size_t files_checked = 0;
  /// One line per problem, each naming the file.
  std::vector<std::string> problems;
  /// Runs whose trace.csv is absent by design ("<case>/<controller>: <why>",
  /// from summary.json's trace_not_written, e.g. --trace failed and the run
  /// passed): not problems, listed so that no one looks for them.
  std::vector<std::string> traces_not_written;
};

/// Recomputes OUT/manifest.sha256 and OUT/report.sha256 (the files that are
/// there: a lean folder's manifest lists no trace its runs did not write).
/// A problem per missing file, changed size or hash, and for a malformed or
/// missing manifest; the traces not written by design from summary.json.
/// Throws nothing for a mismatch.
VerifyResult VerifyOutput(const std::filesystem::path& out);

}  // namespace faultbench
