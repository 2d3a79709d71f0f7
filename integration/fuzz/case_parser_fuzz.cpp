// Fuzz target: the case-file parser (ParseScenario) on arbitrary bytes.
// Accepted: a Scenario whose faults the registry can make, or an InputError naming the file with a valid UTF-8
// message. Anything else is a finding.
#include <cmath>
#include <exception>
#include <string>

#include "faultbench/common/error.h"
#include "faultbench/faults/builtin_faults.h"
#include "faultbench/faults/case_file.h"
#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string source = "fuzz_case.json";
  try {
    const faultbench::Scenario scenario =
        faultbench::ParseScenario(text, source, faultbench::BuiltinFaults(),
                                  faultbench::CellParams{}, faultbench::TaskParams{});
    // Invariants of an accepted case (issue 10): a NUL byte with text after
    // it is not a valid case file, and a case name becomes a folder name and
    // a label (under 256 bytes).
    if (text.find('\0') != std::string::npos) faultbench::fuzz::Finding("accepted a NUL byte");
    if (scenario.name.size() > 64) {
      faultbench::fuzz::Finding("accepted a case name of " + std::to_string(scenario.name.size()) +
                                " bytes");
    }
    // An accepted direction has a finite, non-zero length: [0, 6e200, 8e200]
    // overflows and would normalise to [0, 0, 0], a push in no direction.
    for (const faultbench::FaultSpec& spec : scenario.faults) {
      const auto it = spec.params.find("direction");
      if (it == spec.params.end() || !it->is_array() || it->size() != 3) continue;
      double sum = 0.0;
      for (const auto& c : *it) sum += c.is_number() ? c.get<double>() * c.get<double>() : std::nan("");
      if (!(sum > 0.0) || !std::isfinite(sum)) {
        faultbench::fuzz::Finding("accepted a direction of length sqrt(" + std::to_string(sum) + ")");
      }
    }
    // What the runner does next with an accepted case: make its faults.
    for (const faultbench::FaultSpec& spec : scenario.faults) {
      (void)faultbench::BuiltinFaults().Create(spec, source + ": " + spec.pointer);
    }
  } catch (const faultbench::InputError& e) {
    faultbench::fuzz::CheckMessage(e.what(), source);
  } catch (const std::exception& e) {
    faultbench::fuzz::Finding(std::string("not an InputError: ") + e.what());
  }
  return 0;
}
