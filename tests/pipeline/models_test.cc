#include "pipeline/models.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/csv.h"
#include "core/measurement_csv.h"
#include "core/text.h"
#include "model/sweep.h"
#include "pipeline/generate.h"
#include "tests/pipeline/tiny_model.h"
#include "tests/testing/testing.h"

namespace uwb::pipeline {
namespace {

TEST(Classify, KeepsEveryInputColumnIncludingUnknownOnes) {
  const std::string dir = testing::MakeTempDir();
  GenerateOptions g;
  g.scene = "office";
  g.duration_s = 4.0;
  g.trajectory = "train_los";
  g.out = dir + "/los.csv";
  Generate(g);
  g.trajectory = "train_nlos";
  g.out = dir + "/nlos.csv";
  Generate(g);
  TrainJobOptions t;
  t.data = {dir + "/los.csv", dir + "/nlos.csv"};
  t.features.names = {"rx", "fp", "rssd"};
  t.train.hidden = {4};
  t.train.epochs = 1;
  t.out = dir + "/m.uwbmodel";
  Train(t, nullptr);
  // A real log's layout: an extra column (Hanyang's stamp_ns) uwbsim does not know.
  testing::WriteFile(dir + "/real.csv",
                     "stamp_ns,range_m,rx_rssi_dbm,fp_rssi_dbm,note\n"
                     "1700000000000000001,3.2,-80.5,-85.0,a\n"
                     "1700000000000000002,7.9,-88.0,-99.5,b\n");
  ClassifyOptions c;
  c.model = dir + "/m.uwbmodel";
  c.data = dir + "/real.csv";
  c.out = dir + "/real_p.csv";
  const ClassifyReport r = Classify(c);
  EXPECT_EQ(r.rows, 2);
  EXPECT_FALSE(r.labelled);
  const std::string out = testing::ReadFile(dir + "/real_p.csv");
  EXPECT_EQ(out.rfind("stamp_ns,range_m,rx_rssi_dbm,fp_rssi_dbm,note,p_los\n1700000000000000001,3.2,-80.5,-85.0,a,", 0),
            0u)
      << out;
  const core::MeasurementLog back = core::ReadMeasurementCsv(dir + "/real_p.csv");
  ASSERT_EQ(back.p_los.size(), 2u);
  EXPECT_GT(back.p_los[0], back.p_los[1]) << "the strong, low-RSSD range is the likelier LOS";

  // Rows like the training data give no warning; a site 30 dB weaker than the office does, naming the
  // features outside the model's training ranges.
  std::vector<std::string> warnings;
  Messages m;
  m.warning = [&](const std::string& w) { warnings.push_back(w); };
  testing::WriteFile(dir + "/far.csv",
                     "range_m,rx_rssi_dbm,fp_rssi_dbm\n3.2,-112.0,-116.0\n7.9,-113.0,-118.5\n5.0,-80.0,-84.0\n");
  c.data = dir + "/far.csv";
  c.out = dir + "/far_p.csv";
  const ClassifyReport far = Classify(c, m);
  EXPECT_EQ(far.range.rows_outside, 2);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("classify: 66.7 % of the rows of " + c.data + " are outside the ranges"), std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[0].find("rx 66.7 % (trained on "), std::string::npos) << warnings[0];
  warnings.clear();
  c.data = dir + "/los.csv";
  c.out = dir + "/los_p.csv";
  EXPECT_LT(Classify(c, m).range.OutsideShare(), 0.05);
  EXPECT_TRUE(warnings.empty()) << warnings[0];
}

TEST(Features, TableIsTheErrorRowOfTheMatrixPlotDraws) {
  const std::string dir = testing::MakeTempDir();
  GenerateOptions g;
  g.scene = "lobby";
  g.duration_s = 6.0;
  g.out = dir + "/run.csv";
  Generate(g);
  FeaturesOptions f;
  f.data = g.out;
  f.out = dir + "/spearman.csv";
  const FeaturesReport r = Features(f);
  const model::SpearmanMatrix& m = r.matrix;
  ASSERT_EQ(m.names.back(), "error");
  const std::string csv = testing::ReadFile(dir + "/spearman.csv");
  // Each CSV row is the matrix's last column, to 6 decimals.
  for (size_t j = 0; j + 1 < m.size(); ++j) {
    std::string fixed;
    core::AppendFixed(&fixed, m.at(j, m.size() - 1), 6);
    EXPECT_NE(csv.find(m.names[j] + "," + fixed + ","), std::string::npos) << m.names[j] << "\n" << csv;
    EXPECT_DOUBLE_EQ(m.at(j, m.size() - 1), m.at(m.size() - 1, j));
  }
  EXPECT_TRUE(r.unavailable.empty());  // a generated run has every feature
}

}  // namespace
}  // namespace uwb::pipeline

namespace uwb::pipeline {
namespace {

// Train streams CSV rows into the feature matrix (no MeasurementLog kept): the model must be the one the
// whole-log path gives, also for a range_std_m column with an empty field (std recomputed on a second
// read of the file) and with --max-rows.
// The model records its data by content (issue 13, item 15): the same files spelt relative or absolute,
// or copied to another folder under another name, give the same model bytes.
TEST(Train, ModelBytesDoNotDependOnHowTheDataPathIsSpelt) {
  const std::string dir = testing::MakeTempDir();
  testing_util::GenerateOfficeTrainingRuns(dir, 2.0, 1);
  testing::WriteFile(dir + "/copy of nlos.csv", testing::ReadFile(dir + "/nlos.csv"));
  auto train = [&](const std::vector<std::string>& data, const std::string& out) {
    TrainJobOptions t;
    t.data = data;
    t.features.names = {"rx", "fp", "rssd"};
    t.train.hidden = {4};
    t.train.epochs = 1;
    t.out = out;
    Train(t, nullptr);
    return testing::ReadFile(out);
  };
  const std::string a = train({dir + "/los.csv", dir + "/nlos.csv"}, dir + "/a.uwbmodel");
  const std::string b = train({dir + "/./../" + dir.substr(dir.rfind('/') + 1) + "/los.csv", dir + "/copy of nlos.csv"},
                              dir + "/b.uwbmodel");
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.find(dir), std::string::npos) << "no path in the model file";
}

TEST(Train, StreamedCsvGivesTheWholeLogModel) {
  const std::string dir = testing::MakeTempDir();
  GenerateOptions g;
  g.scene = "office";
  g.duration_s = 20.0;
  g.trajectory = "test";  // both classes
  g.out = dir + "/gen.csv";
  Generate(g);
  // The same rows with one range_std_m emptied, late in the file.
  const std::string text = testing::ReadFile(g.out);
  std::vector<std::string> lines = core::SplitList(text, '\n');
  std::vector<std::string> fields = core::SplitList(lines[lines.size() - 20], ',');
  fields[6] = "";
  lines[lines.size() - 20] = core::JoinList(fields);
  testing::WriteFile(dir + "/gaps.csv", core::JoinList(lines, "\n"));
  for (const std::string& name : {std::string("gen.csv"), std::string("gaps.csv")}) {
    for (long max_rows : {0L, 500L}) {
      TrainJobOptions t;
      t.data = {dir + "/" + name};
      t.train.hidden = {4};
      t.train.epochs = 1;
      t.max_rows = max_rows;
      t.out = dir + "/streamed.uwbmodel";
      Train(t, nullptr);
      const model::LabelledData data = model::SubsampleRows(
          model::BuildLabelledData({core::ReadMeasurementCsv(t.data[0])}, t.features), max_rows, t.train.seed);
      const model::RowSplit split = model::SplitRows(data.x.rows, t.train.val_fraction, t.train.seed);
      model::TrainClassifier(data, split.train, split.val, t.features, t.train, nullptr, nullptr)
          .Save(dir + "/whole.uwbmodel");
      EXPECT_EQ(testing::ReadFile(dir + "/streamed.uwbmodel"), testing::ReadFile(dir + "/whole.uwbmodel"))
          << name << " max_rows " << max_rows;
    }
  }
}

}  // namespace
}  // namespace uwb::pipeline
