// Trace storage, CSV text and SHA-256.
#include "faultbench/common/trace.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "faultbench/common/error.h"
#include "faultbench/common/sha256.h"

namespace faultbench {
namespace {

TEST(Sha256, MatchesFips180Vectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PaddingBoundaries) {
  // Lengths 55, 56 and 64 exercise the one- and two-block padding paths;
  // reference digests from coreutils' sha256sum.
  EXPECT_EQ(Sha256Hex(std::string(55, 'x')),
            "d5e285683cd4efc02d021a5c62014694958901005d6f71e89e0989fac77e4072");
  EXPECT_EQ(Sha256Hex(std::string(56, 'x')),
            "04c26261370ee7541549d16dee320c723e3fd14671e66a099afe0a377c16888e");
  EXPECT_EQ(Sha256Hex(std::string(64, 'x')),
            "7ce100971f64e7001e8fe5a51973ecdfe1ced42befe7ee8d5fd6219506b5393c");
}

TEST(Trace, CsvRoundTripsEveryDoubleExactly) {
  Trace trace({"a", "b"});
  const double values[][2] = {{0.1, -1e-300}, {M_PI, 123456789.125}, {5e-324, 1.0 / 3.0}};
  for (const auto& v : values) {
    auto row = trace.AppendRow();
    row[0] = v[0];
    row[1] = v[1];
  }
  std::istringstream in(trace.ToCsv());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "a,b");
  for (const auto& v : values) {
    std::getline(in, line);
    const size_t comma = line.find(',');
    double a = 0, b = 0;
    std::from_chars(line.data(), line.data() + comma, a);
    std::from_chars(line.data() + comma + 1, line.data() + line.size(), b);
    EXPECT_EQ(a, v[0]);
    EXPECT_EQ(b, v[1]);
  }
}

TEST(Trace, HashChangesWithOneUlp) {
  Trace a({"x"}), b({"x"});
  a.AppendRow()[0] = 1.0;
  b.AppendRow()[0] = std::nextafter(1.0, 2.0);
  EXPECT_NE(a.Sha256(), b.Sha256());
  EXPECT_EQ(a.Sha256(), Sha256Hex("x\n1\n"));
}

TEST(Trace, RejectsDuplicateColumns) {
  EXPECT_THROW(Trace({"a", "a"}), InternalError);
}

}  // namespace
}  // namespace faultbench
