#include "core/range_std.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace uwb::core {
namespace {

TEST(RangeStdTracker, SingleSampleIsZero) {
  RangeStdTracker t(0.5);
  EXPECT_DOUBLE_EQ(t.Update(1, 0.0, 3.0), 0.0);
}

TEST(RangeStdTracker, PopulationStdOverWindow) {
  RangeStdTracker t(0.5);
  t.Update(1, 0.0, 1.0);
  EXPECT_NEAR(t.Update(1, 0.1, 3.0), 1.0, 1e-12);  // {1,3}: mean 2, std 1
}

TEST(RangeStdTracker, OldSamplesLeaveTheWindow) {
  RangeStdTracker t(0.5);
  t.Update(1, 0.0, 100.0);
  t.Update(1, 0.3, 2.0);
  // At t = 0.5 the sample at 0.0 is exactly one window old and must be gone.
  EXPECT_NEAR(t.Update(1, 0.5, 4.0), 1.0, 1e-12);
}

TEST(RangeStdTracker, AnchorsAreIndependent) {
  RangeStdTracker t(0.5);
  t.Update(1, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(t.Update(2, 0.02, 50.0), 0.0);
  EXPECT_NEAR(t.Update(1, 0.04, 3.0), 1.0, 1e-12);
}

TEST(FillRangeStd, RejectsTimeGoingBackwards) {
  std::vector<Measurement> rows(2);
  rows[0].t_s = 1.0;
  rows[0].anchor_id = 3;
  rows[0].range_m = 1.0;
  rows[1] = rows[0];
  rows[1].t_s = 0.5;
  EXPECT_THROW(FillRangeStd(&rows, 0.5, "x.csv"), InputError);
}

TEST(FillRangeStd, RequiresTimeAndAnchor) {
  std::vector<Measurement> rows(1);
  rows[0].range_m = 1.0;
  try {
    FillRangeStd(&rows, 0.5, "x.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t_s and anchor_id"), std::string::npos) << e.what();
  }
}

TEST(DetrendedRangeStd, RemovesTheTrendOfAMovingTagAndKeepsTheJitter) {
  // 1 m/s away from the anchor at 50 Hz, plus +-1 cm alternating jitter: the plain STD over 0.5 s is
  // dominated by the 0.5 m the range moves; the detrended one is the jitter's 1 cm.
  std::vector<Measurement> rows(100);
  for (int i = 0; i < 100; ++i) {
    rows[i].t_s = 0.02 * i;
    rows[i].anchor_id = 1;
    rows[i].range_m = 3.0 + 1.0 * rows[i].t_s + (i % 2 == 0 ? 0.01 : -0.01);
  }
  const std::vector<double> detrended = DetrendedRangeStd(rows, 0.5, "m.csv");
  FillRangeStd(&rows, 0.5, "m.csv");
  EXPECT_GT(rows.back().range_std_m, 0.1);            // plain STD: mostly the motion
  EXPECT_NEAR(detrended.back(), 0.01, 0.002);         // detrended: the jitter
  EXPECT_DOUBLE_EQ(detrended[0], 0.0);                // one or two samples: a line fits them
  EXPECT_DOUBLE_EQ(detrended[1], 0.0);
}

TEST(DetrendedRangeStd, KeepsAnchorsApartAndChecksTimeOrder) {
  std::vector<Measurement> rows(6);
  for (int i = 0; i < 6; ++i) {
    rows[i].t_s = 0.1 * (i / 2);
    rows[i].anchor_id = i % 2;
    rows[i].range_m = i % 2 == 0 ? 2.0 + 0.1 * i : 5.0;  // anchor 0 on a line, anchor 1 constant
  }
  const std::vector<double> d = DetrendedRangeStd(rows, 1.0, "m.csv");
  EXPECT_NEAR(d[4], 0.0, 1e-12);
  EXPECT_NEAR(d[5], 0.0, 1e-12);
  rows[4].t_s = 0.0;
  EXPECT_THROW(DetrendedRangeStd(rows, 1.0, "m.csv"), InputError);
}

}  // namespace
}  // namespace uwb::core
