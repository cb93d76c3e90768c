// The progress line's ETA (io/app/progress.hpp): from the time simulated in this process,
// so a resumed run or sweep does not count what earlier processes did as its own.
#include <gtest/gtest.h>

#include <cmath>

#include "io/app/progress.hpp"

namespace wetbed::io {
namespace {

TEST(Progress, EtaFromTheTimeSimulatedHere) {
  // A fresh run: 5 s of wall for 1 s of 10: 9 s left at 5 s each.
  EXPECT_DOUBLE_EQ(progress_eta(5.0, 1.0, 0.0, 10.0), 45.0);
  // Resumed at 3 s of 105: 0.1 s simulated in 10 s of wall, 101.9 s left (10 190 s). Counted
  // from t = 0 it would read 10 * 101.9 / 3.1 = 329 s.
  EXPECT_NEAR(progress_eta(10.0, 3.1, 3.0, 105.0), 10190.0, 1e-6);
  // No progress yet, or nothing to do: no ETA, or none left.
  EXPECT_TRUE(std::isnan(progress_eta(10.0, 3.0, 3.0, 105.0)));
  EXPECT_DOUBLE_EQ(progress_eta(10.0, 5.0, 5.0, 5.0), 0.0);
  EXPECT_EQ(format_duration(progress_eta(10.0, 3.1, 3.0, 105.0)), "2:49:50");
  EXPECT_EQ(format_duration(NAN), "--:--:--");
}

}  // namespace
}  // namespace wetbed::io
