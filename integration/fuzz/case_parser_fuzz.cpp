// Fuzz target: the case-file parser (ParseScenario) on arbitrary bytes.
// Accepted: a Scenario whose faults the registry can make, or an InputError naming the file with a valid UTF-8
// message. Anything else is a finding.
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
    if (scenario.name.size() >= 256) {
      faultbench::fuzz::Finding("accepted a case name of " + std::to_string(scenario.name.size()) +
                                " bytes");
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
