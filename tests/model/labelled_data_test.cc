// model::LabelledDataBuilder (what `train` streams rows into) against the whole-log path
// (ComputeFeatures + ExtractLabels): the same floats for a std column that is used, recomputed, or has
// gaps (and is recomputed on a replay), and the same refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/error.h"
#include "model/features.h"
#include "model/sweep.h"
#include "model/trainer.h"
#include "tests/model/model_test_util.h"

namespace uwb::model {
namespace {

// Streams `log` through a builder, replaying when EndLog asks.
LabelledData Stream(const std::vector<core::MeasurementLog>& logs, const FeatureSpec& spec, int* replays = nullptr) {
  LabelledDataBuilder builder(spec);
  for (const auto& log : logs) {
    builder.BeginLog(log.source, log.columns);
    for (size_t i = 0; i < log.measurements.size(); ++i) builder.Add(log.measurements[i], log.truth[i]);
    if (!builder.EndLog()) {
      if (replays != nullptr) ++*replays;
      for (const auto& m : log.measurements) builder.ReplayStd(m);
      EXPECT_TRUE(builder.EndLog());
    }
  }
  return builder.Finish();
}

void ExpectSameAsWholeLog(const std::vector<core::MeasurementLog>& logs, const FeatureSpec& spec,
                          const LabelledData& got) {
  std::vector<float> x, y;
  for (const auto& log : logs) {
    const FeatureMatrix f = ComputeFeatures(log, spec);
    x.insert(x.end(), f.data.begin(), f.data.end());
    const std::vector<float> l = ExtractLabels(log);
    y.insert(y.end(), l.begin(), l.end());
  }
  ASSERT_EQ(got.x.data.size(), x.size());
  EXPECT_EQ(std::memcmp(got.x.data.data(), x.data(), x.size() * sizeof(float)), 0);
  EXPECT_EQ(got.y, y);
  EXPECT_EQ(got.x.rows, static_cast<int>(y.size()));
}

core::MeasurementLog WithStdColumn(core::MeasurementLog log) {
  log.columns.range_std_m = true;
  for (size_t i = 0; i < log.measurements.size(); ++i) log.measurements[i].range_std_m = 0.001 * static_cast<double>(i % 17);
  return log;
}

TEST(LabelledDataBuilder, UsesTheStdColumnLikeComputeFeatures) {
  const std::vector<core::MeasurementLog> logs = {WithStdColumn(testing::SeparableLog(300, 1, "a.csv")),
                                                  WithStdColumn(testing::SeparableLog(200, 2, "b.csv"))};
  FeatureSpec spec;
  int replays = 0;
  const LabelledData got = Stream(logs, spec, &replays);
  EXPECT_EQ(replays, 0);
  ExpectSameAsWholeLog(logs, spec, got);
  EXPECT_EQ(got.sources, (std::vector<std::string>{"a.csv", "b.csv"}));
}

TEST(LabelledDataBuilder, RecomputesStdWithoutAColumnOrWhenAsked) {
  const std::vector<core::MeasurementLog> logs = {testing::SeparableLog(300, 3)};
  FeatureSpec spec;
  spec.names = {"std", "rx", "range"};
  ExpectSameAsWholeLog(logs, spec, Stream(logs, spec));
  const std::vector<core::MeasurementLog> with = {WithStdColumn(testing::SeparableLog(300, 3))};
  spec.recompute_std = true;
  const LabelledData got = Stream(with, spec);
  ExpectSameAsWholeLog(with, spec, got);
  ExpectSameAsWholeLog(logs, spec, got);  // the column is ignored
}

TEST(LabelledDataBuilder, AStdColumnWithGapsIsRecomputedWholeOnAReplay) {
  core::MeasurementLog log = WithStdColumn(testing::SeparableLog(300, 4));
  log.measurements[250].range_std_m = core::kNaN;  // late: rows before it were already added
  FeatureSpec spec;
  int replays = 0;
  const LabelledData got = Stream({log}, spec, &replays);
  EXPECT_EQ(replays, 1);
  ExpectSameAsWholeLog({log}, spec, got);
  // Without t_s/anchor_id the gap is an error naming the row.
  log.columns.anchor_id = false;
  try {
    Stream({log}, spec);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("data row 251: feature 'std' is NaN"), std::string::npos) << e.what();
  }
}

TEST(LabelledDataBuilder, RefusesWhatBuildLabelledDataRefuses) {
  FeatureSpec spec;
  core::MeasurementLog unlabelled = testing::SeparableLog(30, 5, "u.csv");
  unlabelled.columns.los = false;
  EXPECT_THROW(Stream({unlabelled}, spec), core::InputError);
  core::MeasurementLog unknown = testing::SeparableLog(30, 5, "k.csv");
  unknown.truth[4].los = -1;
  try {
    Stream({unknown}, spec);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("k.csv: data row 5: label is unknown"), std::string::npos) << e.what();
  }
  core::MeasurementLog backwards = testing::SeparableLog(30, 5, "t.csv");
  backwards.measurements[9].t_s = -1.0;
  try {
    Stream({backwards}, spec);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv: row 10: t_s goes backwards"), std::string::npos) << e.what();
  }
  core::MeasurementLog los_only = testing::SeparableLog(30, 5, "l.csv");
  for (auto& g : los_only.truth) g.los = 1;
  try {
    Stream({los_only}, spec);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no NLOS (los = 0) rows"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uwb::model

namespace uwb::model {
namespace {

TEST(LabelledDataBuilder, KeepOnlyGivesWhatSubsampleRowsGives) {
  const std::vector<core::MeasurementLog> logs = {WithStdColumn(testing::SeparableLog(400, 6, "a.csv")),
                                                  testing::SeparableLog(300, 7, "b.csv")};
  core::MeasurementLog gaps = WithStdColumn(testing::SeparableLog(300, 8, "c.csv"));
  gaps.measurements[100].range_std_m = core::kNaN;
  std::vector<core::MeasurementLog> all = logs;
  all.push_back(gaps);
  FeatureSpec spec;
  const LabelledData full = BuildLabelledData(all, spec);
  for (long max_rows : {1L, 50L, 999L}) {
    const std::vector<int> keep = SubsampleIndices(full.x.rows, max_rows, 11);
    ASSERT_EQ(keep.size(), static_cast<size_t>(max_rows));
    const LabelledData expected = SubsampleRows(full, max_rows, 11);
    EXPECT_EQ(SelectRows(full, keep).x.data, expected.x.data);
    LabelledDataBuilder builder(spec);
    builder.KeepOnly(keep);
    for (const auto& log : all) {
      builder.BeginLog(log.source, log.columns);
      for (size_t i = 0; i < log.measurements.size(); ++i) builder.Add(log.measurements[i], log.truth[i]);
      if (!builder.EndLog()) {
        for (const auto& m : log.measurements) builder.ReplayStd(m);
        builder.EndLog();
      }
    }
    const LabelledData got = builder.Finish();
    EXPECT_EQ(got.x.rows, expected.x.rows);
    EXPECT_EQ(got.x.data, expected.x.data) << max_rows;
    EXPECT_EQ(got.y, expected.y) << max_rows;
    EXPECT_EQ(got.sources, expected.sources);
  }
  EXPECT_EQ(SubsampleIndices(5, 10, 1), (std::vector<int>{0, 1, 2, 3, 4}));
}

}  // namespace
}  // namespace uwb::model
