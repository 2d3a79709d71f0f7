#include "faultbench/report/manifest.h"

#include <fstream>
#include <vector>
#include <sstream>

#include "faultbench/common/error.h"
#include "faultbench/common/sha256.h"
#include "summary_reader.h"

namespace faultbench {
namespace {

constexpr const char* kManifestTag = "# faultbench manifest v1";
constexpr const char* kReportTag = "# faultbench report hashes v1";

std::filesystem::path Resolve(const std::filesystem::path& out, const std::string& path) {
  const std::filesystem::path p(path);
  return p.is_absolute() ? p : out / p;
}

// Checks "<sha>  <bytes>  <role>  <path>" lines (report.sha256: "<sha>  <path>").
void CheckFile(const std::filesystem::path& out, const std::filesystem::path& list, bool with_size,
               const char* tag, VerifyResult* result) {
  std::ifstream in(list, std::ios::binary);
  if (!in) {
    result->problems.push_back(list.string() + ": missing (render the report first: faultbench report " +
                               out.string() + ")");
    return;
  }
  std::string line;
  size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (n == 1) {
      if (line != tag) {
        result->problems.push_back(list.string() + ":1: not a faultbench hash list (expected '" +
                                   std::string(tag) + "')");
        return;
      }
      continue;
    }
    std::istringstream fields(line);
    std::string sha, role, path;
    std::uintmax_t bytes = 0;
    fields >> sha;
    if (with_size) fields >> bytes >> role;
    fields >> std::ws;
    std::getline(fields, path);
    if (sha.size() != 64 || path.empty() || (with_size && role.empty())) {
      result->problems.push_back(list.string() + ":" + std::to_string(n) + ": malformed line '" +
                                 line + "'");
      continue;
    }
    const std::filesystem::path file = Resolve(out, path);
    ++result->files_checked;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) {
      result->problems.push_back(file.string() + ": missing (listed in " + list.filename().string() + ")");
      continue;
    }
    const std::uintmax_t size = std::filesystem::file_size(file, ec);
    if (with_size && size != bytes) {
      result->problems.push_back(file.string() + ": size changed (" + std::to_string(bytes) +
                                 " bytes in " + list.filename().string() + ", now " +
                                 std::to_string(size) + ")");
      continue;
    }
    const std::string now = FileSha256Hex(file);
    if (now != sha) {
      result->problems.push_back(file.string() + ": SHA-256 mismatch (" + list.filename().string() +
                                 " " + sha + ", now " + now + ")");
    }
  }
  if (n == 0) result->problems.push_back(list.string() + ": empty");
}

}  // namespace

std::string FileSha256Hex(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot read (for its SHA-256)");
  Sha256 hash;
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    hash.Update(buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError(file.string() + ": cannot read (for its SHA-256)");
  return hash.HexDigest();
}

std::string ManifestText(const std::vector<ManifestEntry>& entries) {
  std::string out = std::string(kManifestTag) + "\n";
  for (const ManifestEntry& e : entries) {
    FB_CHECK(!e.role.empty() && e.role.find_first_of(" \t\n") == std::string::npos,
             "manifest role '" << e.role << "' must be one word");
    out += e.sha256 + "  " + std::to_string(e.bytes) + "  " + e.role + "  " + e.path + "\n";
  }
  return out;
}

VerifyResult VerifyOutput(const std::filesystem::path& out) {
  VerifyResult result;
  CheckFile(out, out / "manifest.sha256", true, kManifestTag, &result);
  CheckFile(out, out / "report.sha256", false, kReportTag, &result);
  // The traces that are absent by design (--trace): from the summary, which
  // the manifest has just checked. An unreadable summary is already a
  // problem above (or the folder has none); it only leaves this list empty.
  try {
    for (const report::RunView& r : report::ReadSuite(out).runs) {
      if (r.full && r.trace_file.empty()) {
        result.traces_not_written.push_back(r.case_name + "/" + r.controller + ": " +
                                            r.trace_not_written);
      }
    }
  } catch (const InputError& e) {
    result.traces_not_written.push_back(std::string("(not listed: ") + e.what() + ")");
  }
  return result;
}

}  // namespace faultbench
