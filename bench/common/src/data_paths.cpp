#include "faultbench/common/data_paths.h"

#include <cstdlib>
#include <fstream>
#include <string>

#include "faultbench/common/error.h"

namespace faultbench {
namespace {

namespace fs = std::filesystem;

// A file every data root has; it tells a data root from an unrelated folder.
constexpr std::string_view kProbe = "urdf/panda_drill.urdf";

bool IsDataRoot(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / kProbe, ec);
}

}  // namespace

fs::path DataRoot() {
  if (const char* dir = std::getenv("FAULTBENCH_DATA_DIR"); dir != nullptr && *dir != '\0') {
    return dir;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) {
    throw InputError("cannot locate faultbench's data: /proc/self/exe: " + ec.message() +
                     "; set FAULTBENCH_DATA_DIR to the folder that holds urdf/, faults/cases/, "
                     "bench/data/ and golden/");
  }
  // Installed: <prefix>/bin/<program> and <prefix>/share/faultbench.
  const fs::path installed = exe.parent_path().parent_path() / "share" / "faultbench";
  if (IsDataRoot(installed)) return installed;
  // Build tree: the marker CMake wrote at the root of the build folder.
  for (fs::path dir = exe.parent_path(); !dir.empty(); dir = dir.parent_path()) {
    const fs::path marker = dir / kBuildTreeMarker;
    if (fs::is_regular_file(marker, ec)) {
      std::ifstream in(marker);
      std::string source;
      std::getline(in, source);
      if (IsDataRoot(source)) return source;
      throw InputError(marker.string() + ": names the source tree '" + source +
                       "', which holds no " + std::string(kProbe) +
                       "; re-run cmake or set FAULTBENCH_DATA_DIR");
    }
    if (dir == dir.parent_path()) break;
  }
  throw InputError("cannot locate faultbench's data for " + exe.string() + ": no " +
                   installed.string() + " and no " + std::string(kBuildTreeMarker) +
                   " in a parent folder; set FAULTBENCH_DATA_DIR to the folder that holds "
                   "urdf/, faults/cases/, bench/data/ and golden/");
}

fs::path DataFile(std::string_view relative) { return DataRoot() / relative; }

}  // namespace faultbench
