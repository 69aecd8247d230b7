// The progress bar's duration format (elapsed time and ETA of long campaigns).
#include <gtest/gtest.h>

#include <cmath>

#include "gpcddp/apps/progress_bar.hpp"

using gpcddp::apps::formatDuration;

TEST(ProgressBar, DurationsReadAsSecondsMinutesAndHours) {
  EXPECT_EQ(formatDuration(0.0), " 0.0s");
  EXPECT_EQ(formatDuration(12.34), "12.3s");
  EXPECT_EQ(formatDuration(59.9), "59.9s");
  EXPECT_EQ(formatDuration(245.0), "4m05s");
  EXPECT_EQ(formatDuration(3599.4), "59m59s");
  EXPECT_EQ(formatDuration(7380.0), "2h03m00s");
  EXPECT_EQ(formatDuration(-3.0), " 0.0s");
  EXPECT_EQ(formatDuration(std::nan("")), " 0.0s");
}
