// The classifier pipeline from CSV files: bad training inputs, prediction order, and a check on eWINE.
#include "model/classifier.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/measurement_csv.h"
#include "model/metrics.h"
#include "model/trainer.h"
#include "tests/model/model_test_util.h"
#include "tests/testing/testing.h"

namespace uwb::model {
namespace {

struct BadCsv {
  const char* name;
  const char* contents;
  const char* features;
  const char* error;  // substring of the InputError
};

TEST(ClassifierTraining, BadCsvFilesGiveErrorsNamingFileAndLineOrColumn) {
  const std::string dir = uwb::testing::MakeTempDir();
  const char* header = "t_s,anchor_id,range_m,rx_rssi_dbm,fp_rssi_dbm,los\n";
  const std::vector<BadCsv> table = {
      {"empty", "", "rx,fp", "file is empty"},
      {"header only", header, "rx,fp", "no data rows"},
      {"missing fp column", "t_s,anchor_id,range_m,rx_rssi_dbm,los\n0,1,2,-80,1\n0.1,1,2,-90,0\n", "rx,fp",
       "feature 'fp' needs column 'fp_rssi_dbm'"},
      {"missing label column", "range_m,rx_rssi_dbm,fp_rssi_dbm\n2,-80,-85\n", "rx,fp", "training needs labels"},
      {"NaN in a feature", "t_s,anchor_id,range_m,rx_rssi_dbm,fp_rssi_dbm,los\n0,1,2,-80,-85,1\n0.1,1,2,nan,-85,0\n",
       "rx,fp", ":3: column 'rx_rssi_dbm': expected a finite number, got 'nan'"},
      {"inf in a feature", "t_s,anchor_id,range_m,rx_rssi_dbm,fp_rssi_dbm,los\n0,1,2,-80,-inf,1\n", "rx,fp",
       ":2: column 'fp_rssi_dbm': expected a finite number"},
      {"empty std field", "range_m,rx_rssi_dbm,fp_rssi_dbm,range_std_m,los\n2,-80,-85,0.1,1\n2,-80,-85,,0\n",
       "rx,std", "data row 2: feature 'std' is NaN"},
      {"one class only", "t_s,anchor_id,range_m,rx_rssi_dbm,fp_rssi_dbm,los\n0,1,2,-80,-85,1\n0.1,1,2,-81,-86,1\n",
       "rx,fp", "no NLOS (los = 0) rows"},
      {"std without t_s (eWINE)", "nlos,range_m,rx_rssi_dbm,fp_rssi_dbm\n0,2,-80,-85\n1,3,-90,-99\n", "rx,std",
       "feature 'std' needs column 'range_std_m', or columns 't_s' and 'anchor_id'"},
      {"bad label", "range_m,rx_rssi_dbm,fp_rssi_dbm,los\n2,-80,-85,2\n", "rx,fp", "column 'los': expected 0 or 1"},
  };
  int i = 0;
  for (const BadCsv& row : table) {
    const std::string path = dir + "/bad" + std::to_string(i++) + ".csv";
    uwb::testing::WriteFile(path, row.contents);
    try {
      FeatureSpec spec;
      spec.names = ParseFeatureList(row.features, "--features");
      BuildLabelledData({core::ReadMeasurementCsv(path)}, spec);
      ADD_FAILURE() << row.name << ": accepted";
    } catch (const core::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(row.error), std::string::npos) << row.name << ": " << what;
      EXPECT_NE(what.find(path), std::string::npos) << row.name << ": " << what;
    }
  }
}

TEST(ClassifierTraining, SeveralFilesAreConcatenatedAndOneClassPerFileIsFine) {
  // The paper records LOS and NLOS separately: each file alone has one class.
  core::MeasurementLog all = testing::SeparableLog(400, 2);
  core::MeasurementLog los = all, nlos = all;
  los.source = "los.csv";
  nlos.source = "nlos.csv";
  los.measurements.clear();
  los.truth.clear();
  nlos.measurements.clear();
  nlos.truth.clear();
  for (size_t i = 0; i < all.measurements.size(); ++i) {
    auto& target = all.truth[i].los == 1 ? los : nlos;
    target.measurements.push_back(all.measurements[i]);
    target.truth.push_back(all.truth[i]);
  }
  FeatureSpec spec;
  spec.names = {"rssd", "std"};
  const LabelledData data = BuildLabelledData({los, nlos}, spec);
  EXPECT_EQ(data.x.rows, 400);
  EXPECT_EQ(data.sources, (std::vector<std::string>{"los.csv", "nlos.csv"}));
  EXPECT_EQ(data.y.front(), 1.0f);
  EXPECT_EQ(data.y.back(), 0.0f);
  EXPECT_THROW(BuildLabelledData({los}, spec), core::InputError);
}

TEST(Classifier, PredictLosFollowsLogOrderAndSeparatesClasses) {
  FeatureSpec spec;
  spec.names = {"rx", "fp", "rssd", "std"};
  const LabelledData data = BuildLabelledData({testing::SeparableLog(3000, 3)}, spec);
  const RowSplit split = SplitRows(data.x.rows, 0.2, 1);
  TrainOptions options;
  options.hidden = {32, 32};
  options.epochs = 5;
  const Classifier model = TrainClassifier(data, split.train, split.val, spec, options, nullptr, nullptr);
  EXPECT_EQ(model.feature_names(), spec.names);
  const core::MeasurementLog test = testing::SeparableLog(500, 4);
  const std::vector<double> p = model.PredictLos(test);
  ASSERT_EQ(p.size(), test.measurements.size());
  std::vector<float> y;
  for (const auto& g : test.truth) y.push_back(static_cast<float>(g.los));
  EXPECT_GT(EvaluateBinary(p, y).accuracy, 0.97);
  // A one-row log (the first row: its causal std is 0 either way) gets the same P(LOS) as in the whole log.
  core::MeasurementLog one = test;
  one.measurements.resize(1);
  one.truth.resize(1);
  EXPECT_NEAR(model.PredictLos(one)[0], p[0], 1e-6);
}

TEST(Classifier, EwineMlpReachesPublishedAccuracy) {
  UWB_REQUIRE_SHARED_DATA(path, "ewine_features.csv", "the MLP's published eWINE accuracy");
  const core::MeasurementLog log = core::ReadMeasurementCsv(path);
  FeatureSpec spec;
  spec.names = {"rx", "fp", "rssd"};
  const LabelledData data = BuildLabelledData({log}, spec);
  EXPECT_EQ(data.x.rows, 37573);
  const RowSplit split = SplitRows(data.x.rows, 0.2, 1);
  TrainOptions options;
  options.hidden = {64, 64};
  options.epochs = 4;
  options.batch = 128;
  const Classifier model = TrainClassifier(data, split.train, split.val, spec, options, nullptr, nullptr);
  // ../shared/data/README.md: an MLP on (fp, rx, rssd) scores about 0.85; "rssd > 6 dB" scores 0.686.
  EXPECT_GT(model.provenance().val_accuracy, 0.80);
}

}  // namespace
}  // namespace uwb::model
