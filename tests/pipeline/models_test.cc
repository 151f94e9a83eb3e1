#include "pipeline/models.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/csv.h"
#include "core/measurement_csv.h"
#include "pipeline/generate.h"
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
