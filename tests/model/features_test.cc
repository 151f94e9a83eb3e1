#include "model/features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/error.h"
#include "model/standardizer.h"
#include "tests/model/model_test_util.h"

namespace uwb::model {
namespace {

core::MeasurementLog ThreeRowLog() {
  core::MeasurementLog log;
  log.source = "three.csv";
  log.columns.t_s = log.columns.anchor_id = log.columns.range_m = true;
  log.columns.rx_rssi_dbm = log.columns.fp_rssi_dbm = true;
  const double ranges[] = {1.0, 2.0, 3.0};
  for (int i = 0; i < 3; ++i) {
    core::Measurement m;
    m.t_s = 0.1 * i;
    m.anchor_id = 7;
    m.range_m = ranges[i];
    m.rx_rssi_dbm = -80.0 - i;
    m.fp_rssi_dbm = -85.0 - 2 * i;
    log.measurements.push_back(m);
    log.truth.emplace_back();
  }
  return log;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(FeatureList, ParsesNamesInGivenOrder) {
  EXPECT_EQ(ParseFeatureList("std,rx,rssd", "--features"), (std::vector<std::string>{"std", "rx", "rssd"}));
  EXPECT_EQ(ParseFeatureList("all", "--features"), (std::vector<std::string>{"rx", "fp", "rssd", "std"}));
  EXPECT_EQ(JoinNames({"rx", "fp"}), "rx,fp");
}

TEST(FeatureList, RejectsUnknownAndRepeatedNames) {
  EXPECT_NE(ErrorOf([] { ParseFeatureList("rx,snr", "--features"); }).find("unknown feature 'snr'"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseFeatureList("rx,rx", "--features"); }).find("listed twice"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseFeatureList("", "--features"); }).find("--features"), std::string::npos);
}

TEST(Features, RssdIsRxMinusFpAndColumnsFollowTheSpec) {
  FeatureSpec spec;
  spec.names = {"rssd", "rx", "fp", "range"};
  const FeatureMatrix x = ComputeFeatures(ThreeRowLog(), spec);
  ASSERT_EQ(x.rows, 3);
  ASSERT_EQ(x.cols, 4);
  for (int i = 0; i < 3; ++i) {
    EXPECT_FLOAT_EQ(x.at(i, 0), 5.0f + i);          // (-80 - i) - (-85 - 2i)
    EXPECT_FLOAT_EQ(x.at(i, 1), -80.0f - i);
    EXPECT_FLOAT_EQ(x.at(i, 2), -85.0f - 2 * i);
    EXPECT_FLOAT_EQ(x.at(i, 3), 1.0f + i);
  }
}

TEST(Features, StdIsRecomputedOverTheConfiguredWindowWhenTheColumnIsMissing) {
  FeatureSpec spec;
  spec.names = {"std"};
  const FeatureMatrix half = ComputeFeatures(ThreeRowLog(), spec);  // 0.5 s: all three ranges
  EXPECT_FLOAT_EQ(half.at(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(half.at(1, 0), 0.5f);
  EXPECT_NEAR(half.at(2, 0), std::sqrt(2.0 / 3.0), 1e-6);
  spec.std_window_s = 0.15;  // only {2, 3} at t = 0.2
  const FeatureMatrix short_window = ComputeFeatures(ThreeRowLog(), spec);
  EXPECT_NEAR(short_window.at(2, 0), 0.5, 1e-6);
}

TEST(Features, StdColumnIsUsedUnlessRecomputeIsAsked) {
  core::MeasurementLog log = ThreeRowLog();
  log.columns.range_std_m = true;
  for (auto& m : log.measurements) m.range_std_m = 0.25;
  FeatureSpec spec;
  spec.names = {"std"};
  EXPECT_FLOAT_EQ(ComputeFeatures(log, spec).at(2, 0), 0.25f);
  spec.recompute_std = true;
  EXPECT_NEAR(ComputeFeatures(log, spec).at(2, 0), std::sqrt(2.0 / 3.0), 1e-6);
}

TEST(Features, StdIsRefusedWithoutTimeAndAnchorColumns) {
  core::MeasurementLog log = ThreeRowLog();  // eWINE has neither t_s nor anchor_id
  log.columns.t_s = false;
  log.columns.anchor_id = false;
  FeatureSpec spec;
  spec.names = {"rx", "std"};
  const std::string e = ErrorOf([&] { CheckFeaturesAvailable(log, spec); });
  EXPECT_NE(e.find("three.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("'range_std_m'"), std::string::npos) << e;
  EXPECT_NE(e.find("'t_s' and 'anchor_id'"), std::string::npos) << e;
}

TEST(Features, MissingFpColumnIsNamed) {
  core::MeasurementLog log = ThreeRowLog();
  log.columns.fp_rssi_dbm = false;
  FeatureSpec spec;
  spec.names = {"rx", "rssd"};
  const std::string e = ErrorOf([&] { ComputeFeatures(log, spec); });
  EXPECT_NE(e.find("feature 'rssd' needs column 'fp_rssi_dbm'"), std::string::npos) << e;
}

TEST(Features, NanFeatureIsRefusedNamingTheRow) {
  core::MeasurementLog log = ThreeRowLog();
  log.columns.range_std_m = true;
  log.columns.t_s = false;  // cannot recompute, so the gap must be reported
  for (auto& m : log.measurements) m.range_std_m = 0.1;
  log.measurements[1].range_std_m = core::kNaN;  // an empty range_std_m field
  FeatureSpec spec;
  spec.names = {"std"};
  const std::string e = ErrorOf([&] { ComputeFeatures(log, spec); });
  EXPECT_NE(e.find("data row 2: feature 'std' is NaN"), std::string::npos) << e;
  log.measurements[1].range_std_m = 0.1;
  log.measurements[2].rx_rssi_dbm = INFINITY;
  spec.names = {"rx"};
  EXPECT_NE(ErrorOf([&] { ComputeFeatures(log, spec); }).find("data row 3: feature 'rx' is not finite"), std::string::npos);
}

TEST(Features, EmptyStdFieldsAreRecomputedWhenTimeAndAnchorArePresent) {
  core::MeasurementLog log = ThreeRowLog();
  log.columns.range_std_m = true;
  for (auto& m : log.measurements) m.range_std_m = 0.25;
  log.measurements[0].range_std_m = core::kNaN;
  FeatureSpec spec;
  spec.names = {"std"};
  const FeatureMatrix x = ComputeFeatures(log, spec);
  EXPECT_FLOAT_EQ(x.at(1, 0), 0.5f);  // recomputed for every row, not only the gap
  EXPECT_NEAR(x.at(2, 0), std::sqrt(2.0 / 3.0), 1e-6);
}

TEST(Features, LabelsAndRangingErrors) {
  core::MeasurementLog log = ThreeRowLog();
  EXPECT_NE(ErrorOf([&] { ExtractLabels(log); }).find("labels"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { RangingErrors(log); }).find("true_range_m"), std::string::npos);
  log.columns.los = true;
  log.columns.true_range_m = true;
  for (auto& g : log.truth) g.true_range_m = core::kNaN;  // the column is there but every field is empty
  EXPECT_NE(ErrorOf([&] { RangingErrors(log); }).find("empty in every row"), std::string::npos);
  for (size_t i = 0; i < 3; ++i) {
    log.truth[i].los = static_cast<int>(i % 2);
    log.truth[i].true_range_m = 0.5;
  }
  EXPECT_EQ(ExtractLabels(log), (std::vector<float>{0, 1, 0}));
  EXPECT_EQ(RangingErrors(log), (std::vector<double>{0.5, 1.5, 2.5}));
  log.truth[2].los = -1;
  EXPECT_NE(ErrorOf([&] { ExtractLabels(log); }).find("data row 3: label is unknown"), std::string::npos);
}

TEST(FeatureErrorSpearman, FeaturesThenTheErrorInOneMatrix) {
  core::MeasurementLog log = ThreeRowLog();
  log.columns.true_range_m = true;
  for (size_t i = 0; i < 3; ++i) log.truth[i].true_range_m = 0.5 * static_cast<double>(i);  // errors 1, 1.5, 2
  FeatureSpec spec;
  spec.names = {"fp", "range"};
  const SpearmanMatrix m = FeatureErrorSpearman(log, spec);
  ASSERT_EQ(m.names, (std::vector<std::string>{"fp", "range", "error"}));
  EXPECT_NEAR(m.at(0, 2), -1.0, 1e-12);  // FpRssi falls as the error grows
  EXPECT_NEAR(m.at(1, 2), 1.0, 1e-12);
  EXPECT_NEAR(m.at(0, 1), -1.0, 1e-12);
  EXPECT_EQ(m.pairs(0, 2), 3);
  log.columns.true_range_m = false;
  EXPECT_NE(ErrorOf([&] { FeatureErrorSpearman(log, spec); }).find("true_range_m"), std::string::npos);
}

TEST(AvailableFeatures, LeavesOutWhatTheLogCannotProvide) {
  core::MeasurementLog log = ThreeRowLog();
  log.columns.fp_rssi_dbm = false;
  EXPECT_EQ(AvailableFeatures(log, AllFeatureNames()), (std::vector<std::string>{"rx", "std", "range"}));
}

core::MeasurementLog LawLog(double fp_ref, double fp_slope, double rx_ref, double rx_slope) {
  core::MeasurementLog log;
  log.source = "law.csv";
  log.columns.t_s = log.columns.anchor_id = log.columns.range_m = true;
  log.columns.rx_rssi_dbm = log.columns.fp_rssi_dbm = log.columns.los = true;
  for (int i = 0; i < 40; ++i) {
    core::Measurement m;
    m.t_s = 0.1 * i;
    m.anchor_id = 1;
    m.range_m = 1.0 + 0.5 * i;
    const double x = 10.0 * std::log10(m.range_m);
    m.fp_rssi_dbm = fp_ref - fp_slope * x;
    m.rx_rssi_dbm = rx_ref - rx_slope * x;
    core::GroundTruth g;
    g.los = i % 4 == 0 ? 0 : 1;
    if (g.los == 0) m.fp_rssi_dbm -= 15.0;  // NLOS rows are off the law and must not bend it
    log.measurements.push_back(m);
    log.truth.push_back(g);
  }
  return log;
}

TEST(RangeCompensatedFeatures, LawIsFittedOnLosRowsAndFpRelIsTheDistanceToIt) {
  const core::MeasurementLog log = LawLog(-80.0, 1.1, -78.0, 0.7);
  FeatureSpec spec;
  spec.names = {"fp_rel", "rx_rel", "range"};
  EXPECT_NE(ErrorOf([&] { ComputeFeatures(log, spec); }).find("fitted"), std::string::npos)
      << "a _rel feature without a law is refused";
  FitPowerLaws({log}, &spec);
  EXPECT_NEAR(spec.fp_law.ref_dbm, -80.0, 1e-9);
  EXPECT_NEAR(spec.fp_law.slope, 1.1, 1e-9);
  EXPECT_NEAR(spec.rx_law.slope, 0.7, 1e-9);
  const FeatureMatrix x = ComputeFeatures(log, spec);
  EXPECT_NEAR(x.at(1, 0), 0.0, 1e-4);    // a LOS row sits on its law
  EXPECT_NEAR(x.at(0, 0), -15.0, 1e-4);  // the NLOS row: 15 dB below the LOS expectation at its range
  EXPECT_NEAR(x.at(0, 1), 0.0, 1e-4);
}

// A module's reported power bends to its ceiling at short range (the DW1000 estimator's compression): LOS
// rows from 0.3 m to 20 m on such a law, with a deterministic +-1 dB wobble.
TEST(RangeCompensatedFeatures, LawBendsToTheCeilingTheLosRowsShow) {
  PowerLaw truth;
  truth.ref_dbm = -79.0;
  truth.slope = 1.1;
  truth.ceiling_dbm = -81.0;
  truth.knee_db = 2.5;
  core::MeasurementLog log;
  log.source = "bent.csv";
  log.columns.range_m = log.columns.rx_rssi_dbm = log.columns.fp_rssi_dbm = log.columns.los = true;
  for (int i = 0; i < 2000; ++i) {
    core::Measurement m;
    m.range_m = 0.3 * std::pow(20.0 / 0.3, i / 1999.0);
    const double wobble = (i % 3 - 1) * 1.0;
    m.fp_rssi_dbm = truth.At(m.range_m) + wobble;
    m.rx_rssi_dbm = -78.0 - 0.7 * 10.0 * std::log10(m.range_m) + wobble;  // a straight rx law
    log.measurements.push_back(m);
    log.truth.push_back(core::GroundTruth{});
    log.truth.back().los = 1;
  }
  FeatureSpec spec;
  spec.names = {"fp_rel", "rx_rel"};
  FitPowerLaws({log}, &spec);
  ASSERT_TRUE(spec.fp_law.Saturates());
  EXPECT_NEAR(spec.fp_law.ceiling_dbm, -81.0, 0.3);
  EXPECT_NEAR(spec.fp_law.knee_db, 2.5, 0.5);
  EXPECT_NEAR(spec.fp_law.slope, 1.1, 0.05);
  for (double d : {0.3, 1.0, 3.0, 15.0}) EXPECT_NEAR(spec.fp_law.At(d), truth.At(d), 0.15) << d << " m";
  // The line alone would put a 0.3 m LOS row far below its expectation, as if it were NLOS.
  PowerLaw line = spec.fp_law;
  line.ceiling_dbm = std::numeric_limits<double>::infinity();
  EXPECT_LT(truth.At(0.3) - line.At(0.3), -3.0);
  // The straight rx law gains nothing from a ceiling: it stays a line, or one that bends above the rows.
  EXPECT_NEAR(spec.rx_law.At(0.3), -78.0 - 7.0 * std::log10(0.3), 0.15);
  EXPECT_NEAR(spec.rx_law.slope, 0.7, 0.02);
}

TEST(RangeCompensatedFeatures, TooFewLosRowsAreRefused) {
  core::MeasurementLog log = LawLog(-80.0, 1.1, -78.0, 0.7);
  for (auto& g : log.truth) g.los = 0;
  FeatureSpec spec;
  spec.names = {"fp_rel"};
  EXPECT_NE(ErrorOf([&] { FitPowerLaws({log}, &spec); }).find("at least 10 labelled LOS rows"), std::string::npos);
}

TEST(Standardizer, FitsMeanAndPopulationStdAndMapsToZeroMeanUnitVariance) {
  FeatureMatrix x;
  x.rows = 4;
  x.cols = 2;
  x.data = {1, 5, 2, 5, 3, 5, 4, 5};  // column 1 is constant
  const Standardizer s = Standardizer::Fit(x);
  EXPECT_FLOAT_EQ(s.mean[0], 2.5f);
  EXPECT_FLOAT_EQ(s.stddev[0], std::sqrt(1.25f));
  EXPECT_FLOAT_EQ(s.mean[1], 5.0f);
  EXPECT_FLOAT_EQ(s.stddev[1], 1.0f);  // constant feature: divide by 1, not 0
  std::string why;
  EXPECT_TRUE(s.IsValid(&why)) << why;
  s.Apply(&x);
  double sum = 0, sq = 0;
  for (int i = 0; i < 4; ++i) {
    sum += x.at(i, 0);
    sq += x.at(i, 0) * x.at(i, 0);
    EXPECT_FLOAT_EQ(x.at(i, 1), 0.0f);
  }
  EXPECT_NEAR(sum / 4, 0.0, 1e-6);
  EXPECT_NEAR(sq / 4, 1.0, 1e-6);
}

TEST(Standardizer, FitOnSubsetUsesOnlyThoseRows) {
  FeatureMatrix x;
  x.rows = 3;
  x.cols = 1;
  x.data = {0, 10, 1000};
  const Standardizer s = Standardizer::Fit(x, {0, 1});
  EXPECT_FLOAT_EQ(s.mean[0], 5.0f);
  EXPECT_FLOAT_EQ(s.stddev[0], 5.0f);
  Standardizer bad = s;
  bad.stddev[0] = 0.0f;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("std[0]"), std::string::npos);
}

}  // namespace
}  // namespace uwb::model
