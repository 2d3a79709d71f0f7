// Where faultbench finds its data (robot model, shipped cases, ISO/TS 15066
// table, golden traces): one function for every module.
#pragma once

#include <filesystem>
#include <string_view>

namespace faultbench {

/// Name of the marker file that CMake writes into the root of a build tree;
/// it holds the absolute path of the source tree that build came from.
inline constexpr std::string_view kBuildTreeMarker = "faultbench-source-root.txt";

/// The folder that holds faultbench's data, laid out like the source tree
/// (urdf/, faults/cases/, bench/data/, golden/). In this order:
/// 1. $FAULTBENCH_DATA_DIR when set and not empty;
/// 2. <prefix>/share/faultbench when the running program is installed as
///    <prefix>/bin/<program> (found from /proc/self/exe);
/// 3. the source tree named by the marker file of the build tree the running
///    program lives in (kBuildTreeMarker in the program's folder or a parent).
/// No path is compiled in, so an installed prefix can be moved. Throws
/// InputError saying what was searched when none of them applies.
std::filesystem::path DataRoot();

/// DataRoot() / relative.
std::filesystem::path DataFile(std::string_view relative);

}  // namespace faultbench
