// Trace storage, CSV text, fingerprint and the SHA-256 wrapper (libcrypto).
#include "faultbench/common/trace.h"

#include <charconv>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "faultbench/common/error.h"
#include "faultbench/common/file_io.h"
#include "faultbench/common/sha256.h"
#include "scratch_dir.h"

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

TEST(Sha256, IncrementalEqualsOneShot) {
  // FIPS 180-2 example 2 fed in uneven pieces, and an empty update.
  Sha256 h;
  const std::string text = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  h.Update(text.substr(0, 3));
  h.Update("", 0);
  h.Update(text.substr(3, 50));
  h.Update(text.substr(53));
  EXPECT_EQ(h.HexDigest(), "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_THROW(h.HexDigest(), InternalError);
  EXPECT_THROW(h.Update("x"), InternalError);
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

TEST(Trace, FingerprintChangesWithOneUlp) {
  Trace a({"x"}), b({"x"});
  a.AppendRow()[0] = 1.0;
  b.AppendRow()[0] = std::nextafter(1.0, 2.0);
  EXPECT_NE(a.Fingerprint(), b.Fingerprint());
  // The documented layout written out by hand: tag, header, 1.0 as
  // little-endian binary64 (0x3ff0000000000000).
  EXPECT_EQ(a.Fingerprint(),
            Sha256Hex(std::string("faultbench samples v1\nx\n") +
                      std::string("\x00\x00\x00\x00\x00\x00\xf0\x3f", 8)));
  EXPECT_EQ(b.Fingerprint(),
            Sha256Hex(std::string("faultbench samples v1\nx\n") +
                      std::string("\x01\x00\x00\x00\x00\x00\xf0\x3f", 8)));
}

TEST(Trace, FingerprintIsOverSamplesInRowOrder) {
  // Two rows of two columns: row 0 (0.5, -0.0), row 1 (-2, 0); -0.0 and 0
  // differ in their sign bit, and so do the fingerprints.
  Trace t({"a", "b"});
  auto r0 = t.AppendRow();
  r0[0] = 0.5;
  r0[1] = -0.0;
  auto r1 = t.AppendRow();
  r1[0] = -2.0;
  std::string bytes = "faultbench samples v1\na,b\n";
  bytes += std::string("\x00\x00\x00\x00\x00\x00\xe0\x3f", 8);  // 0.5
  bytes += std::string("\x00\x00\x00\x00\x00\x00\x00\x80", 8);  // -0.0
  bytes += std::string("\x00\x00\x00\x00\x00\x00\x00\xc0", 8);  // -2
  bytes += std::string(8, '\0');                                     // 0
  EXPECT_EQ(t.Fingerprint(), Sha256Hex(bytes));
  Trace renamed({"a", "c"});
  auto s0 = renamed.AppendRow();
  s0[0] = 0.5;
  s0[1] = -0.0;
  renamed.AppendRow()[0] = -2.0;
  EXPECT_NE(renamed.Fingerprint(), t.Fingerprint()) << "the column names are part of it";
}

TEST(Trace, WriteCsvWritesToCsvInPieces) {
  // More rows than one write piece (1000 rows), so the pieces join.
  Trace t({"i", "v"});
  for (int i = 0; i < 2500; ++i) {
    auto row = t.AppendRow();
    row[0] = i;
    row[1] = 1.0 / (i + 1);
  }
  const testing::ScratchDir dir("trace_csv");
  t.WriteCsv(dir / "trace.csv");
  std::ifstream in(dir / "trace.csv", std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), t.ToCsv());
}

TEST(Trace, WriteCsvNamesTheFileItCannotWriteAndTheSystemsReason) {
  Trace t({"x"});
  t.AppendRow()[0] = 1.0;
  try {
    t.WriteCsv("/nonexistent-folder/trace.csv");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent-folder/trace.csv.tmp: cannot create: No such file or directory");
  }
  // The rename onto a folder fails after every row was written: the
  // temporary file is removed and the folder left as it was.
  const testing::ScratchDir dir("trace_csv_fail");
  std::filesystem::create_directories(dir / "trace.csv" / "inside");
  EXPECT_THROW(t.WriteCsv(dir / "trace.csv"), IoError);
  EXPECT_TRUE(std::filesystem::is_directory(dir / "trace.csv" / "inside"));
  EXPECT_FALSE(std::filesystem::exists(dir / "trace.csv.tmp"));
}

TEST(Trace, RejectsDuplicateColumns) {
  EXPECT_THROW(Trace({"a", "a"}), InternalError);
}

// A trace reserved for a long run sits in a block of its own on a 2 MiB
// boundary (LargeBufferAllocator); its rows, CSV and fingerprint are those of
// the same rows in a small trace grown row by row (std::allocator).
TEST(Trace, ALargeTraceIsA2MiBAlignedBlockWithTheSameSamples) {
  const std::vector<std::string> columns = {"t", "x", "y"};
  Trace large(columns), small(columns);
  const size_t rows = 200000;  // 4.8 MB
  large.Reserve(rows);
  for (size_t r = 0; r < rows; ++r) {
    for (Trace* t : {&large, &small}) {
      std::span<double> row = t->AppendRow();
      row[0] = 0.001 * static_cast<double>(r);
      row[1] = std::sin(0.01 * static_cast<double>(r));
      row[2] = -1.0 / (1.0 + static_cast<double>(r));
    }
  }
  EXPECT_EQ(large.num_rows(), rows);
  EXPECT_EQ(large.Fingerprint(), small.Fingerprint());
  EXPECT_EQ(large.at(rows - 1, 2), -1.0 / static_cast<double>(rows));
  // A copy (RunRecord is copied) and a move keep the samples.
  const Trace copy = large;
  EXPECT_EQ(copy.Fingerprint(), small.Fingerprint());
  Trace moved = std::move(large);
  EXPECT_EQ(moved.Fingerprint(), small.Fingerprint());
}

// The allocator's own contract: large blocks aligned and writable to their
// last byte, small ones from std::allocator.
TEST(LargeBufferAllocator, LargeBlocksAreAlignedAndWholeSmallOnesAreOrdinary) {
  LargeBufferAllocator<double> a;
  for (const size_t n : {size_t{262144}, size_t{262145}, size_t{3500000}}) {
    double* p = a.allocate(n);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % kLargeBufferBytes, 0u) << n;
    p[0] = 1.0;
    p[n - 1] = 2.0;
    EXPECT_EQ(p[0] + p[n - 1], 3.0);
    a.deallocate(p, n);
  }
  double* q = a.allocate(16);
  q[15] = 4.0;
  EXPECT_EQ(q[15], 4.0);
  a.deallocate(q, 16);
}

}  // namespace
}  // namespace faultbench
