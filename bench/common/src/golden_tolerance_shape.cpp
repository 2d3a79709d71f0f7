#include "faultbench/common/golden_tolerance_shape.h"

#include <cmath>
#include <utility>

#include "faultbench/common/strict_json.h"

namespace faultbench {

void CheckGoldenToleranceShape(const nlohmann::json& value, const std::string& location) {
  if (!value.is_object()) {
    ThrowBadValue(location, value, "must be an object: signal name -> {abs, rel, shift_s}");
  }
  for (const auto& [signal, tolerance] : value.items()) {
    if (signal.empty()) {
      ThrowBadValue(location + "/", tolerance, "the signal name must not be empty");
    }
    const JsonObjectReader r(tolerance, location + "/" + JsonPointerToken(signal),
                             {"abs", "rel", "shift_s"},
                             "tolerances of one signal: abs, rel, shift_s");
    for (const auto& [key, unit] :
         {std::pair<std::string, std::string>{"abs", "the signal's unit"},
          {"rel", "fraction of the golden value"},
          {"shift_s", "s"}}) {
      if (!r.Has(key)) continue;
      const nlohmann::json& number = r.Get(key);
      if (!number.is_number()) {
        ThrowBadValue(r.Location(key), number, "must be a number >= 0 (" + unit + ")");
      }
      const double x = number.get<double>();
      // Infinity cannot come from a file (the reader rejects 1e400), only
      // from a program building the JSON.
      if (!std::isfinite(x)) {
        ThrowBadValue(r.Location(key), number, "must be a finite number >= 0 (" + unit + ")");
      }
      if (!(x >= 0.0)) ThrowBadValue(r.Location(key), number, "must be >= 0 (" + unit + ")");
    }
  }
}

}  // namespace faultbench
