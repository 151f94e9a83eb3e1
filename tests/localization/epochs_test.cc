#include "localization/epochs.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "log_builder.h"

namespace uwb::localization {
namespace {

std::vector<Epoch> GroupEpochs(const core::MeasurementLog& log, double window_s) {
  return localization::GroupEpochs(log.source, log.measurements, window_s);
}

core::MeasurementLog Rows(const std::vector<std::pair<double, int>>& t_and_id) {
  core::MeasurementLog log = testing::EmptyLog();
  for (const auto& [t, id] : t_and_id) {
    core::Measurement m;
    m.t_s = t;
    m.anchor_id = id;
    m.range_m = 1.0;
    m.p_WA = Eigen::Vector3d::Zero();
    log.measurements.push_back(m);
    log.truth.emplace_back();
  }
  return log;
}

TEST(GroupEpochs, IdenticalTimeStampsFormOneEpoch) {
  // Out of order on purpose: grouping sorts by time, stably.
  const core::MeasurementLog log = Rows({{0.2, 0}, {0.1, 0}, {0.1, 1}, {0.2, 1}, {0.1, 2}});
  const std::vector<Epoch> epochs = GroupEpochs(log, 0.0);
  ASSERT_EQ(epochs.size(), 2u);
  EXPECT_DOUBLE_EQ(epochs[0].t_s, 0.1);
  EXPECT_EQ(epochs[0].rows, (std::vector<int>{1, 2, 4}));
  EXPECT_DOUBLE_EQ(epochs[1].t_s, 0.2);
  EXPECT_EQ(epochs[1].rows, (std::vector<int>{0, 3}));
}

TEST(GroupEpochs, WindowGroupsRangesWithinWindowOfTheEpochsFirstRow) {
  const core::MeasurementLog log =
      Rows({{0.000, 9}, {0.001, 5}, {0.002, 3}, {0.100, 9}, {0.101, 5}, {0.150, 3}, {0.160, 9}, {0.300, 5}});
  const std::vector<Epoch> epochs = GroupEpochs(log, 0.1);
  ASSERT_EQ(epochs.size(), 4u);
  EXPECT_EQ(epochs[0].rows, (std::vector<int>{0, 1, 2}));
  EXPECT_NEAR(epochs[0].t_s, 0.001, 1e-12);  // mean of the rows' times
  // 0.150 is within 0.1 s of 0.100, 0.160 too, but anchor 9 is already in: it opens the next epoch.
  EXPECT_EQ(epochs[1].rows, (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(epochs[2].rows, (std::vector<int>{6}));
  EXPECT_EQ(epochs[3].rows, (std::vector<int>{7}));  // 0.300 >= 0.160 + 0.1
}

TEST(GroupEpochs, WindowBoundaryIsExclusive) {
  const std::vector<Epoch> epochs = GroupEpochs(Rows({{0.0, 1}, {0.5, 2}, {0.49, 3}}), 0.5);
  ASSERT_EQ(epochs.size(), 2u);
  EXPECT_EQ(epochs[0].rows, (std::vector<int>{0, 2}));
  EXPECT_EQ(epochs[1].rows, (std::vector<int>{1}));
}

TEST(GroupEpochs, DuplicateAnchorInOneTickIsAnError) {
  try {
    GroupEpochs(Rows({{1.5, 0}, {1.5, 3}, {1.5, 3}}), 0.0);
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("anchor 3 appears twice in one epoch"), std::string::npos) << e.what();
  }
}

TEST(GroupEpochs, RefusesLogsWithoutTimeAndBadWindows) {
  core::MeasurementLog log = Rows({{0.0, 1}});
  EXPECT_THROW(GroupEpochs(log, -0.1), core::InputError);
  log.measurements[0].t_s = core::kNaN;
  EXPECT_THROW(GroupEpochs(log, 0.0), core::InputError);
}

}  // namespace
}  // namespace uwb::localization
