#include "core/estimate_csv.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::core {
namespace {

TEST(EstimatesCsv, RoundTripsEveryField) {
  std::vector<EpochEstimate> results(3);
  results[0].t_s = 0.25;
  results[0].method = Method::kWlsPaper;
  results[0].p_WT = Eigen::Vector3d(1.5, -2.25, 0.125);
  results[0].n_anchors = 5;
  results[0].error_m = 0.333333;
  results[1].t_s = 0.25;
  results[1].method = Method::kRobust;
  results[1].status = SolveStatus::kDegenerate;
  results[1].n_anchors = 4;
  results[2].t_s = 0.5;
  results[2].method = Method::kOracle;
  results[2].status = SolveStatus::kOk;
  results[2].p_WT = Eigen::Vector3d(3, 4, 0);
  results[2].n_anchors = 3;  // no truth: error empty
  const std::string path = uwb::testing::MakeTempDir() + "/results.csv";
  WriteEstimatesCsv(path, results);
  const std::string text = uwb::testing::ReadFile(path);
  EXPECT_EQ(text.substr(0, text.find('\n')), "t_s,method,x,y,z,status,n_anchors,error_m");
  EXPECT_NE(text.find("0.250000,robust,,,,degenerate,4,\n"), std::string::npos) << text;
  const std::vector<EpochEstimate> back = ReadEstimatesCsv(path);
  ASSERT_EQ(back.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].method, results[i].method);
    EXPECT_EQ(back[i].status, results[i].status);
    EXPECT_EQ(back[i].n_anchors, results[i].n_anchors);
    EXPECT_DOUBLE_EQ(back[i].t_s, results[i].t_s);
  }
  EXPECT_DOUBLE_EQ(back[0].p_WT.y(), -2.25);
  EXPECT_DOUBLE_EQ(back[0].error_m, 0.333333);
  EXPECT_FALSE(back[1].p_WT.allFinite());
  EXPECT_TRUE(std::isnan(back[2].error_m));
}

TEST(EstimatesCsv, OptionalConditionColumnRoundTrips) {
  std::vector<EpochEstimate> results(2);
  results[0].p_WT = Eigen::Vector3d(1, 2, 0);
  results[0].condition_number = 24.5;
  results[1].status = SolveStatus::kTooFewAnchors;
  const std::string text = FormatEstimatesCsv(results, true);
  EXPECT_EQ(text.substr(0, text.find('\n')), "t_s,method,x,y,z,status,n_anchors,error_m,condition_number");
  const std::string path = uwb::testing::MakeTempDir() + "/results.csv";
  WriteEstimatesCsv(path, results, true);
  const std::vector<EpochEstimate> back = ReadEstimatesCsv(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back[0].condition_number, 24.5);
  EXPECT_TRUE(std::isnan(back[1].condition_number));
}

TEST(EstimatesCsv, RefusesMalformedFiles) {
  const std::string header = "t_s,method,x,y,z,status,n_anchors,error_m\n";
  const std::vector<std::pair<std::string, std::string>> table = {
      {"t_s,method,x,y,z,status,n_anchors\n0,nwls,1,2,0,ok,3\n", "missing column 'error_m'"},
      {header + "0,lsq,1,2,0,ok,3,0.1\n", ":2: column 'method': expected one of nwls"},
      {header + "0,nwls,1,2,0,fine,3,0.1\n", ":2: column 'status': expected ok, too_few_anchors"},
      {header + "0,nwls,,,,ok,3,\n", ":2: columns 'x,y,z': expected a position on an 'ok' row"},
      {header + "0,nwls,1,2,0,degenerate,3,\n", "expected empty fields on a 'degenerate' row"},
      {header + "0,nwls,1,2,0,ok,3,-1\n", ":2: column 'error_m': expected a value in [0, 1e6] m, got '-1'"},
      {header + "0,nwls,1,2,0,ok,3,inf\n", ":2: column 'error_m': expected a finite number, got 'inf'"},
      {header + "0,nwls,1e308,2,0,ok,3,0.1\n", ":2: column 'x': expected a value in [-1e5, 1e5] m, got '1e308'"},
      {header + "0,nwls,1,2,0,ok,-1,0.1\n", ":2: column 'n_anchors': expected a count in [0, 1000000], got '-1'"},
      {header + "-5,nwls,1,2,0,ok,3,0.1\n", ":2: column 't_s': expected a value in [0, 1e10] s, got '-5'"},
      {header + "0,nwls,1,two,0,ok,3,0.1\n", "expected a finite number"},
      {header, "expected at least one result row"},
      {header + "0,NWLS,1,2,0,ok,3,0.1\n", ":2: column 'method': expected one of nwls"},  // names are exact
      {"t_s,method,x,y,z,n_anchors,error_m\n0,nwls,1,2,0,3,0.1\n", "missing column 'status'"},
  };
  const std::string dir = uwb::testing::MakeTempDir();
  for (size_t i = 0; i < table.size(); ++i) {
    const std::string path = dir + "/bad" + std::to_string(i) + ".csv";
    uwb::testing::WriteFile(path, table[i].first);
    try {
      ReadEstimatesCsv(path);
      ADD_FAILURE() << "row " << i << ": expected InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(table[i].second), std::string::npos) << "row " << i << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace uwb::core
