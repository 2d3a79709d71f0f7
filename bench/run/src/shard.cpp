// Shard selection: parsing --shard and the GoogleTest variables, the
// round-robin rule over sorted labels, the run list's hash, the build id.
#include "faultbench/run/shard.h"

#include <elf.h>
#include <fcntl.h>
#include <link.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <numeric>

#include "faultbench/common/error.h"
#include "faultbench/common/file_io.h"
#include "faultbench/common/sha256.h"

namespace faultbench {
namespace {

// A whole number of decimal digits only (no sign, space or exponent) that
// fits `limit`; nullopt otherwise.
std::optional<long long> WholeNumber(const std::string& text, long long limit) {
  if (text.empty() || text.size() > 18 ||
      !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  long long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value > limit) return std::nullopt;
  return value;
}

}  // namespace

ShardSpec ParseShardOption(const std::string& text) {
  const std::string what = "--shard " + text + ": ";
  const std::string allowed = "must be i/n, shard i of n counted from 1 (1 <= i <= n <= " +
                              std::to_string(kMaxShards) + "), e.g. --shard 1/4";
  const size_t slash = text.find('/');
  if (slash == std::string::npos) throw InputError(what + allowed);
  const std::optional<long long> i = WholeNumber(text.substr(0, slash), 1LL << 40);
  const std::optional<long long> n = WholeNumber(text.substr(slash + 1), 1LL << 40);
  if (!i || !n) throw InputError(what + allowed);
  if (*n < 1 || *n > kMaxShards) {
    throw InputError(what + "n = " + std::to_string(*n) + ": " + allowed);
  }
  if (*i == 0) {
    throw InputError(what + "shards are numbered from 1 (1 <= i <= n); for a 0-based index (a "
                            "Kubernetes JOB_COMPLETION_INDEX) set GTEST_SHARD_INDEX=i "
                            "GTEST_TOTAL_SHARDS=n instead, or give --shard " +
                     std::to_string(*i + 1) + "/" + std::to_string(*n));
  }
  if (*i > *n) throw InputError(what + "i = " + std::to_string(*i) + " > n: " + allowed);
  return {static_cast<int>(*i), static_cast<int>(*n), kShardSourceOption};
}

std::optional<ShardSpec> ShardFromGtestVariables(const char* index, const char* total) {
  if (index == nullptr && total == nullptr) return std::nullopt;
  if (index == nullptr || total == nullptr) {
    const std::string set = index != nullptr ? "GTEST_SHARD_INDEX" : "GTEST_TOTAL_SHARDS";
    const std::string unset = index != nullptr ? "GTEST_TOTAL_SHARDS" : "GTEST_SHARD_INDEX";
    throw InputError(set + "=" + (index != nullptr ? index : total) + " is set but " + unset +
                     " is not: set both (GTEST_SHARD_INDEX 0-based, GTEST_TOTAL_SHARDS the "
                     "count) or neither");
  }
  const std::optional<long long> n = WholeNumber(total, kMaxShards);
  if (!n || *n < 1) {
    throw InputError(std::string("GTEST_TOTAL_SHARDS=") + total + ": must be a whole number in 1.." +
                     std::to_string(kMaxShards));
  }
  const std::optional<long long> i = WholeNumber(index, kMaxShards);
  if (!i || *i >= *n) {
    throw InputError(std::string("GTEST_SHARD_INDEX=") + index + ": must be a whole number in 0.." +
                     std::to_string(*n - 1) + " (0-based, below GTEST_TOTAL_SHARDS=" + total + ")");
  }
  return ShardSpec{static_cast<int>(*i + 1), static_cast<int>(*n), kShardSourceGtest};
}

void WriteShardStatusFile(const char* path) {
  if (path == nullptr || *path == '\0') return;
  const int fd = ::open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0 || ::close(fd) != 0) {
    throw IoError(std::string("GTEST_SHARD_STATUS_FILE=") + path + ": cannot create: " +
                  std::strerror(errno));
  }
}

std::vector<int> AssignShards(const std::vector<std::string>& labels, int count) {
  FB_CHECK(count >= 1, "shard count " << count << " must be >= 1");
  std::vector<size_t> order(labels.size());
  std::iota(order.begin(), order.end(), size_t{0});
  // std::string's operator< compares bytes (char_traits<char>::compare is
  // memcmp-like on unsigned char): no locale, the same on every machine.
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return labels[a] < labels[b]; });
  std::vector<int> shard(labels.size(), 0);
  for (size_t k = 0; k < order.size(); ++k) {
    FB_CHECK(k == 0 || labels[order[k]] != labels[order[k - 1]],
             "run label " << labels[order[k]] << " twice in one run list");
    shard[order[k]] = static_cast<int>(k % static_cast<size_t>(count)) + 1;
  }
  return shard;
}

std::string RunLabel(const std::string& case_name, const std::string& controller) {
  return case_name + "/" + controller;
}

std::string RunListSha256(const std::vector<std::string>& lines) {
  Sha256 hash;
  for (const std::string& line : lines) {
    hash.Update(line.data(), line.size());
    hash.Update("\n", 1);
  }
  return hash.HexDigest();
}

namespace {

int FindBuildId(dl_phdr_info* info, size_t, void* data) {
  auto* out = static_cast<std::string*>(data);
  // The first object reported is the program itself.
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_NOTE) continue;
    const size_t align = ph.p_align == 8 ? 8 : 4;
    auto round = [align](size_t n) { return (n + align - 1) & ~(align - 1); };
    const char* p = reinterpret_cast<const char*>(info->dlpi_addr + ph.p_vaddr);
    const char* end = p + ph.p_memsz;
    while (p + sizeof(ElfW(Nhdr)) <= end) {
      const auto* note = reinterpret_cast<const ElfW(Nhdr)*>(p);
      const char* name = p + sizeof(ElfW(Nhdr));
      const char* desc = name + round(note->n_namesz);
      if (note->n_type == NT_GNU_BUILD_ID && note->n_namesz == 4 &&
          std::memcmp(name, "GNU", 4) == 0 && desc + note->n_descsz <= end) {
        static const char* kHex = "0123456789abcdef";
        for (size_t b = 0; b < note->n_descsz; ++b) {
          const auto byte = static_cast<unsigned char>(desc[b]);
          *out += kHex[byte >> 4];
          *out += kHex[byte & 15];
        }
        return 1;
      }
      p = desc + round(note->n_descsz);
    }
  }
  return 1;  // stop after the program
}

}  // namespace

std::string ProgramBuildId() {
  std::string id;
  ::dl_iterate_phdr(FindBuildId, &id);
  return id;
}

}  // namespace faultbench
