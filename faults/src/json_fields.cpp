#include "faultbench/faults/json_fields.h"

#include <algorithm>
#include <sstream>

#include "faultbench/common/error.h"

namespace faultbench {

bool Interval::Contains(double value) const {
  const bool above = lo_closed ? value >= lo : value > lo;
  const bool below = hi_closed ? value <= hi : value < hi;
  return above && below;
}

std::string Interval::ToString() const {
  return std::string(lo_closed ? "[" : "(") + FormatNumber(lo) + ", " + FormatNumber(hi) +
         (hi_closed ? "]" : ")");
}

std::string JsonValueText(const nlohmann::json& value) {
  constexpr std::size_t kMaxChars = 80;
  std::string text = value.dump();
  if (text.size() > kMaxChars) text = text.substr(0, kMaxChars - 3) + "...";
  return text;
}

void ThrowBadValue(const std::string& location, const nlohmann::json& value,
                   const std::string& allowed) {
  throw InputError(location + " = " + JsonValueText(value) + ": " + allowed);
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

JsonObjectReader::JsonObjectReader(const nlohmann::json& value, std::string location,
                                   std::vector<std::string> allowed_keys, const std::string& what)
    : object_(value), location_(std::move(location)), allowed_(std::move(allowed_keys)) {
  if (!object_.is_object()) ThrowBadValue(location_, object_, "must be an object (" + what + ")");
  for (const auto& [key, item] : object_.items()) {
    if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) {
      ThrowBadValue(Location(key), item,
                    "unknown key; allowed: " + (allowed_.empty() ? "none" : JoinNames(allowed_)));
    }
  }
}

std::string JsonPointerToken(const std::string& key) {
  std::string token;
  for (char c : key) {
    if (c == '~') token += "~0";
    else if (c == '/') token += "~1";
    else token += c;
  }
  return token;
}

std::string JsonObjectReader::Location(const std::string& key) const {
  return location_ + "/" + JsonPointerToken(key);
}

void JsonObjectReader::Require(const std::string& key, const std::string& what) const {
  if (!Has(key)) throw InputError(Location(key) + ": missing; required (" + what + ")");
}

double JsonObjectReader::CheckNumber(const std::string& key, const Interval& range,
                                     const std::string& unit) const {
  const nlohmann::json& value = Get(key);
  const std::string allowed = range.ToString() + " (" + unit + ")";
  if (!value.is_number()) ThrowBadValue(Location(key), value, "must be a number in " + allowed);
  const double number = value.get<double>();
  if (!range.Contains(number)) ThrowBadValue(Location(key), value, "must be in " + allowed);
  return number;
}

double JsonObjectReader::RequiredNumber(const std::string& key, const Interval& range,
                                        const std::string& unit,
                                        const std::string& missing_what) const {
  Require(key, missing_what);
  return CheckNumber(key, range, unit);
}

double JsonObjectReader::OptionalNumber(const std::string& key, const Interval& range,
                                        const std::string& unit, double default_value) const {
  return Has(key) ? CheckNumber(key, range, unit) : default_value;
}

std::string JsonObjectReader::RequiredString(const std::string& key,
                                             const std::string& what) const {
  Require(key, what);
  const nlohmann::json& value = Get(key);
  if (!value.is_string()) ThrowBadValue(Location(key), value, "must be a string (" + what + ")");
  return value.get<std::string>();
}

}  // namespace faultbench
