// One fuzz target: LLVMFuzzerTestOneInput, linked either with libFuzzer
// (clang, FAULTBENCH_FUZZ=ON) or with mutation_driver.cpp (any compiler: a
// seeded mutation run over a corpus). A target aborts on a finding — an
// exception other than the parser's own InputError, a message that does not
// name the input or is not valid UTF-8 — and returns 0 otherwise; a sanitizer
// report is a finding too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace faultbench::fuzz {

[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "FINDING: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// A parser's message must name `source` and be storable in a JSON summary.
inline void CheckMessage(const std::string& message, const std::string& source) {
  if (message.find(source) == std::string::npos) Finding("message without the input's name: " + message);
  try {
    (void)nlohmann::json(message).dump();
  } catch (const nlohmann::json::exception& e) {
    Finding(std::string("message is not valid UTF-8: ") + e.what());
  }
}

}  // namespace faultbench::fuzz
