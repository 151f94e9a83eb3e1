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

}  // namespace
}  // namespace uwb::core
