// `uwbsim coverage` end to end: a small map of the office writes its CSVs, summary and five PNGs and prints
// the floor table; bad input exits 2 with one line naming the flag or the file, writing nothing.
#include <gtest/gtest.h>

#include <string>

#include "tests/testing/testing.h"

namespace uwb {
namespace {

class CoverageCli : public testing::UwbsimCliTest {
 protected:
  void SetUp() override {
    UwbsimCliTest::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    if (model_ == nullptr) {
      model_ = new std::string(testing::MakeTempDir() + "/m.uwbmodel");
      const std::string d = testing::MakeTempDir();
      std::string out;
      ASSERT_EQ(Run("generate --scene office --trajectory train_los --duration 6 --seed 3 --out " + d + "/los.csv", &out), 0) << out;
      ASSERT_EQ(Run("generate --scene office --trajectory train_nlos --duration 6 --seed 3 --out " + d + "/nlos.csv", &out), 0) << out;
      ASSERT_EQ(Run("train --data " + d + "/los.csv," + d + "/nlos.csv --features rx,fp,rssd,std --hidden 8 --epochs 2 --out " +
                        *model_, &out), 0) << out;
    }
  }
  // A small map of the office; `extra`'s flags replace the defaults of the same name.
  std::string Coverage(const std::string& extra) const {
    std::string command = "coverage --quiet --scene office --model " + *model_ + " " + extra;
    for (const char* flag : {"--anchors default", "--grid 1.5", "--draws 1", "--dwell 0.5"}) {
      const std::string name = std::string(flag).substr(0, std::string(flag).find(' '));
      if (extra.find(name + " ") == std::string::npos) command += std::string(" ") + flag;
    }
    return command;
  }
  static std::string* model_;
};
std::string* CoverageCli::model_ = nullptr;

TEST_F(CoverageCli, WritesTheMapsAndPrintsTheFloorTable) {
  std::string out;
  ASSERT_EQ(Run(Coverage("--out " + dir_ + "/map"), &out), 0) << out;
  EXPECT_NE(out.find("layout   zone     cells  >=3 heard  >=3 LOS    fixes  mean (m)  p95 (m)  HDOP\n"),
            std::string::npos) << out;
  EXPECT_NE(out.find("\ndefault  (floor)     29 "), std::string::npos) << out;
  for (const char* f : {"coverage.csv", "zones.csv", "summary.json", "coverage_p_fix.png", "coverage_error.png",
                        "coverage_heard.png", "coverage_los.png", "coverage_hdop.png"}) {
    EXPECT_TRUE(testing::FileExists(dir_ + "/map/" + f)) << f;
  }
  EXPECT_EQ(testing::ReadFile(dir_ + "/map/coverage.csv").rfind("layout,x_m,y_m,heard,", 0), 0u);
}

TEST_F(CoverageCli, BadInputExits2WithOneLineNamingIt) {
  const struct {
    const char* args;
    const char* expected;
  } rows[] = {
      {"--gird 1", "--gird"},
      {"--grid abc", "--grid: expected a finite number, got 'abc'"},
      {"--grid 0", "--grid: expected 0.05..10 m"},
      {"--draws 0", "--draws: expected 1..100"},
      {"--height nan", "--height: expected a finite number, got 'nan'"},
      {"--anchors nine", "'nine' is neither a layout of scene office (default) nor an anchors file"},
      {"--method oracle", "oracle needs true labels"},
  };
  for (const auto& row : rows) {
    std::string out;
    EXPECT_EQ(Run(Coverage(std::string(row.args) + " --out " + dir_ + "/out"), &out), 2) << row.args << ": " << out;
    EXPECT_NE(out.find(row.expected), std::string::npos) << row.args << ": " << out;
    EXPECT_EQ(out.find('\n'), out.size() - 1) << "one line: " << out;
    EXPECT_FALSE(testing::FileExists(dir_ + "/out")) << row.args << ": nothing written";
  }
  std::string out;
  EXPECT_EQ(Run("coverage --quiet --scene office --anchors default --model " + dir_ + "/none.uwbmodel --out " + dir_ +
                    "/out", &out), 2) << out;
  EXPECT_NE(out.find(dir_ + "/none.uwbmodel"), std::string::npos) << out;
}

}  // namespace
}  // namespace uwb
