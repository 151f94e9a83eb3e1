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

TEST(GroupEpochsByTick, EveryTickIsAnEpochIncludingTicksWithNoRow) {
  // 5 ticks at 10 Hz from t0 = 1 s; ticks 1 and 4 heard nothing. Times carry a CSV's millisecond rounding
  // (1.2 s as 1.2004), and rows are out of order.
  const core::MeasurementLog log = Rows({{1.3, 0}, {1.0, 0}, {1.0, 1}, {1.2004, 2}, {1.3, 2}});
  const TickSchedule ticks{1.0, 10.0, 5};
  const std::vector<Epoch> epochs = GroupEpochsByTick(log.source, log.measurements, ticks);
  ASSERT_EQ(epochs.size(), 5u);
  EXPECT_EQ(epochs[0].rows, (std::vector<int>{1, 2}));
  EXPECT_DOUBLE_EQ(epochs[0].t_s, 1.0);
  EXPECT_TRUE(epochs[1].rows.empty());
  EXPECT_DOUBLE_EQ(epochs[1].t_s, 1.1);  // an empty tick keeps its tick time
  EXPECT_EQ(epochs[2].rows, (std::vector<int>{3}));
  EXPECT_DOUBLE_EQ(epochs[2].t_s, 1.2004);  // a tick with rows: their mean time, as GroupEpochs
  EXPECT_EQ(epochs[3].rows, (std::vector<int>{0, 4}));
  EXPECT_TRUE(epochs[4].rows.empty());
  EXPECT_DOUBLE_EQ(epochs[4].t_s, 1.4);
  // Where every tick has rows, the epochs are GroupEpochs' own.
  const core::MeasurementLog full = Rows({{0.0, 0}, {0.0, 1}, {0.02, 0}, {0.04, 1}});
  const std::vector<Epoch> by_tick = GroupEpochsByTick(full.source, full.measurements, TickSchedule{0.0, 50.0, 3});
  const std::vector<Epoch> by_time = GroupEpochs(full, 0.0);
  ASSERT_EQ(by_tick.size(), by_time.size());
  for (size_t k = 0; k < by_tick.size(); ++k) {
    EXPECT_EQ(by_tick[k].rows, by_time[k].rows) << k;
    EXPECT_EQ(by_tick[k].t_s, by_time[k].t_s) << k;
  }
}

TEST(GroupEpochsByTick, RefusesRowsOutsideTheScheduleDuplicatesAndBadSchedules) {
  const TickSchedule ticks{0.0, 10.0, 3};  // ticks at 0, 0.1, 0.2 s
  auto message = [&](const core::MeasurementLog& log, const TickSchedule& schedule) {
    try {
      GroupEpochsByTick(log.source, log.measurements, schedule);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // Within half a tick of the last tick is still that tick; beyond it is not in the run.
  EXPECT_EQ(GroupEpochsByTick("t.csv", Rows({{0.249, 0}}).measurements, ticks)[2].rows, (std::vector<int>{0}));
  EXPECT_NE(message(Rows({{0.0, 0}, {0.26, 1}}), ticks).find("data row 2: t_s=0.260000 is outside the run's tick schedule"),
            std::string::npos)
      << message(Rows({{0.0, 0}, {0.26, 1}}), ticks);
  EXPECT_NE(message(Rows({{-0.06, 0}}), ticks).find("outside the run's tick schedule"), std::string::npos);
  EXPECT_NE(message(Rows({{0.1, 3}, {0.1004, 3}}), ticks).find("anchor 3 appears twice in one tick"), std::string::npos);
  EXPECT_NE(message(Rows({{0.0, 0}}), TickSchedule{0.0, 0.0, 3}).find("tick schedule: rate_hz"), std::string::npos);
  EXPECT_NE(message(Rows({{0.0, 0}}), TickSchedule{0.0, 10.0, -1}).find("tick schedule: count"), std::string::npos);
  EXPECT_NE(message(Rows({{0.0, 0}}), TickSchedule{core::kNaN, 10.0, 3}).find("tick schedule: t0_s"), std::string::npos);
  core::MeasurementLog no_time = Rows({{0.0, 0}});
  no_time.measurements[0].t_s = core::kNaN;
  EXPECT_NE(message(no_time, ticks).find("data row 1: t_s: expected a finite time stamp"), std::string::npos);
}

}  // namespace
}  // namespace uwb::localization
