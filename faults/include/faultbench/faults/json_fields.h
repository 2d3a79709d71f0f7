// Strict reading of JSON objects from input files: unknown keys, wrong types,
// out-of-range values and missing required keys become InputError messages of
// the form "<file>: <json pointer> = <value>: <what is allowed>". Used by the
// case-file loader and (through fault_params.h) by every fault injector.
#pragma once

#include "faultbench/common/format.h"

#include <initializer_list>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace faultbench {

/// A real interval with open or closed ends, e.g. [0, 25) or (0, 600].
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_closed = true;
  bool hi_closed = true;

  static Interval Closed(double lo, double hi) { return {lo, hi, true, true}; }
  static Interval ClosedOpen(double lo, double hi) { return {lo, hi, true, false}; }
  static Interval OpenClosed(double lo, double hi) { return {lo, hi, false, true}; }
  static Interval Open(double lo, double hi) { return {lo, hi, false, false}; }

  bool Contains(double value) const;
  /// "[0, 25)", "(0, 600]".
  std::string ToString() const;
};


/// A JSON value as it appears in a message (compact dump, long values cut).
std::string JsonValueText(const nlohmann::json& value);

/// Throws InputError "<location> = <value>: <allowed>".
[[noreturn]] void ThrowBadValue(const std::string& location, const nlohmann::json& value,
                                const std::string& allowed);

/// One JSON object being read strictly. `location` is "<file>: <pointer>"
/// of the object (e.g. "cases/x.json: /faults/0/params"; the root object's
/// pointer is empty, so its location is "cases/x.json: ").
class JsonObjectReader {
 public:
  /// Throws InputError if `value` is not an object ("must be an object
  /// (<what>)") or has a key outside `allowed_keys` ("unknown key; allowed:
  /// a, b, c").
  JsonObjectReader(const nlohmann::json& value, std::string location,
                   std::vector<std::string> allowed_keys, const std::string& what);

  bool Has(const std::string& key) const { return object_.contains(key); }
  const nlohmann::json& Get(const std::string& key) const { return object_.at(key); }
  /// "<location>/<key>" with the key escaped as a JSON pointer token.
  std::string Location(const std::string& key) const;
  const std::vector<std::string>& allowed_keys() const { return allowed_; }

  /// Throws InputError "<location>/<key>: missing; required (<what>)" if absent.
  void Require(const std::string& key, const std::string& what) const;

  /// A number in `range`, `unit` the unit symbol for messages ("s", "mm").
  /// Required: `missing_what` describes it when absent.
  double RequiredNumber(const std::string& key, const Interval& range, const std::string& unit,
                        const std::string& missing_what) const;
  /// Optional number with a documented default.
  double OptionalNumber(const std::string& key, const Interval& range, const std::string& unit,
                        double default_value) const;
  /// A required string; `what` describes what is allowed.
  std::string RequiredString(const std::string& key, const std::string& what) const;

  /// Checks that the value at `key` is a number in `range` (it must exist).
  double CheckNumber(const std::string& key, const Interval& range, const std::string& unit) const;

 private:
  const nlohmann::json& object_;
  std::string location_;
  std::vector<std::string> allowed_;
};

/// A key escaped as a JSON pointer token (RFC 6901: ~ -> ~0, / -> ~1).
std::string JsonPointerToken(const std::string& key);

/// "a, b, c".
std::string JoinNames(const std::vector<std::string>& names);

}  // namespace faultbench
