// `uwbsim features / train / classify` end to end (skipped when the uwbsim binary is not built).
#include <gtest/gtest.h>

#include <sys/stat.h>

#include "core/measurement_csv.h"
#include "tests/model/model_test_util.h"
#include "tests/testing/testing.h"

namespace uwb::model {
namespace {

// UwbsimCliTest plus a labelled training log train.csv in dir_.
class ModelCli : public uwb::testing::UwbsimCliTest {
 protected:
  void SetUp() override {
    UwbsimCliTest::SetUp();
    if (IsSkipped()) return;
    // A labelled log in uwbsim's own schema, with true ranges.
    core::MeasurementLog log = testing::SeparableLog(900, 7);
    core::MeasurementCsvWriter writer(dir_ + "/train.csv");
    for (size_t i = 0; i < log.measurements.size(); ++i) {
      core::GroundTruth g = log.truth[i];
      g.true_range_m = log.measurements[i].range_m - (g.los ? 0.02 : 0.5);
      writer.Write(log.measurements[i], g);
    }
    writer.Commit();
  }
};

TEST_F(ModelCli, TrainTwiceGivesTheSameBytesAndClassifyAddsPLos) {
  std::string out;
  const std::string train = "train --data " + dir_ + "/train.csv --features rx,fp,rssd,std --hidden 2x16 --epochs 3 --out ";
  ASSERT_EQ(Run(train + dir_ + "/a.uwbmodel", &out), 0) << out;
  EXPECT_NE(out.find("epoch  3/3  loss"), std::string::npos) << out;
  EXPECT_NE(out.find("samples/s"), std::string::npos) << out;
  ASSERT_EQ(Run(train + dir_ + "/b.uwbmodel", &out), 0) << out;
  EXPECT_EQ(uwb::testing::ReadFile(dir_ + "/a.uwbmodel"), uwb::testing::ReadFile(dir_ + "/b.uwbmodel"));
  ASSERT_EQ(Run("classify --model " + dir_ + "/a.uwbmodel --data " + dir_ + "/train.csv --out " + dir_ + "/p.csv", &out), 0)
      << out;
  EXPECT_NE(out.find("accuracy"), std::string::npos) << out;
  EXPECT_NE(out.find("ROC AUC"), std::string::npos) << out;
  const std::string p = uwb::testing::ReadFile(dir_ + "/p.csv");
  EXPECT_EQ(p.rfind(std::string(core::kMeasurementCsvHeader) + ",p_los\n", 0), 0u);
  EXPECT_EQ(std::count(p.begin(), p.end(), '\n'), 901);
}

// --balance classes is recorded in the model's train_options and changes the model; --balance none is the
// default's bytes.
TEST_F(ModelCli, BalanceClassesIsRecordedAndNoneIsTheDefault) {
  std::string out;
  const std::string train = "train --data " + dir_ + "/train.csv --features rx,fp,rssd --hidden 1x8 --epochs 2 --out ";
  ASSERT_EQ(Run(train + dir_ + "/plain.uwbmodel", &out), 0) << out;
  ASSERT_EQ(Run(train + dir_ + "/none.uwbmodel --balance none", &out), 0) << out;
  ASSERT_EQ(Run(train + dir_ + "/classes.uwbmodel --balance classes", &out), 0) << out;
  const std::string plain = uwb::testing::ReadFile(dir_ + "/plain.uwbmodel");
  const std::string classes = uwb::testing::ReadFile(dir_ + "/classes.uwbmodel");
  EXPECT_EQ(uwb::testing::ReadFile(dir_ + "/none.uwbmodel"), plain);
  EXPECT_EQ(plain.find("balance="), std::string::npos);
  EXPECT_NE(classes.find(" threads=2 balance=classes\n"), std::string::npos) << classes.substr(0, 600);
  EXPECT_NE(classes, plain);
}

TEST_F(ModelCli, FeaturesPrintsSpearmanTableAndWritesCsv) {
  std::string out;
  ASSERT_EQ(Run("features --data " + dir_ + "/train.csv --out " + dir_ + "/s.csv", &out), 0) << out;
  EXPECT_NE(out.find("rssd"), std::string::npos) << out;
  const std::string csv = uwb::testing::ReadFile(dir_ + "/s.csv");
  EXPECT_EQ(csv.rfind("feature,spearman_rho,n\nrx,", 0), 0u) << csv;
  EXPECT_NE(csv.find("\nstd,"), std::string::npos) << csv;
}

TEST_F(ModelCli, BadInputExitsTwoWithOneLineNamingTheProblem) {
  uwb::testing::WriteFile(dir_ + "/ewine_like.csv", "nlos,range_m,rx_rssi_dbm,fp_rssi_dbm\n0,2,-80,-85\n1,3,-90,-99\n");
  struct Row {
    std::string args, error;
  };
  const std::vector<Row> rows = {
      {"train --data " + dir_ + "/ewine_like.csv --features rx,std --out " + dir_ + "/x.uwbmodel",
       "feature 'std' needs column 'range_std_m'"},
      {"train --data " + dir_ + "/train.csv --features rx,snr --out " + dir_ + "/x.uwbmodel", "unknown feature 'snr'"},
      {"train --data " + dir_ + "/train.csv --hidden 10x --out " + dir_ + "/x.uwbmodel", "--hidden"},
      {"train --data " + dir_ + "/train.csv --balance even --out " + dir_ + "/x.uwbmodel",
       "--balance: expected none or classes, got 'even'"},
      {"features --data " + dir_ + "/ewine_like.csv", "needs column 'true_range_m'"},
      {"classify --model " + dir_ + "/missing.uwbmodel --data " + dir_ + "/train.csv --out " + dir_ + "/p.csv",
       "cannot open model file"},
  };
  for (const Row& r : rows) {
    std::string out;
    EXPECT_EQ(Run(r.args, &out), 2) << r.args << "\n" << out;
    EXPECT_NE(out.find(r.error), std::string::npos) << r.args << "\n" << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  }
  struct stat st {};
  EXPECT_NE(::stat((dir_ + "/x.uwbmodel").c_str(), &st), 0);  // no half-written model left behind
}

}  // namespace
}  // namespace uwb::model
