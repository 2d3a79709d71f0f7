// The fuzz targets' driver where libFuzzer is not used: runs every file of
// the given corpus folders (or single files) through LLVMFuzzerTestOneInput,
// then --mutants seeded mutants of them (byte changes, bit flips, inserted,
// deleted and duplicated spans, splices of two inputs, interesting numbers
// and bytes). Deterministic for a given --seed; prints the seed and counts,
// and the mutant about to run with --verbose, so a finding can be replayed.
//
//   fuzz_<target> [--mutants N] [--seed S] [--verbose] PATH...
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_target.h"

namespace {

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Run(const std::string& input) {
  (void)LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
}

std::string Mutate(const std::vector<std::string>& corpus, std::mt19937_64& rng) {
  auto pick = [&rng](std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  std::string s = corpus[pick(corpus.size())];
  static const char* const kTokens[] = {
      "1e400", "-1e400", "NaN", "null", "[]", "{}", "\"\"", "0", "-0", "2.9", "1e-400",
      "18446744073709551616", "-1", "\xc3", "\xff", "" /* a NUL byte */, "[[[[", "}}}}",
      ",", "\n", "\"\\u0000\"", "6e200", "true"};
  const int rounds = 1 + static_cast<int>(pick(4));
  for (int r = 0; r < rounds; ++r) {
    const std::size_t at = pick(s.size() + 1);
    switch (pick(7)) {
      case 0:  // random byte
        if (!s.empty()) s[std::min(at, s.size() - 1)] = static_cast<char>(pick(256));
        break;
      case 1:  // bit flip
        if (!s.empty()) s[std::min(at, s.size() - 1)] ^= static_cast<char>(1 << pick(8));
        break;
      case 2: {  // delete a span
        const std::size_t n = std::min(s.size() - std::min(at, s.size()), pick(64) + 1);
        s.erase(std::min(at, s.size()), n);
        break;
      }
      case 3: {  // duplicate a span
        const std::size_t from = pick(s.size() + 1);
        const std::size_t n = std::min(s.size() - from, pick(256) + 1);
        s.insert(at, s.substr(from, n));
        break;
      }
      case 4: {  // splice with another input
        const std::string& other = corpus[pick(corpus.size())];
        s = s.substr(0, at) + other.substr(std::min(at, other.size()));
        break;
      }
      case 5: {  // an interesting token
        const char* t = kTokens[pick(sizeof(kTokens) / sizeof(kTokens[0]))];
        s.insert(at, t[0] == '\0' ? std::string(1, '\0') : std::string(t));
        break;
      }
      default: {  // replace a number-looking run of characters
        std::size_t b = std::min(at, s.size());
        while (b < s.size() && !std::isdigit(static_cast<unsigned char>(s[b]))) ++b;
        std::size_t e = b;
        while (e < s.size() && (std::isdigit(static_cast<unsigned char>(s[e])) || s[e] == '.')) ++e;
        if (b < s.size()) s.replace(b, e - b, kTokens[pick(12)]);
        break;
      }
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  long mutants = 0;
  unsigned long long seed = 1;
  bool verbose = false;
  std::vector<std::string> corpus;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mutants" && i + 1 < argc) {
      mutants = std::stol(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::stoull(argv[++i]);
    } else if (a == "--verbose") {
      verbose = true;
    } else if (std::filesystem::is_directory(a)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::directory_iterator(a)) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) {
        if (verbose) std::fprintf(stderr, "input %s\n", f.c_str());
        corpus.push_back(ReadFile(f));
        Run(corpus.back());
      }
    } else if (std::filesystem::is_regular_file(a)) {
      if (verbose) std::fprintf(stderr, "input %s\n", a.c_str());
      corpus.push_back(ReadFile(a));
      Run(corpus.back());
    } else {
      std::fprintf(stderr, "usage: %s [--mutants N] [--seed S] [--verbose] PATH...\n"
                           "not a file or folder: %s\n", argv[0], a.c_str());
      return 2;
    }
  }
  if (corpus.empty()) {
    std::fprintf(stderr, "%s: no inputs\n", argv[0]);
    return 2;
  }
  std::mt19937_64 rng(seed);
  for (long m = 0; m < mutants; ++m) {
    const std::string input = Mutate(corpus, rng);
    if (verbose) std::fprintf(stderr, "mutant %ld (%zu bytes)\n", m, input.size());
    Run(input);
  }
  std::printf("%s: %zu inputs and %ld mutants (seed %llu): no finding\n", argv[0], corpus.size(),
              mutants, seed);
  return 0;
}
