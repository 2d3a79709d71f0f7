#include "faultbench/common/strict_json.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <system_error>

#include "faultbench/common/error.h"
#include "faultbench/common/format.h"

namespace faultbench {
namespace {

using nlohmann::json;

// Length of the valid UTF-8 sequence starting at text[i], or 0 if the bytes
// there are not one (RFC 3629: no overlong forms, no surrogates, <= U+10FFFF).
std::size_t Utf8SequenceLength(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b0 = byte(i);
  if (b0 < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    if (b0 == 0xE0) lo = 0xA0;
    if (b0 == 0xED) hi = 0x9F;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    if (b0 == 0xF0) lo = 0x90;
    if (b0 == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

std::string HexByte(unsigned char b) {
  static const char* digits = "0123456789ABCDEF";
  return std::string("0x") + digits[b >> 4] + digits[b & 0xF];
}

// Checks what nlohmann would either crash on (deep nesting) or report
// unhelpfully, before parsing: NUL bytes, invalid UTF-8, nesting deeper than
// kMaxJsonDepth, numbers outside the double range. Positions are 1-based
// "line L, column C" (column in bytes).
void PreScan(const std::string& text, const std::string& source) {
  std::size_t line = 1, line_start = 0;
  const auto where = [&](std::size_t i) {
    return source + ": line " + std::to_string(line) + ", column " +
           std::to_string(i - line_start + 1) + ": ";
  };
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '\0') {
      throw InputError(where(i) + "NUL byte; JSON text must not contain NUL bytes");
    }
    const std::size_t n = Utf8SequenceLength(text, i);
    if (n == 0) {
      throw InputError(where(i) + "invalid UTF-8 byte " +
                       HexByte(static_cast<unsigned char>(c)) + "; JSON text must be UTF-8");
    }
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        throw InputError(where(i) + "nesting deeper than " + std::to_string(kMaxJsonDepth) +
                         " levels of arrays and objects");
      }
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      std::size_t end = i;
      while (end < text.size() && std::string_view("+-.eE0123456789").find(text[end]) !=
                                      std::string_view::npos) {
        ++end;
      }
      const std::string token = text.substr(i, end - i);
      errno = 0;
      char* parsed_end = nullptr;
      const double value = std::strtod(token.c_str(), &parsed_end);
      if (parsed_end != token.c_str() && std::isinf(value)) {
        throw InputError(where(i) + "number " + token +
                         " is out of range; numbers must be finite doubles (|x| < 1.8e308)");
      }
      i = end;
      continue;
    }
    if (c == '\n') {
      ++line;
      line_start = i + 1;
    }
    i += n;
  }
}

}  // namespace

std::string ValidUtf8(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = Utf8SequenceLength(text, i);
    if (n == 0) {
      out += "\\x" + HexByte(static_cast<unsigned char>(text[i])).substr(2);
      ++i;
    } else {
      out.append(text, i, n);
      i += n;
    }
  }
  return out;
}

json ParseJsonText(const std::string& text, const std::string& source) {
  PreScan(text, source);
  // Duplicate keys are an error (nlohmann would keep the last one).
  std::vector<std::set<std::string>> keys;
  const json::parser_callback_t callback = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start: keys.emplace_back(); break;
      case json::parse_event_t::object_end: keys.pop_back(); break;
      case json::parse_event_t::key:
        if (!keys.back().insert(parsed.get<std::string>()).second) {
          throw InputError(source + ": duplicate key \"" + ValidUtf8(parsed.get<std::string>()) +
                           "\" in an object; each key may appear once");
        }
        break;
      default: break;
    }
    return true;
  };
  try {
    // Strict: anything but whitespace after the value is a parse error.
    return json::parse(text, callback, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const json::parse_error& e) {
    throw InputError(source + ": not valid JSON: " + ValidUtf8(e.what()));
  } catch (const json::out_of_range& e) {
    throw InputError(source + ": not valid JSON: " + ValidUtf8(e.what()));
  }
}

json ReadJsonFile(const std::filesystem::path& file, const std::string& what) {
  namespace fs = std::filesystem;
  const std::string f = ValidUtf8(file.string());
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (ec || !fs::exists(status)) throw InputError(f + ": cannot open " + what);
  if (fs::is_directory(status)) {
    throw InputError(f + ": is a directory; " + what + " must be a regular file");
  }
  if (!fs::is_regular_file(status)) {
    const std::string kind = fs::is_fifo(status)              ? "a FIFO"
                             : fs::is_character_file(status) ? "a character device"
                             : fs::is_block_file(status)     ? "a block device"
                             : fs::is_socket(status)         ? "a socket"
                                                             : "not a regular file";
    throw InputError(f + ": is " + kind + "; " + what + " must be a regular file");
  }
  const std::string too_large = f + ": larger than " + std::to_string(kMaxJsonFileBytes) +
                                " bytes (16 MiB), the limit for " + what;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) throw InputError(f + ": cannot open " + what + " (" + ec.message() + ")");
  if (size > kMaxJsonFileBytes) throw InputError(too_large);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(f + ": cannot open " + what);
  // Read in blocks up to one byte more than the limit (the file may grow
  // meanwhile), into a string sized for the file as it was: a buffer of the
  // whole limit, zeroed, cost 16 MiB of memset and page faults per file.
  std::string text;
  text.reserve(static_cast<std::size_t>(size) + 1);
  std::array<char, 64 * 1024> block;
  while (text.size() <= kMaxJsonFileBytes) {
    const std::size_t want = std::min(block.size(), kMaxJsonFileBytes + 1 - text.size());
    in.read(block.data(), static_cast<std::streamsize>(want));
    text.append(block.data(), static_cast<std::size_t>(in.gcount()));
    if (!in) break;
  }
  if (in.bad()) throw InputError(f + ": cannot read " + what);
  if (text.size() > kMaxJsonFileBytes) throw InputError(too_large);
  return ParseJsonText(text, f);
}

std::string Join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i == 0 ? "" : separator) + items[i];
  return out;
}

bool Interval::Contains(double value) const {
  const bool above = lo_closed ? value >= lo : value > lo;
  const bool below = hi_closed ? value <= hi : value < hi;
  return above && below;
}

std::string Interval::ToString() const {
  return std::string(lo_closed ? "[" : "(") + FormatNumber(lo) + ", " + FormatNumber(hi) +
         (hi_closed ? "]" : ")");
}

std::string JsonValueText(const json& value) {
  constexpr std::size_t kMaxChars = 80;
  std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  if (text.size() > kMaxChars) {
    // Cut on a character boundary so the text stays valid UTF-8.
    std::size_t cut = kMaxChars - 3;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
    text = text.substr(0, cut) + "...";
  }
  return text;
}

void ThrowBadValue(const std::string& location, const json& value, const std::string& allowed) {
  throw InputError(location + " = " + JsonValueText(value) + ": " + allowed);
}

std::string JsonPointerToken(const std::string& key) {
  std::string token;
  for (char c : ValidUtf8(key)) {
    if (c == '~') token += "~0";
    else if (c == '/') token += "~1";
    else token += c;
  }
  return token;
}

JsonObjectReader::JsonObjectReader(const json& value, std::string location,
                                   std::vector<std::string> allowed_keys, const std::string& what)
    : object_(value), location_(std::move(location)), allowed_(std::move(allowed_keys)) {
  if (!object_.is_object()) ThrowBadValue(location_, object_, "must be an object (" + what + ")");
  for (const auto& [key, item] : object_.items()) {
    if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) {
      ThrowBadValue(Location(key), item,
                    "unknown key; allowed: " + (allowed_.empty() ? "none" : Join(allowed_)));
    }
  }
}

std::string JsonObjectReader::Location(const std::string& key) const {
  return location_ + "/" + JsonPointerToken(key);
}

void JsonObjectReader::Require(const std::string& key, const std::string& what) const {
  if (!Has(key)) throw InputError(Location(key) + ": missing; required (" + what + ")");
}

double JsonObjectReader::CheckNumber(const std::string& key, const Interval& range,
                                     const std::string& unit) const {
  const json& value = Get(key);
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
  const json& value = Get(key);
  if (!value.is_string()) ThrowBadValue(Location(key), value, "must be a string (" + what + ")");
  return value.get<std::string>();
}

double JsonObjectReader::NumberIn(const std::string& key, const Interval& range,
                                  const std::string& allowed) const {
  const json& v = Get(key);
  if (!v.is_number() || !range.Contains(v.get<double>())) ThrowBadValue(Location(key), v, allowed);
  return v.get<double>();
}

std::optional<double> JsonObjectReader::NumberInOrNull(const std::string& key,
                                                       const Interval& range,
                                                       const std::string& allowed) const {
  if (Get(key).is_null()) return std::nullopt;
  return NumberIn(key, range, allowed);
}

long long JsonObjectReader::IntegerIn(const std::string& key, long long lo, long long hi,
                                      const std::string& allowed) const {
  const json& v = Get(key);
  if (!v.is_number_integer()) ThrowBadValue(Location(key), v, allowed);
  // An unsigned value above the signed range is out of any [lo, hi] here.
  if (v.is_number_unsigned() &&
      v.get<unsigned long long>() > static_cast<unsigned long long>(hi)) {
    ThrowBadValue(Location(key), v, allowed);
  }
  const long long n = v.get<long long>();
  if (n < lo || n > hi) ThrowBadValue(Location(key), v, allowed);
  return n;
}

std::string JsonObjectReader::String(const std::string& key, bool nullable,
                                     const std::string& allowed) const {
  const json& v = Get(key);
  if (nullable && v.is_null()) return "";
  if (!v.is_string()) ThrowBadValue(Location(key), v, allowed);
  return v.get<std::string>();
}

}  // namespace faultbench
