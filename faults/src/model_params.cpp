#include "faultbench/faults/model_params.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "faultbench/common/error.h"
#include "faultbench/common/format.h"
#include "faultbench/common/strict_json.h"

namespace faultbench {
namespace {

using nlohmann::json;

// The keys of the object at `prefix` ("" for /model itself, "/contact" ...):
// the next segment of every table pointer below it, in table order.
std::vector<std::string> KeysBelow(const std::string& prefix) {
  std::vector<std::string> keys;
  for (const ModelParamSpec& spec : ModelParamSpecs()) {
    if (spec.pointer.compare(0, prefix.size() + 1, prefix + "/") != 0) continue;
    const std::string rest = spec.pointer.substr(prefix.size() + 1);
    const std::string key = rest.substr(0, rest.find('/'));
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  return keys;
}

std::string BodyOf(const std::string& fault) {
  if (fault == "human_push") return "no person pushing the drill housing";
  if (fault == "hand_on_plate") return "no body part resting on the plate";
  return "nothing";
}

void Read(const json& value, const std::string& location, const std::string& prefix,
          const Scenario& scenario, std::map<std::string, double>* out) {
  const std::string what = prefix.empty() ? "modelling parameters" : "modelling parameters " + prefix;
  const JsonObjectReader r(value, location, KeysBelow(prefix), what);
  for (const std::string& key : r.allowed_keys()) {
    if (!r.Has(key)) continue;
    const std::string pointer = prefix + "/" + key;
    const ModelParamSpec* spec = FindModelParam(pointer);
    if (spec == nullptr) {
      Read(r.Get(key), r.Location(key), pointer, scenario, out);
      continue;
    }
    const std::string kind = spec->integer ? "a whole number" : "a number";
    const double v = r.NumberIn(key, spec->range,
                                "must be " + kind + " in " + spec->range.ToString() + " (" +
                                    spec->unit + "): " + spec->why);
    if (spec->integer && v != std::floor(v)) {
      ThrowBadValue(r.Location(key), r.Get(key),
                    "must be " + kind + " in " + spec->range.ToString() + " (" + spec->unit +
                        "): " + spec->why);
    }
    if (!spec->requires_fault.empty() &&
        std::none_of(scenario.faults.begin(), scenario.faults.end(),
                     [&](const FaultSpec& f) { return f.type == spec->requires_fault; })) {
      ThrowBadValue(r.Location(key), r.Get(key),
                    "the case has no " + spec->requires_fault + " fault, so there is " +
                        BodyOf(spec->requires_fault) +
                        " for this key to act on; add one to /faults or remove the key");
    }
    (*out)[pointer] = v;
  }
}

}  // namespace

std::map<std::string, double> ReadModelParams(const json& value, const std::string& location,
                                              const Scenario& scenario) {
  std::map<std::string, double> out;
  Read(value, location, "", scenario, &out);
  return out;
}

}  // namespace faultbench
