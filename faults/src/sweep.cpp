#include "faultbench/faults/sweep.h"

#include <algorithm>
#include <map>
#include <utility>

#include "faultbench/common/error.h"
#include "faultbench/common/strict_json.h"
#include "faultbench/faults/case_file.h"

namespace faultbench {
namespace {

using nlohmann::json;

// The case-name rule of the case loader (case_file.cpp): a variant name is a
// case name.
constexpr std::size_t kMaxCaseNameLength = 64;

bool ValidCaseName(const std::string& name) {
  return !name.empty() && name.size() <= kMaxCaseNameLength &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
         });
}

bool NameChars(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// [a-z0-9_] spelling of a pointer token or path: upper case lowered, any
// other byte '_'.
std::string Sanitised(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c >= 'A' && c <= 'Z') out += static_cast<char>(c - 'A' + 'a');
    else if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_') out += c;
    else out += '_';
  }
  return out;
}

// Whether pointer `inner` lies inside (or is) pointer `outer`.
bool Inside(const std::string& inner, const std::string& outer) {
  return inner == outer || (inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
                            inner[outer.size()] == '/');
}

std::string Values(const std::vector<std::string>& pointers, const std::vector<json>& values) {
  std::string out;
  for (std::size_t i = 0; i < pointers.size(); ++i) {
    out += (i ? ", " : "") + pointers[i] + " = " + JsonValueText(values[i]);
  }
  return out;
}

}  // namespace

bool HasSweep(const json& doc) { return doc.is_object() && doc.contains("sweep"); }

std::string SweepValueSpelling(const json& value, std::size_t position) {
  if (value.is_number()) {
    std::string out;
    for (char c : value.dump()) {
      if (c == '-') out += 'm';
      else if (c == '.') out += 'p';
      else if (c == '+') continue;
      else out += c;
    }
    return out;
  }
  if (value.is_boolean() || value.is_null()) return value.dump();
  if (value.is_string() && NameChars(value.get<std::string>())) return value.get<std::string>();
  return "v" + std::to_string(position);
}

SweepExpansion ExpandSweep(const json& doc, const std::string& file) {
  const std::string f = ValidUtf8(file);
  FB_CHECK(HasSweep(doc), file << ": ExpandSweep on a document without \"sweep\"");
  const json& sweep = doc.at("sweep");
  const std::string at_sweep = f + ": /sweep";
  if (!sweep.is_object() || sweep.empty()) {
    ThrowBadValue(at_sweep, sweep,
                  "must be a non-empty object: JSON pointer into this case -> array of the values "
                  "it takes (e.g. {\"/faults/0/params/length_deficit_mm\": [5, 10, 15]})");
  }
  if (!doc.contains("name") || !doc.at("name").is_string()) {
    ThrowBadValue(f + ": /name", doc.contains("name") ? doc.at("name") : json(nullptr),
                  "must be a string of [a-z0-9_]: a sweep's variants are named "
                  "\"<name>__<label>_<value>...\"");
  }
  json base = doc;
  base.erase("sweep");
  SweepExpansion out;
  out.base_name = doc.at("name").get<std::string>();
  std::size_t count = 1;
  std::string product;
  for (const auto& [key, values] : sweep.items()) {
    const std::string loc = at_sweep + "/" + JsonPointerToken(key);
    if (key.empty()) {
      ThrowBadValue(loc, values,
                    "the key \"\" points at the whole case; a swept key must point at one value "
                    "inside it (e.g. \"/faults/0/params/length_deficit_mm\")");
    }
    json::json_pointer pointer;
    try {
      pointer = json::json_pointer(key);
    } catch (const json::exception&) {
      ThrowBadValue(loc, values,
                    "the key \"" + ValidUtf8(key) +
                        "\" is not a JSON pointer (RFC 6901: \"/token/token...\", with ~0 for ~ "
                        "and ~1 for /)");
    }
    if (Inside(key, "/name") || Inside(key, "/sweep")) {
      ThrowBadValue(loc, values,
                    "cannot sweep " + ValidUtf8(key) +
                        ": a variant's name is made from the case's /name and its values, and "
                        "/sweep is the sweep itself");
    }
    bool resolves = false;
    try {
      (void)base.at(pointer);
      resolves = true;
    } catch (const json::exception&) {
    }
    if (!resolves) {
      ThrowBadValue(loc, values,
                    "the key " + ValidUtf8(key) +
                        " does not resolve in the case: it names no value of it (a swept key "
                        "must already be in the file, with the value each variant replaces)");
    }
    for (const SweepParameter& p : out.parameters) {
      if (Inside(key, p.pointer) || Inside(p.pointer, key)) {
        ThrowBadValue(loc, values,
                      "the key " + ValidUtf8(key) + " overlaps /sweep/" +
                          JsonPointerToken(p.pointer) +
                          ": one pointer lies inside the other's value; sweep each value once");
      }
    }
    if (!values.is_array()) {
      ThrowBadValue(loc, values, "must be an array of the values " + ValidUtf8(key) + " takes");
    }
    if (values.empty()) {
      ThrowBadValue(loc, values, "must list at least one value " + ValidUtf8(key) + " takes");
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (values[i] == values[j]) {
          ThrowBadValue(loc + "/" + std::to_string(i), values[i],
                        "duplicate value of " + ValidUtf8(key) + ": equal to item " +
                            std::to_string(j) + "; each value may appear once");
        }
      }
    }
    SweepParameter p;
    p.pointer = key;
    p.values.assign(values.begin(), values.end());
    product += (product.empty() ? "" : " x ") + std::to_string(values.size());
    // Overflow-safe: stop counting once past the maximum.
    count = count > kMaxSweepVariants ? count : count * values.size();
    out.parameters.push_back(std::move(p));
  }
  if (count > kMaxSweepVariants) {
    ThrowBadValue(at_sweep, sweep,
                  "expands into " + product + " variants, more than the " +
                      std::to_string(kMaxSweepVariants) +
                      " allowed (each is run once per controller): split the sweep");
  }
  // Labels: the last pointer token; where two parameters share it, the
  // first character of each earlier token (an array index whole) before it:
  // "/faults/1/params/direction_deg" -> "f1p_direction_deg".
  std::map<std::string, int> uses;
  for (SweepParameter& p : out.parameters) {
    const std::size_t slash = p.pointer.rfind('/');
    p.label = Sanitised(p.pointer.substr(slash + 1));
    ++uses[p.label];
  }
  for (SweepParameter& p : out.parameters) {
    if (uses[p.label] < 2) continue;
    std::string prefix;
    std::size_t start = 1;
    for (std::size_t slash; (slash = p.pointer.find('/', start)) != std::string::npos;
         start = slash + 1) {
      const std::string token = p.pointer.substr(start, slash - start);
      const bool index = !token.empty() && std::all_of(token.begin(), token.end(), [](char c) {
        return c >= '0' && c <= '9';
      });
      prefix += index ? token : Sanitised(token.substr(0, 1));
    }
    p.label = prefix + "_" + p.label;
  }
  for (std::size_t i = 0; i < out.parameters.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (out.parameters[i].label == out.parameters[j].label) {
        throw InputError(at_sweep + ": /sweep/" + JsonPointerToken(out.parameters[j].pointer) +
                         " and /sweep/" + JsonPointerToken(out.parameters[i].pointer) +
                         " would both be labelled \"" + out.parameters[i].label +
                         "\" in variant names; sweep them in two files");
      }
    }
  }
  // Row-major grid.
  std::vector<std::size_t> index(out.parameters.size(), 0);
  std::map<std::string, std::size_t> names;
  for (std::size_t v = 0; v < count; ++v) {
    SweepVariant variant;
    variant.document = base;
    variant.name = out.base_name;
    std::vector<std::string> pointers;
    for (std::size_t k = 0; k < out.parameters.size(); ++k) {
      const SweepParameter& p = out.parameters[k];
      const json& value = p.values[index[k]];
      variant.values.push_back(value);
      variant.document[json::json_pointer(p.pointer)] = value;
      variant.name += "__" + p.label + "_" + SweepValueSpelling(value, index[k] + 1);
      pointers.push_back(p.pointer);
    }
    if (variant.name.size() > kMaxCaseNameLength) {
      throw InputError(at_sweep + ": the variant name \"" + ValidUtf8(variant.name) + "\" (" +
                       Values(pointers, variant.values) + ") has " +
                       std::to_string(variant.name.size()) + " characters; a case name has at "
                       "most " + std::to_string(kMaxCaseNameLength) +
                       " (it names the run's folder and golden files): shorten the case's /name "
                       "(\"" + ValidUtf8(out.base_name) + "\") or sweep fewer parameters");
    }
    if (!ValidCaseName(variant.name)) {
      throw InputError(at_sweep + ": the variant name \"" + ValidUtf8(variant.name) + "\" (" +
                       Values(pointers, variant.values) +
                       ") is not a case name of [a-z0-9_]: the case's /name must be one");
    }
    const auto [it, added] = names.emplace(variant.name, v);
    if (!added) {
      throw InputError(at_sweep + ": variants " + std::to_string(it->second + 1) + " and " +
                       std::to_string(v + 1) + " are both named \"" + variant.name +
                       "\": two values of one parameter are spelled alike in a name (" +
                       Values(pointers, variant.values) + "); use values spelled apart");
    }
    variant.document["name"] = variant.name;
    out.variants.push_back(std::move(variant));
    // Next index, the last parameter fastest.
    for (std::size_t k = out.parameters.size(); k-- > 0;) {
      if (++index[k] < out.parameters[k].values.size()) break;
      index[k] = 0;
    }
  }
  return out;
}

LoadedCaseFile CasesFromDocument(const json& doc, const std::filesystem::path& file,
                                 const FaultRegistry& registry, const CellParams& cell,
                                 const TaskParams& task) {
  LoadedCaseFile out;
  if (!HasSweep(doc)) {
    out.cases.push_back({ScenarioFromDocument(doc, file, registry, cell, task), std::nullopt});
    return out;
  }
  SweepExpansion expansion = ExpandSweep(doc, file.string());
  std::vector<std::string> pointers;
  for (const SweepParameter& p : expansion.parameters) pointers.push_back(p.pointer);
  for (const SweepVariant& v : expansion.variants) {
    LoadedCase c;
    try {
      c.scenario = ScenarioFromDocument(v.document, file, registry, cell, task);
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + "; in sweep variant \"" + v.name + "\" (" +
                       Values(pointers, v.values) + ")");
    }
    c.origin = SweepOrigin{expansion.base_name, file, pointers, v.values};
    out.cases.push_back(std::move(c));
  }
  out.sweep = std::move(expansion);
  return out;
}

LoadedCaseFile LoadCaseFile(const std::filesystem::path& file, const FaultRegistry& registry,
                            const CellParams& cell, const TaskParams& task) {
  return CasesFromDocument(ReadJsonFile(file, "the case file"), file, registry, cell, task);
}

}  // namespace faultbench
