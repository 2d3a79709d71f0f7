// Strict validation of a controller's JSON parameters against a small schema.
#pragma once

#include "faultbench/common/format.h"

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace faultbench {

/// One numeric parameter: its JSON key (which carries the unit), default,
/// inclusive allowed range and unit text for messages and docs.
struct ParamSpec {
  std::string key;          ///< e.g. "stiffness_translational_n_per_m"
  double default_value;     ///< value used when the key is absent
  double min_value;         ///< inclusive lower bound
  double max_value;         ///< inclusive upper bound
  std::string unit;         ///< e.g. "N/m"; "1" for dimensionless
  std::string description;  ///< one line, with the paper symbol
};

/// Validated parameter values, in the order of the schema's specs.
class ParamValues {
 public:
  ParamValues(std::vector<std::string> keys, std::vector<double> values);
  /// Value of `key`. Throws InternalError (FB_CHECK) for a key that is not in
  /// the schema: that is a bug in the controller, not bad input.
  double Get(std::string_view key) const;

 private:
  std::vector<std::string> keys_;
  std::vector<double> values_;
};

/// A list of numeric parameters with defaults and ranges. `Parse` accepts a
/// JSON object (or null, meaning "all defaults") and throws InputError for an
/// unknown key, a value that is not a number, or a value outside its range.
/// Every message has the form
///   "<source>: /<key> = <value>: must be in [<min>, <max>] (<unit>)".
class ParamSchema {
 public:
  explicit ParamSchema(std::vector<ParamSpec> specs);

  const std::vector<ParamSpec>& specs() const { return specs_; }

  /// Validates `params` and returns every value (defaults filled in).
  /// `source` names where the JSON came from (a file path, "--param", ...).
  ParamValues Parse(const nlohmann::json& params, const std::string& source) const;

  /// The defaults as a JSON object (what `Parse(null)` returns).
  nlohmann::json Defaults() const;

 private:
  const ParamSpec& Find(std::string_view key) const;
  std::vector<ParamSpec> specs_;
};

/// JSON pointer text for a top-level key, escaped per RFC 6901 ("/a~1b").
std::string JsonPointer(std::string_view key);


/// Cross-parameter check: throws InputError unless lo <= value <= hi, naming
/// `key` (the one reported as wrong) and the keys of the bounds, e.g.
/// "<source>: /tank_energy_initial_j = 6: must be in [tank_energy_min_j,
/// tank_energy_max_j] = [0.5, 5] (J)".
void RequireBetweenParams(const ParamValues& values, const std::string& source,
                          std::string_view lo_key, std::string_view key,
                          std::string_view hi_key, std::string_view unit);

}  // namespace faultbench
