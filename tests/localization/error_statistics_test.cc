#include "localization/error_statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace uwb::localization {
namespace {

TEST(ErrorStatistics, MatchesHandComputedValuesOnOneToTen) {
  const ErrorStatistics s = ComputeErrorStatistics({10, 9, 8, 7, 6, 5, 4, 3, 2, 1, core::kNaN});
  EXPECT_EQ(s.n, 10);  // the NaN is skipped
  EXPECT_DOUBLE_EQ(s.mean_m, 5.5);
  EXPECT_DOUBLE_EQ(s.median_m, 5.5);
  EXPECT_NEAR(s.sd_m, std::sqrt(8.25), 1e-12);  // population SD
  EXPECT_NEAR(s.rmse_m, std::sqrt(38.5), 1e-12);
  EXPECT_NEAR(s.p90_m, 9.1, 1e-12);  // numpy.percentile(range(1, 11), 90)
  EXPECT_NEAR(s.p95_m, 9.55, 1e-12);
}

TEST(ErrorStatistics, EmptyInputGivesNaN) {
  const ErrorStatistics s = ComputeErrorStatistics({});
  EXPECT_EQ(s.n, 0);
  EXPECT_TRUE(std::isnan(s.mean_m));
  EXPECT_TRUE(std::isnan(s.p95_m));
}

core::EpochEstimate Result(Method method, SolveStatus status, double error_m) {
  core::EpochEstimate r;
  r.method = method;
  r.status = status;
  r.error_m = status == SolveStatus::kOk ? error_m : core::kNaN;
  r.condition_number = 2.0;
  return r;
}

TEST(Summarize, CountsStatusesAndImprovementOfTheMeanOverNwls) {
  const std::vector<core::EpochEstimate> results = {
      Result(Method::kNwls, SolveStatus::kOk, 1.0),         Result(Method::kWls, SolveStatus::kOk, 1.0),
      Result(Method::kNwls, SolveStatus::kOk, 3.0),         Result(Method::kWls, SolveStatus::kOk, 2.0),
      Result(Method::kNwls, SolveStatus::kDegenerate, 0.0), Result(Method::kWls, SolveStatus::kNotConverged, 0.0),
  };
  const std::vector<MethodSummary> s = Summarize(results);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].method, Method::kNwls);
  EXPECT_EQ(s[0].n_epochs, 3);
  EXPECT_EQ(s[0].status_counts[static_cast<int>(SolveStatus::kOk)], 2);
  EXPECT_EQ(s[0].status_counts[static_cast<int>(SolveStatus::kDegenerate)], 1);
  EXPECT_DOUBLE_EQ(s[0].error.mean_m, 2.0);
  EXPECT_TRUE(std::isnan(s[0].improvement_pct));
  EXPECT_DOUBLE_EQ(s[1].error.mean_m, 1.5);
  EXPECT_DOUBLE_EQ(s[1].improvement_pct, 25.0);
  EXPECT_EQ(s[1].status_counts[static_cast<int>(SolveStatus::kNotConverged)], 1);
  EXPECT_DOUBLE_EQ(s[1].condition_median, 2.0);
  const std::string table = FormatSummaryTable(s);
  EXPECT_DOUBLE_EQ(s[0].availability, 2.0 / 3.0);  // ok epochs over all epochs, failures included
  EXPECT_DOUBLE_EQ(s[1].availability, 2.0 / 3.0);
  EXPECT_NE(table.find("| ok/epochs | availability | mean (m) |"), std::string::npos) << table;
  EXPECT_NE(table.find("| nwls | 2/3 | 0.667 | 2.000 | 2.000 | 1.000 |"), std::string::npos) << table;
  EXPECT_NE(table.find("25.00%"), std::string::npos) << table;
}

TEST(FormatErrorCdfCsv, SortsEachMethodsErrors) {
  const std::vector<core::EpochEstimate> results = {Result(Method::kRobust, SolveStatus::kOk, 2.0),
                                            Result(Method::kRobust, SolveStatus::kOk, 1.0),
                                            Result(Method::kRobust, SolveStatus::kDegenerate, 0.0),
                                            Result(Method::kNwls, SolveStatus::kOk, 4.0)};
  EXPECT_EQ(FormatErrorCdfCsv(results),
            "method,error_m,cdf\n"
            "robust,1.000000,0.500000\n"
            "robust,2.000000,1.000000\n"
            "nwls,4.000000,1.000000\n");
}

}  // namespace
}  // namespace uwb::localization
