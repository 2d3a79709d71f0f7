// The one strict JSON reader of the project: every JSON input file (case
// files, controller parameters, the ISO/TS 15066 table, golden tolerances)
// is read through it. Bad input becomes an InputError of the form
//   "<file>: <json pointer> = <value>: <what is allowed>"
// (value cut to 80 characters, always valid UTF-8).
//
// Reading a file (ReadJsonFile) is hardened so that no input can crash the
// program: only regular files (not a directory, FIFO or device such as
// /dev/zero), at most kMaxJsonFileBytes, UTF-8 without NUL bytes, nesting at
// most kMaxJsonDepth levels (checked before parsing: nlohmann's recursive
// parser and dump would overflow the stack on deep input), no duplicate keys,
// nothing but whitespace after the value, no number outside the double range
// (1e400).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace faultbench {

/// Largest JSON file ReadJsonFile accepts: 16 MiB. The project's largest
/// JSON input (the ISO/TS 15066 table) is about 31 kB.
inline constexpr std::size_t kMaxJsonFileBytes = 16u * 1024u * 1024u;
/// Deepest nesting of arrays and objects accepted (the project's files use 4).
inline constexpr int kMaxJsonDepth = 64;

/// Reads and parses `file` strictly. `what` names the document in messages
/// ("the case file" -> "<file>: cannot open the case file"). Throws InputError
/// naming the file for every problem listed above.
nlohmann::json ReadJsonFile(const std::filesystem::path& file, const std::string& what);

/// Parses JSON text strictly (the same checks as ReadJsonFile except the
/// file ones). `source` starts every message ("<source>: not valid JSON: ...").
nlohmann::json ParseJsonText(const std::string& text, const std::string& source);

/// `text` with every byte that is not part of a valid UTF-8 sequence replaced
/// by "\xNN" (so messages stay valid UTF-8).
std::string ValidUtf8(const std::string& text);

/// "a, b, c" (`separator` between the items).
std::string Join(const std::vector<std::string>& items, const std::string& separator = ", ");

/// A real interval with open or closed ends, e.g. [0, 25), (0, 600], (0, inf).
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_closed = true;
  bool hi_closed = true;

  static Interval Closed(double lo, double hi) { return {lo, hi, true, true}; }
  static Interval ClosedOpen(double lo, double hi) { return {lo, hi, true, false}; }
  static Interval OpenClosed(double lo, double hi) { return {lo, hi, false, true}; }
  static Interval Open(double lo, double hi) { return {lo, hi, false, false}; }

  /// False for NaN.
  bool Contains(double value) const;
  /// "[0, 25)", "(0, 600]".
  std::string ToString() const;
};

/// A JSON value as it appears in a message (compact dump, cut to 80
/// characters, invalid UTF-8 replaced: never throws).
std::string JsonValueText(const nlohmann::json& value);

/// Throws InputError "<location> = <value>: <allowed>".
[[noreturn]] void ThrowBadValue(const std::string& location, const nlohmann::json& value,
                                const std::string& allowed);

/// A key escaped as a JSON pointer token (RFC 6901: ~ -> ~0, / -> ~1).
std::string JsonPointerToken(const std::string& key);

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

  /// Checks that the value at `key` is a number in `range` (it must exist):
  /// "must be a number in <range> (<unit>)" / "must be in <range> (<unit>)".
  double CheckNumber(const std::string& key, const Interval& range, const std::string& unit) const;

  // The getters below take the whole "what is allowed" text of their message
  // (e.g. "must be a number > 0 (N)"); the key must exist.

  /// A number in `range`, else InputError "<location>/<key> = <value>: <allowed>".
  double NumberIn(const std::string& key, const Interval& range, const std::string& allowed) const;
  /// As NumberIn, but null gives nullopt.
  std::optional<double> NumberInOrNull(const std::string& key, const Interval& range,
                                       const std::string& allowed) const;
  /// An integer in [lo, hi] (a JSON integer, not 3.0).
  long long IntegerIn(const std::string& key, long long lo, long long hi,
                      const std::string& allowed) const;
  /// A string; with `nullable`, null gives "".
  std::string String(const std::string& key, bool nullable, const std::string& allowed) const;

 private:
  const nlohmann::json& object_;
  std::string location_;
  std::vector<std::string> allowed_;
};

}  // namespace faultbench
