// The git commit the program was built from (provenance in golden files and
// summaries). Defined in a file generated at build time (cmake/GitCommit.cmake).
#pragma once

namespace faultbench {

/// 12 hex digits of `git rev-parse HEAD` at the last build, or "unknown".
const char* GitCommit();

}  // namespace faultbench
