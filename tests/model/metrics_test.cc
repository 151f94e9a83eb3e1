#include "model/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace uwb::model {
namespace {

TEST(Metrics, RanksAverageTies) {
  EXPECT_EQ(Ranks({10, 20, 20, 5}), (std::vector<double>{2, 3.5, 3.5, 1}));
}

TEST(Metrics, SpearmanIsOneForMonotonicAndMinusOneForReversed) {
  const std::vector<double> a = {1, 2, 3, 4, 5};
  EXPECT_DOUBLE_EQ(Spearman(a, {1, 4, 9, 16, 100}), 1.0);
  EXPECT_DOUBLE_EQ(Spearman(a, {5, 4, 3, 2, 1}), -1.0);
  long n = 0;
  EXPECT_NEAR(Spearman({1, 2, 3, 4, NAN}, {1, 3, 2, 4, 0}, &n), 0.8, 1e-12);
  EXPECT_EQ(n, 4);
  EXPECT_TRUE(std::isnan(Spearman({1, 1, 1}, {1, 2, 3})));
}

TEST(SpearmanMatrix, MonotoneRelationsGivePlusAndMinusOneSymmetrically) {
  std::vector<double> x, up, down, noise;
  for (int i = 0; i < 20; ++i) {
    x.push_back(i);
    up.push_back(std::exp(0.3 * i));  // monotone, not linear: Spearman 1, Pearson < 1
    down.push_back(-i * i);
    noise.push_back((i * 7) % 5);
  }
  const SpearmanMatrix m = ComputeSpearmanMatrix({"x", "up", "down", "noise"}, {x, up, down, noise});
  EXPECT_NEAR(m.at(0, 1), 1.0, 1e-12);
  EXPECT_NEAR(m.at(0, 2), -1.0, 1e-12);
  EXPECT_NEAR(m.at(1, 2), -1.0, 1e-12);
  EXPECT_NEAR(m.at(3, 3), 1.0, 1e-12);
  EXPECT_LT(std::fabs(m.at(0, 3)), 0.5);
  EXPECT_DOUBLE_EQ(m.at(0, 3), m.at(3, 0));
  EXPECT_EQ(m.pairs(0, 3), 20);
  EXPECT_EQ(m.n_rows, 20);
}

TEST(SpearmanMatrix, TiesAverageAndNanPairsAreLeftOut) {
  // x = 1,2,2,3 and y = 1,2,3,4: ranks of x are 1, 2.5, 2.5, 4 -> rho = 0.9486833 (= 3 / sqrt(10)).
  const SpearmanMatrix m = ComputeSpearmanMatrix({"x", "y", "z"}, {{1, 2, 2, 3, NAN}, {1, 2, 3, 4, 9}, {1, 1, 1, 1, 1}});
  EXPECT_NEAR(m.at(0, 1), 3.0 / std::sqrt(10.0), 1e-9);
  EXPECT_EQ(m.pairs(0, 1), 4);
  EXPECT_TRUE(std::isnan(m.at(1, 2))) << "a constant column has no rank correlation";
}

TEST(Metrics, ConfusionMatrixAndScores) {
  // LOS is positive: tp = 2, fn = 1, fp = 1, tn = 2.
  const std::vector<double> p = {0.9, 0.8, 0.2, 0.7, 0.1, 0.3};
  const std::vector<float> y = {1, 1, 1, 0, 0, 0};
  const BinaryMetrics m = EvaluateBinary(p, y);
  EXPECT_EQ(m.tp, 2);
  EXPECT_EQ(m.fn, 1);
  EXPECT_EQ(m.fp, 1);
  EXPECT_EQ(m.tn, 2);
  EXPECT_DOUBLE_EQ(m.accuracy, 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(m.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.f1, 2.0 / 3.0);
  // Pairs (pos, neg) ranked right: 0.9 beats all 3, 0.8 beats all 3, 0.2 beats 0.1 only -> 7 of 9.
  EXPECT_DOUBLE_EQ(m.roc_auc, 7.0 / 9.0);
}

TEST(Metrics, RocAucIsOneWhenSeparatedAndHalfForTies) {
  EXPECT_DOUBLE_EQ(RocAuc({0.1, 0.2, 0.8, 0.9}, {0, 0, 1, 1}), 1.0);
  EXPECT_DOUBLE_EQ(RocAuc({0.5, 0.5, 0.5, 0.5}, {0, 0, 1, 1}), 0.5);
}

TEST(Metrics, MetricsWithoutTheirDataAreUndefinedNotANumber) {
  EXPECT_TRUE(std::isnan(RocAuc({0.1, 0.2}, {1, 1})));
  // Only LOS rows, none predicted LOS: precision, F1 and ROC AUC have no value; recall is 0.
  const BinaryMetrics los_only = EvaluateBinary({0.1, 0.2}, {1, 1});
  EXPECT_TRUE(std::isnan(los_only.precision));
  EXPECT_DOUBLE_EQ(los_only.recall, 0.0);
  EXPECT_TRUE(std::isnan(los_only.f1));
  EXPECT_TRUE(std::isnan(los_only.roc_auc));
  EXPECT_EQ(Undefined(los_only, "precision"), "no predicted LOS");
  EXPECT_EQ(Undefined(los_only, "roc_auc"), "no NLOS rows");
  EXPECT_EQ(Undefined(los_only, "recall"), "");
  // Only NLOS rows: recall and ROC AUC have no LOS rows to count.
  const BinaryMetrics nlos_only = EvaluateBinary({0.9, 0.2}, {0, 0});
  EXPECT_TRUE(std::isnan(nlos_only.recall));
  EXPECT_DOUBLE_EQ(nlos_only.precision, 0.0);
  EXPECT_EQ(Undefined(nlos_only, "recall"), "no LOS rows");
  EXPECT_EQ(Undefined(nlos_only, "f1"), "no LOS rows");
  EXPECT_EQ(Undefined(nlos_only, "roc_auc"), "no LOS rows");
}

}  // namespace
}  // namespace uwb::model
