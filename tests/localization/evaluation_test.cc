#include "localization/evaluation.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "log_builder.h"

namespace uwb::localization {
namespace {

TEST(Evaluate, ErrorIsHorizontalIn2dAndFullIn3dAgainstTheEpochMeanTruth) {
  LocalizeRun run;
  run.epochs = {Epoch{0.0, {0, 1}}, Epoch{0.1, {2}}};
  run.estimates.resize(2);
  run.estimates[0].p_WT = Eigen::Vector3d(1.0, 1.0, 5.0);
  run.estimates[1].status = SolveStatus::kDegenerate;  // no fix: no error
  std::vector<core::GroundTruth> truth(3);
  truth[0].p_WT = Eigen::Vector3d(0.0, 1.0, 0.0);
  truth[1].p_WT = Eigen::Vector3d(0.0, 1.0, 1.0);  // epoch 0's truth: the mean, (0, 1, 0.5)
  truth[2].p_WT = Eigen::Vector3d(9.0, 9.0, 0.0);
  run.dims = 2;
  std::vector<core::EpochEstimate> e = Evaluate(run, truth);
  EXPECT_DOUBLE_EQ(e[0].error_m, 1.0);
  EXPECT_TRUE(std::isnan(e[1].error_m));
  EXPECT_EQ(e[0].p_WT, run.estimates[0].p_WT) << "evaluation never moves an estimate";
  run.dims = 3;
  e = Evaluate(run, truth);
  EXPECT_DOUBLE_EQ(e[0].error_m, std::sqrt(1.0 + 4.5 * 4.5));
}

TEST(Evaluate, EpochWithoutTruthHasNoError) {
  LocalizeRun run;
  run.epochs = {Epoch{0.0, {0}}};
  run.estimates.resize(1);
  run.estimates[0].p_WT = Eigen::Vector3d(1.0, 1.0, 0.0);
  const std::vector<core::EpochEstimate> e = Evaluate(run, std::vector<core::GroundTruth>(1));
  EXPECT_TRUE(std::isnan(e[0].error_m));
}

TEST(OracleWeights, AreTheTrueLabelsAndNeedEveryOne) {
  std::vector<core::GroundTruth> truth(3);
  truth[0].los = 1;
  truth[1].los = 0;
  truth[2].los = 1;
  EXPECT_EQ(OracleWeights("t.csv", truth), (std::vector<double>{1.0, 0.0, 1.0}));
  truth[1].los = -1;
  try {
    OracleWeights("t.csv", truth);
    FAIL() << "unlabelled row accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv: data row 2: oracle: expected a true LOS label"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace uwb::localization
