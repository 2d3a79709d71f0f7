// Fuzz target: the golden parser (ParseGolden) on arbitrary bytes, twice:
// as given (almost every input fails the checksum), and with line 1
// replaced by a valid v2 tag and checksum of the rest, so the fuzzer reaches
// the header, CSV and row parsing behind the checksum. Accepted: a Golden,
// or a failure whose message names the file and is valid UTF-8. ParseGolden
// must never throw.
#include <exception>
#include <string>

#include "faultbench/common/sha256.h"
#include "faultbench/gate/golden.h"
#include "fuzz_target.h"

namespace {

void Parse(const std::string& text, const std::string& source) {
  std::string error;
  try {
    const std::optional<faultbench::Golden> g = faultbench::ParseGolden(text, source, &error);
    if (!g) faultbench::fuzz::CheckMessage(error, source);
    if (g) (void)faultbench::GoldenToText(*g);  // what bless and review print
  } catch (const std::exception& e) {
    faultbench::fuzz::Finding(std::string("ParseGolden threw: ") + e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Parse(text, "fuzz.golden");
  const std::size_t nl = text.find('\n');
  const std::string body = nl == std::string::npos ? text : text.substr(nl + 1);
  Parse("# faultbench golden v2 sha256:" + faultbench::Sha256Hex(body) + "\n" + body,
        "resealed.golden");
  return 0;
}
