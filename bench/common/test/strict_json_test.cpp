// The strict JSON reader: every rejection path with its exact message.
#include "faultbench/common/strict_json.h"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "faultbench/common/error.h"

namespace faultbench {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// A fresh folder per test (mkdtemp), removed afterwards.
class StrictJsonFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "faultbench_strict_json_XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& bytes) {
    const fs::path file = dir_ / name;
    std::ofstream out(file, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return file;
  }

  fs::path dir_;
};

// The message of the InputError `f` throws ("no error" if none).
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string FileError(const fs::path& file) {
  return ErrorOf([&] { ReadJsonFile(file, "the test file"); });
}
std::string TextError(const std::string& text) {
  return ErrorOf([&] { ParseJsonText(text, "t.json"); });
}

// Independent oracle: true if every byte is ASCII (all messages here are).
bool IsAscii(const std::string& s) {
  for (char c : s) {
    if (static_cast<unsigned char>(c) >= 0x80) return false;
  }
  return true;
}

TEST_F(StrictJsonFiles, ReadsARegularFile) {
  const fs::path file = Write("ok.json", "{\"a\": [1, 2.5, \"x\"], \"b\": null}\n");
  EXPECT_EQ(ReadJsonFile(file, "the test file"), json::parse(R"({"a": [1, 2.5, "x"], "b": null})"));
}

TEST_F(StrictJsonFiles, MissingFile) {
  EXPECT_EQ(FileError(dir_ / "none.json"), (dir_ / "none.json").string() + ": cannot open the test file");
}

TEST_F(StrictJsonFiles, Directory) {
  EXPECT_EQ(FileError(dir_), dir_.string() + ": is a directory; the test file must be a regular file");
}

TEST_F(StrictJsonFiles, Fifo) {
  const fs::path fifo = dir_ / "fifo.json";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // Would block forever if the reader opened it.
  EXPECT_EQ(FileError(fifo), fifo.string() + ": is a FIFO; the test file must be a regular file");
}

TEST_F(StrictJsonFiles, CharacterDevice) {
  EXPECT_EQ(FileError("/dev/zero"),
            "/dev/zero: is a character device; the test file must be a regular file");
}

TEST_F(StrictJsonFiles, TooLarge) {
  const fs::path at_limit = Write("limit.json", "");
  // Sparse files: no 16 MiB written to disk. At the limit the size is fine
  // (the NUL bytes are what is rejected), one byte more is too large.
  fs::resize_file(at_limit, kMaxJsonFileBytes);
  EXPECT_EQ(FileError(at_limit), at_limit.string() +
                                     ": line 1, column 1: NUL byte; JSON text must not contain "
                                     "NUL bytes");
  fs::resize_file(at_limit, kMaxJsonFileBytes + 1);
  EXPECT_EQ(FileError(at_limit), at_limit.string() +
                                     ": larger than 16777216 bytes (16 MiB), the limit for the "
                                     "test file");
  EXPECT_EQ(kMaxJsonFileBytes, 16u * 1024u * 1024u);
}

TEST_F(StrictJsonFiles, NulByte) {
  const fs::path file = Write("nul.json", std::string("{\"a\": 1}\n\0", 10));
  EXPECT_EQ(FileError(file),
            file.string() + ": line 2, column 1: NUL byte; JSON text must not contain NUL bytes");
  EXPECT_EQ(TextError(std::string("{\"a\": \"x\0y\"}", 12)),
            "t.json: line 1, column 9: NUL byte; JSON text must not contain NUL bytes");
}

TEST_F(StrictJsonFiles, TrailingGarbage) {
  const fs::path file = Write("trail.json", "{\"a\": 1} x");
  EXPECT_EQ(FileError(file),
            file.string() +
                ": not valid JSON: [json.exception.parse_error.101] parse error at line 1, "
                "column 10: syntax error while parsing value - invalid literal; last read: "
                "'1} x'; expected end of input");
  EXPECT_EQ(TextError("{} {}"),
            "t.json: not valid JSON: [json.exception.parse_error.101] parse error at line 1, "
            "column 4: syntax error while parsing value - unexpected '{'; expected end of input");
  // Trailing whitespace is fine.
  EXPECT_EQ(TextError("{}\n \t\r\n"), "no error");
}

TEST_F(StrictJsonFiles, DepthIsCappedBeforeParsing) {
  const fs::path file = Write("deep.json", std::string(100000, '[') + std::string(100000, ']'));
  EXPECT_EQ(FileError(file), file.string() +
                                 ": line 1, column 65: nesting deeper than 64 levels of arrays "
                                 "and objects");
  // Exactly 64 levels parse; brackets inside strings do not count.
  std::string deepest = std::string(63, '[') + "{\"k\": \"[[[[{{{{\"}" + std::string(63, ']');
  EXPECT_EQ(TextError(deepest), "no error");
  EXPECT_EQ(TextError("{\"a\":" + std::string(64, '[') + std::string(64, ']') + "}"),
            "t.json: line 1, column 69: nesting deeper than 64 levels of arrays and objects");
  // An escaped quote does not end the string.
  EXPECT_EQ(TextError("[\"\\\"[[[[\"]"), "no error");
}

TEST_F(StrictJsonFiles, NumbersOutOfTheDoubleRange) {
  const fs::path file = Write("big.json", "{\n  \"a\": 1e400\n}");
  EXPECT_EQ(FileError(file),
            file.string() +
                ": line 2, column 8: number 1e400 is out of range; numbers must be finite "
                "doubles (|x| < 1.8e308)");
  EXPECT_EQ(TextError("[-1.5E+309]"),
            "t.json: line 1, column 2: number -1.5E+309 is out of range; numbers must be finite "
            "doubles (|x| < 1.8e308)");
  // The largest double and an underflow to 0 are accepted; digits in
  // strings are not numbers.
  EXPECT_EQ(ParseJsonText("[1.7976931348623157e308, 1e-400, \"1e400\"]", "t.json"),
            json::parse("[1.7976931348623157e308, 0.0, \"1e400\"]"));
}

TEST_F(StrictJsonFiles, InvalidUtf8InAStringValue) {
  const fs::path file = Write("utf8.json", "{\"name\": \"caf\xC3\xA9 \xFF\"}");
  const std::string message = FileError(file);
  EXPECT_EQ(message, file.string() +
                         ": line 1, column 17: invalid UTF-8 byte 0xFF; JSON text must be UTF-8");
  EXPECT_TRUE(IsAscii(message));
  // Overlong form and a UTF-16 surrogate are invalid UTF-8 too.
  EXPECT_EQ(TextError("[\"\xC0\x80\"]"),
            "t.json: line 1, column 3: invalid UTF-8 byte 0xC0; JSON text must be UTF-8");
  EXPECT_EQ(TextError("[\"\xED\xA0\x80\"]"),
            "t.json: line 1, column 3: invalid UTF-8 byte 0xED; JSON text must be UTF-8");
  // Valid multi-byte text parses.
  EXPECT_EQ(ParseJsonText("[\"caf\xC3\xA9 \xF0\x9F\x94\xA9\"]", "t.json")[0],
            "caf\xC3\xA9 \xF0\x9F\x94\xA9");
}

TEST_F(StrictJsonFiles, FileNameWithInvalidUtf8IsEscapedInMessages) {
  const fs::path file = dir_ / "bad\xFF.json";
  const std::string message = FileError(file);
  EXPECT_EQ(message, dir_.string() + "/bad\\xFF.json: cannot open the test file");
  EXPECT_TRUE(IsAscii(message));
}

TEST(StrictJson, DuplicateKeys) {
  EXPECT_EQ(TextError(R"({"a": {"b": 1, "b": 2}})"),
            "t.json: duplicate key \"b\" in an object; each key may appear once");
  EXPECT_EQ(TextError(R"([{"b": 1}, {"b": 2}])"), "no error");
}

TEST(StrictJson, SyntaxErrorNamesTheSource) {
  EXPECT_EQ(TextError("{ nope"),
            "t.json: not valid JSON: [json.exception.parse_error.101] parse error at line 1, "
            "column 4: syntax error while parsing object key - invalid literal; last read: "
            "'{ no'; expected string literal");
}

// ------------------------------------------------------------ the object view

const char* kDoc = R"({"length_m": 0.5, "count": 3, "label": "x", "maybe": null, "k/~": 1})";

TEST(JsonObjectReader, UnknownKeyListsTheAllowedOnes) {
  const json doc = json::parse(R"({"length_m": 1, "colour": "red"})");
  EXPECT_EQ(ErrorOf([&] { JsonObjectReader(doc, "f.json: ", {"length_m", "count"}, "a part"); }),
            "f.json: /colour = \"red\": unknown key; allowed: length_m, count");
  EXPECT_EQ(ErrorOf([&] { JsonObjectReader(doc, "f.json: /p", {}, "a part"); }),
            "f.json: /p/colour = \"red\": unknown key; allowed: none");
  // Keys are escaped as JSON pointer tokens.
  const json odd = json::parse(R"({"a/b~c": 1})");
  EXPECT_EQ(ErrorOf([&] { JsonObjectReader(odd, "f.json: ", {"x"}, "a part"); }),
            "f.json: /a~1b~0c = 1: unknown key; allowed: x");
}

TEST(JsonObjectReader, NotAnObject) {
  EXPECT_EQ(ErrorOf([&] { JsonObjectReader(json::array({1}), "f.json: /p", {"a"}, "a part"); }),
            "f.json: /p = [1]: must be an object (a part)");
}

TEST(JsonObjectReader, TypedGettersAndTheirMessages) {
  const json doc = json::parse(kDoc);
  const JsonObjectReader r(doc, "f.json: ", {"length_m", "count", "label", "maybe", "k/~", "w"},
                           "a part");
  EXPECT_EQ(r.Location("k/~"), "f.json: /k~1~0");
  EXPECT_EQ(r.RequiredNumber("length_m", Interval::Closed(0, 1), "m", "length in m"), 0.5);
  EXPECT_EQ(r.OptionalNumber("w", Interval::Closed(0, 1), "m", 0.25), 0.25);
  // missing
  EXPECT_EQ(ErrorOf([&] { r.RequiredNumber("w", Interval::Closed(0, 1), "m", "width in m"); }),
            "f.json: /w: missing; required (width in m)");
  // wrong type
  EXPECT_EQ(ErrorOf([&] { r.CheckNumber("label", Interval::Closed(0, 1), "m"); }),
            "f.json: /label = \"x\": must be a number in [0, 1] (m)");
  EXPECT_EQ(ErrorOf([&] { r.RequiredString("count", "a name"); }),
            "f.json: /count = 3: must be a string (a name)");
  // out of range, open ends
  EXPECT_EQ(ErrorOf([&] { r.CheckNumber("length_m", Interval::ClosedOpen(0, 0.5), "m"); }),
            "f.json: /length_m = 0.5: must be in [0, 0.5) (m)");
  EXPECT_EQ(ErrorOf([&] { r.CheckNumber("count", Interval::OpenClosed(3, 5), "1"); }),
            "f.json: /count = 3: must be in (3, 5] (1)");
  // the getters with a whole "allowed" text
  const Interval positive = Interval::Open(0, std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.NumberIn("length_m", positive, "must be > 0"), 0.5);
  EXPECT_EQ(ErrorOf([&] { r.NumberIn("label", positive, "must be a number > 0 (m)"); }),
            "f.json: /label = \"x\": must be a number > 0 (m)");
  EXPECT_FALSE(r.NumberInOrNull("maybe", positive, "must be > 0 or null"));
  EXPECT_EQ(*r.NumberInOrNull("length_m", positive, "must be > 0 or null"), 0.5);
  EXPECT_EQ(r.IntegerIn("count", 1, 29, "must be an integer in [1, 29]"), 3);
  EXPECT_EQ(ErrorOf([&] { r.IntegerIn("count", 4, 29, "must be an integer in [4, 29]"); }),
            "f.json: /count = 3: must be an integer in [4, 29]");
  EXPECT_EQ(ErrorOf([&] { r.IntegerIn("length_m", 0, 29, "must be an integer in [0, 29]"); }),
            "f.json: /length_m = 0.5: must be an integer in [0, 29]");
  EXPECT_EQ(r.String("label", false, "must be a string"), "x");
  EXPECT_EQ(r.String("maybe", true, "must be a string or null"), "");
  EXPECT_EQ(ErrorOf([&] { r.String("maybe", false, "must be a string"); }),
            "f.json: /maybe = null: must be a string");
}

TEST(JsonObjectReader, HugeUnsignedIsOutOfAnyIntegerRange) {
  const json doc = json::parse(R"({"n": 18446744073709551615})");
  const JsonObjectReader r(doc, "f.json: ", {"n"}, "a part");
  EXPECT_EQ(ErrorOf([&] { r.IntegerIn("n", 1, 29, "must be an integer in [1, 29]"); }),
            "f.json: /n = 18446744073709551615: must be an integer in [1, 29]");
}

// ------------------------------------------------------------ text helpers

TEST(StrictJson, ValueTextIsShortAndValidUtf8) {
  // nlohmann's plain dump() throws type_error.316 on this string.
  const json bad = std::string("a\xFF");
  EXPECT_THROW((void)bad.dump(), json::type_error);
  EXPECT_EQ(JsonValueText(bad), "\"a\xEF\xBF\xBD\"");  // U+FFFD
  const std::string long_text(100, 'x');
  EXPECT_EQ(JsonValueText(long_text), "\"" + std::string(76, 'x') + "...");
  // A cut never splits a multi-byte character: after the quote and "x",
  // byte 77 is the second byte of the 38th two-byte character, so the cut
  // keeps 37 of them.
  std::string accents = "x";
  for (int i = 0; i < 50; ++i) accents += "\xC3\xA9";
  std::string expected = "\"x";
  for (int i = 0; i < 37; ++i) expected += "\xC3\xA9";
  EXPECT_EQ(JsonValueText(accents), expected + "...");
  EXPECT_EQ(ErrorOf([&] { ThrowBadValue("f.json: /a", bad, "must be ASCII"); }),
            "f.json: /a = \"a\xEF\xBF\xBD\": must be ASCII");
}

TEST(StrictJson, ValidUtf8EscapesOnlyBadBytes) {
  EXPECT_EQ(ValidUtf8("plain"), "plain");
  EXPECT_EQ(ValidUtf8("caf\xC3\xA9"), "caf\xC3\xA9");
  EXPECT_EQ(ValidUtf8("\xF0\x9F\x94\xA9"), "\xF0\x9F\x94\xA9");
  EXPECT_EQ(ValidUtf8("a\xFF" "b"), "a\\xFFb");
  EXPECT_EQ(ValidUtf8("\xC3"), "\\xC3");              // truncated sequence
  EXPECT_EQ(ValidUtf8("\xE0\x80\x80"), "\\xE0\\x80\\x80");  // overlong
  EXPECT_EQ(ValidUtf8("\xF4\x90\x80\x80"), "\\xF4\\x90\\x80\\x80");  // above U+10FFFF
}

TEST(StrictJson, JoinAndIntervalText) {
  EXPECT_EQ(Join({}), "");
  EXPECT_EQ(Join({"a"}), "a");
  EXPECT_EQ(Join({"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(Join({"a", "b"}, " | "), "a | b");
  EXPECT_EQ(Interval::Closed(0, 25).ToString(), "[0, 25]");
  EXPECT_EQ(Interval::OpenClosed(0, 600).ToString(), "(0, 600]");
  EXPECT_TRUE(Interval::ClosedOpen(0, 1).Contains(0));
  EXPECT_FALSE(Interval::ClosedOpen(0, 1).Contains(1));
  EXPECT_FALSE(Interval::Closed(0, 1).Contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(JsonPointerToken("a/b~c"), "a~1b~0c");
}

}  // namespace
}  // namespace faultbench
