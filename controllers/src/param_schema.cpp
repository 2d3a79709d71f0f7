#include "faultbench/controllers/param_schema.h"

#include <cmath>
#include <utility>

#include "faultbench/common/error.h"
#include "faultbench/common/strict_json.h"

namespace faultbench {

ParamValues::ParamValues(std::vector<std::string> keys, std::vector<double> values)
    : keys_(std::move(keys)), values_(std::move(values)) {
  FB_CHECK(keys_.size() == values_.size(), "keys and values differ in length");
}

double ParamValues::Get(std::string_view key) const {
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] == key) return values_[i];
  }
  FB_CHECK(false, "parameter '" << key << "' is not in the schema");
  return 0.0;  // unreachable
}

ParamSchema::ParamSchema(std::vector<ParamSpec> specs) : specs_(std::move(specs)) {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const ParamSpec& s = specs_[i];
    FB_CHECK(s.min_value <= s.default_value && s.default_value <= s.max_value,
             "default of " << s.key << " outside its own range");
    for (std::size_t j = 0; j < i; ++j) {
      FB_CHECK(specs_[j].key != s.key, "duplicate parameter " << s.key);
    }
  }
}

const ParamSpec& ParamSchema::Find(std::string_view key) const {
  for (const ParamSpec& s : specs_) {
    if (s.key == key) return s;
  }
  FB_CHECK(false, "parameter '" << key << "' is not in the schema");
  return specs_.front();  // unreachable
}

std::string JsonPointer(std::string_view key) { return "/" + JsonPointerToken(std::string(key)); }

ParamValues ParamSchema::Parse(const nlohmann::json& params, const std::string& source) const {
  if (!params.is_null() && !params.is_object()) {
    ThrowBadValue(source + ": /", params, "must be a JSON object of controller parameters");
  }
  std::vector<std::string> keys;
  std::vector<double> values;
  keys.reserve(specs_.size());
  values.reserve(specs_.size());
  for (const ParamSpec& s : specs_) {
    keys.push_back(s.key);
    values.push_back(s.default_value);
  }
  if (params.is_null()) return ParamValues(std::move(keys), std::move(values));

  for (auto it = params.begin(); it != params.end(); ++it) {
    std::size_t index = specs_.size();
    for (std::size_t i = 0; i < specs_.size(); ++i) {
      if (specs_[i].key == it.key()) index = i;
    }
    const std::string where = source + ": " + JsonPointer(it.key());
    if (index == specs_.size()) {
      std::vector<std::string> known;
      for (const ParamSpec& s : specs_) known.push_back(s.key);
      ThrowBadValue(where, it.value(), "unknown parameter; known parameters: " + Join(known));
    }
    const ParamSpec& s = specs_[index];
    const Interval range = Interval::Closed(s.min_value, s.max_value);
    const std::string allowed = range.ToString() + " (" + s.unit + ")";
    if (!it.value().is_number()) ThrowBadValue(where, it.value(), "must be a number in " + allowed);
    const double v = it.value().get<double>();
    if (!std::isfinite(v) || !range.Contains(v)) {
      ThrowBadValue(where, it.value(), "must be in " + allowed);
    }
    values[index] = v;
  }
  return ParamValues(std::move(keys), std::move(values));
}

nlohmann::json ParamSchema::Defaults() const {
  nlohmann::json out = nlohmann::json::object();
  for (const ParamSpec& s : specs_) out[s.key] = s.default_value;
  return out;
}

void RequireBetweenParams(const ParamValues& values, const std::string& source,
                          std::string_view lo_key, std::string_view key,
                          std::string_view hi_key, std::string_view unit) {
  const double lo = values.Get(lo_key);
  const double v = values.Get(key);
  const double hi = values.Get(hi_key);
  if (lo <= v && v <= hi) return;
  throw InputError(source + ": " + JsonPointer(key) + " = " + FormatNumber(v) +
                   ": must be in [" + std::string(lo_key) + ", " + std::string(hi_key) +
                   "] = [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "] (" +
                   std::string(unit) + ")");
}

}  // namespace faultbench
