// FirstTraceDifference: bit-for-bit comparison of trace prefixes.
#include "faultbench/gate/determinism.h"

#include <cmath>

#include <gtest/gtest.h>

#include "faultbench/common/error.h"

namespace faultbench {
namespace {

Trace Make(size_t rows, double bump_at_row = -1, double bump = 0.0) {
  Trace t({"t_s", "tau_cmd1"});
  for (size_t r = 0; r < rows; ++r) {
    auto row = t.AppendRow();
    row[0] = 0.001 * static_cast<double>(r);
    row[1] = 0.5 + (static_cast<double>(r) == bump_at_row ? bump : 0.0);
  }
  return t;
}

TEST(Determinism, IdenticalPrefixesAgreeAndTheFirstDifferenceIsNamed) {
  EXPECT_FALSE(FirstTraceDifference(Make(300), Make(200), 200));
  // 1e-6 N·m of noise on one tick is found, with its time, row and column.
  EXPECT_EQ(FirstTraceDifference(Make(300), Make(300, 150, 1e-6), 200),
            "t = 0.15 s (row 150), column tau_cmd1: 0.5 != 0.500001");
  // Beyond the compared rows nothing is looked at.
  EXPECT_FALSE(FirstTraceDifference(Make(300), Make(300, 250, 1.0), 200));
  // The sign of zero counts (bit for bit).
  Trace z = Make(3);
  Trace nz({"t_s", "tau_cmd1"});
  for (size_t r = 0; r < 3; ++r) {
    auto row = nz.AppendRow();
    row[0] = 0.001 * static_cast<double>(r);
    row[1] = r == 2 ? -0.0 : 0.5;
  }
  z = Trace({"t_s", "tau_cmd1"});
  for (size_t r = 0; r < 3; ++r) {
    auto row = z.AppendRow();
    row[0] = 0.001 * static_cast<double>(r);
    row[1] = r == 2 ? 0.0 : 0.5;
  }
  EXPECT_TRUE(FirstTraceDifference(z, nz, 3));
}

TEST(Determinism, ShortTracesAndOtherColumns) {
  EXPECT_EQ(FirstTraceDifference(Make(300), Make(100), 200), "only 100 of 200 rows");
  EXPECT_THROW(FirstTraceDifference(Make(3), Trace({"t_s"}), 1), InternalError);
}

}  // namespace
}  // namespace faultbench
