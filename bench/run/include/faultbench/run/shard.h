// Shards and merge: `faultbench run --shard i/n` (or the GoogleTest sharding
// variables) runs a deterministic subset of the run list, chosen by run
// label; `faultbench merge OUT... --out MERGED` puts the shards' output
// folders back together into the folder one machine would have written
// (README, "Sharding over a CI fleet").
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "faultbench/gate/run_result.h"

namespace faultbench {

/// The selection rule (recorded in every shard's summary). Round-robin over
/// the sorted labels, not a hash: the shards' run counts differ by at most
/// one and every case's runs are spread over the shards; a run added to the
/// list moves others between shards, which costs nothing because a shard is
/// never compared with the same shard of another list (merge recomputes the
/// rule over the merged labels).
inline constexpr const char* kShardRule =
    "round-robin over the run labels <case>/<controller> sorted by byte value: the k-th label "
    "(k = 0, 1, ...) goes to shard (k mod n) + 1";

inline constexpr const char* kShardSourceOption = "--shard";
inline constexpr const char* kShardSourceGtest = "GTEST_SHARD_INDEX/GTEST_TOTAL_SHARDS";
/// Largest shard count accepted.
inline constexpr int kMaxShards = 1000000;

/// Shard `index` (1-based) of `count`.
struct ShardSpec {
  int index = 1;
  int count = 1;
  /// kShardSourceOption or kShardSourceGtest.
  std::string source;
};

/// Parses `--shard i/n` (1-based: 1 <= i <= n <= kMaxShards). Throws
/// InputError "--shard <text>: ..." saying what is allowed (0-based indices
/// are refused with a pointer to GTEST_SHARD_INDEX).
ShardSpec ParseShardOption(const std::string& text);

/// GoogleTest's sharding variables (0-based index, total), as GoogleTest
/// reads them: both unset (nullptr) = no sharding; one without the other,
/// or a value that is not a whole number in range, is InputError naming the
/// variable and value. The result's index is 1-based (GTEST_SHARD_INDEX + 1).
std::optional<ShardSpec> ShardFromGtestVariables(const char* index, const char* total);

/// Creates (or truncates) the file GTEST_SHARD_STATUS_FILE names, as
/// GoogleTest does to tell a test runner it understands sharding; nothing
/// when `path` is null or empty. Throws IoError naming the file.
void WriteShardStatusFile(const char* path);

/// The shard (1..count) kShardRule gives each label, in the labels' order.
/// The labels must be distinct.
std::vector<int> AssignShards(const std::vector<std::string>& labels, int count);

/// "<case>/<controller>".
std::string RunLabel(const std::string& case_name, const std::string& controller);

/// SHA-256 over `lines` (each followed by "\n"): ShardSettings::run_list_sha256.
std::string RunListSha256(const std::vector<std::string>& lines);

/// The GNU build id of the running program (hex), empty if it has none.
std::string ProgramBuildId();

/// A validated merge: the inputs read, checked against each other, and the
/// merged summary (runs in the full list's order), not yet written.
struct MergePlan {
  std::filesystem::path out;
  /// The input folders, in shard order (1..n).
  std::vector<std::filesystem::path> shards;
  /// Per merged run (same order as summary.runs): the shard folder it comes from.
  std::vector<std::filesystem::path> run_sources;
  SuiteSummary summary;
};

/// Reads and checks the shard folders and builds the merged summary.
/// Writes nothing. Throws InputError (naming the folder or file, the
/// JSON pointer and both values where two shards disagree) for: an input
/// that is not a folder, not a finished output folder (no summary.json or
/// junit.xml, a run's files missing or changed, still locked by a running
/// faultbench), not a shard (no /shard) or already merged; two inputs that
/// are one folder; `out` equal to, inside or containing an input; shards of
/// different binaries, commits, bench settings, shard counts or run lists;
/// a shard given twice or missing; a run in two shards or in a shard the
/// rule does not give it. The merged summary equals the one a single
/// `faultbench run` of the same command writes except for: /wall_s (the
/// slowest shard's), /jobs (the largest shard's), /merged (instead of no
/// shard record), each run's /wall_s, and /golden/unapproved (a path into
/// `out`, as `run` writes it into its own output folder).
MergePlan PlanMerge(const std::vector<std::filesystem::path>& inputs,
                    const std::filesystem::path& out);

/// Writes the merged folder: removes the earlier results of the merged runs
/// in `plan.out` (as `run` does), copies each run's files (summary.json,
/// plot.csv, the trace if written, run.log, the unapproved golden), and
/// writes summary.json and junit.xml. Every write atomic and checked
/// (IoError). The caller holds the output folder's lock.
void WriteMerge(const MergePlan& plan);

}  // namespace faultbench
