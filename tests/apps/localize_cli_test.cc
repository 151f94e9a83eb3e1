// `uwbsim localize` and `uwbsim evaluate` end to end: outputs, the model wiring, and exit code 2 with one
// clear line on bad input (nothing written under the output name).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <string>

#include "tests/testing/testing.h"

namespace uwb {
namespace {

// A 2-D log: 5 anchors, 20 ticks at 10 Hz, the tag moving along x, noise-free ranges except anchor 2
// (NLOS, +1.5 m) from tick 10 on. `bad_range` replaces the range of data row `bad_row` when it is >= 0;
// `duplicate` gives the second row of the first tick the first row's anchor id.
std::string MakeLog(const std::string& path, int bad_row = -1, const std::string& bad_range = "",
                    bool duplicate = false) {
  const double ax[5] = {0, 10, 10, 0, 5}, ay[5] = {0, 0, 8, 8, -1}, az[5] = {2.5, 0.5, 2.5, 0.5, 1.5};
  std::string text = "t_s,anchor_id,range_m,rx_rssi_dbm,fp_rssi_dbm,anchor_x,anchor_y,anchor_z,tag_x,tag_y,tag_z,los\n";
  int row = 0;
  for (int k = 0; k < 20; ++k) {
    const double x = 2.0 + 0.1 * k, y = 3.0, z = 0.3;
    for (int i = 0; i < 5; ++i, ++row) {
      const bool nlos = i == 2 && k >= 10;
      double d = std::sqrt((x - ax[i]) * (x - ax[i]) + (y - ay[i]) * (y - ay[i]) + (z - az[i]) * (z - az[i]));
      if (nlos) d += 1.5;
      char line[256];
      std::snprintf(line, sizeof(line), "%.2f,%d,%.4f,%.1f,%.1f,%g,%g,%g,%.2f,%.2f,%.2f,%d\n", 0.1 * k,
                    duplicate && row == 1 ? 0 : i, d, nlos ? -90.0 : -80.0, nlos ? -99.0 : -83.0, ax[i], ay[i], az[i],
                    x, y, z, nlos ? 0 : 1);
      std::string l = line;
      if (row == bad_row) {
        const size_t a = l.find(',', l.find(',') + 1) + 1, b = l.find(',', a);
        l = l.substr(0, a) + bad_range + l.substr(b);
      }
      text += l;
    }
  }
  testing::WriteFile(path, text);
  return path;
}

class LocalizeCli : public testing::UwbsimCliTest {
 protected:
  // Expects exit code 2, `message` in the output, a single "uwbsim: error:" line and no results file.
  void ExpectRefused(const std::string& args, const std::string& message) {
    std::string out;
    EXPECT_EQ(Run(args + " --out " + dir_ + "/refused.csv", &out), 2) << args << "\n" << out;
    EXPECT_NE(out.find(message), std::string::npos) << args << "\n" << out;
    EXPECT_EQ(out.find("uwbsim: error:"), out.rfind("uwbsim: error:")) << out;
    EXPECT_FALSE(testing::FileExists(dir_ + "/refused.csv")) << args;
  }
};

TEST_F(LocalizeCli, WritesResultsSummaryAndTheTableThatEvaluateRecomputes) {
  const std::string log = MakeLog(dir_ + "/log.csv");
  std::string out;
  ASSERT_EQ(Run("localize --data " + log + " --tag-z 0.3 --methods nwls,robust,oracle --out " + dir_ + "/r.csv --summary " + dir_ +
                    "/s.json",
                &out),
            0)
      << out;
  EXPECT_NE(out.find("| nwls | 20/20 |"), std::string::npos) << out;
  EXPECT_NE(out.find("| oracle | 20/20 |"), std::string::npos) << out;
  const std::string csv = testing::ReadFile(dir_ + "/r.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t_s,method,x,y,z,status,n_anchors,error_m");
  // Ranges carry 4 decimals, so the fix is exact to ~1e-4 m.
  EXPECT_NE(csv.find("0.000000,nwls,2.0000"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",0.300000,ok,5,0.0000"), std::string::npos) << csv;
  const std::string json = testing::ReadFile(dir_ + "/s.json");
  EXPECT_NE(json.find("\"improvement_vs_nwls_pct\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"method\": \"robust\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"availability\": 1.0"), std::string::npos) << json;
  EXPECT_NE(json.find("\"tick_schedule\": null"), std::string::npos) << json;
  // A CSV without a sidecar has no tick schedule, and localize says what availability counts instead.
  EXPECT_NE(out.find("no tick schedule in " + log + ": availability counts the 20 epochs present"), std::string::npos)
      << out;

  std::string eval;
  ASSERT_EQ(Run("evaluate --results " + dir_ + "/r.csv --cdf-out " + dir_ + "/cdf.csv", &eval), 0) << eval;
  // The same statistics, recomputed from the CSV (the localize table's last column, the condition
  // number, is not in the CSV).
  const auto stats_of = [](const std::string& table, const std::string& method) {
    const size_t a = table.find("| " + method + " |");
    const std::string line = table.substr(a, table.find('\n', a) - a);
    return line.substr(0, line.rfind('|', line.size() - 2));
  };
  for (const char* m : {"nwls", "robust", "oracle"}) EXPECT_EQ(stats_of(eval, m), stats_of(out, m)) << m;
  const std::string cdf = testing::ReadFile(dir_ + "/cdf.csv");
  EXPECT_EQ(cdf.substr(0, cdf.find('\n')), "method,error_m,cdf");
  EXPECT_NE(cdf.find("oracle,"), std::string::npos);
  EXPECT_NE(cdf.find(",1.000000\n"), std::string::npos);
}

TEST_F(LocalizeCli, RefusesBadInputWithExitCode2AndOneLine) {
  const std::string good = MakeLog(dir_ + "/good.csv");
  ExpectRefused("localize --data " + good + " --tag-z 0.3 --methods nwls,lsq", "--methods: expected nwls, wls-paper, wls, robust or oracle, got 'lsq'");
  ExpectRefused("localize --data " + good + " --tag-z 0.3 --methods nwls,wls", "--methods: wls: needs P(LOS): a classifier model's, or the p_los column that classify adds");
  ExpectRefused("localize --data " + good + " --tag-z 0.3 --methods wls-paper", "--methods: wls-paper: needs P(LOS)");
  ExpectRefused("localize --data " + good + " --methods nwls", "--tag-z: 2-D localization needs the known tag height");
  ExpectRefused("localize --data " + MakeLog(dir_ + "/neg.csv", 7, "-1.25") + " --tag-z 0.3 --methods nwls",
                "data row 8: range_m: expected a finite range >= 0 m");
  ExpectRefused("localize --data " + MakeLog(dir_ + "/nan.csv", 3, "nan") + " --tag-z 0.3 --methods nwls", "range_m");
  ExpectRefused("localize --data " + MakeLog(dir_ + "/dup.csv", -1, "", true) + " --tag-z 0.3 --methods nwls",
                "anchor 0 appears twice in one epoch");
  ExpectRefused("localize --data " + good + " --tag-z 0.3 --methods nwls --start 1,x", "--start: expected x,y or x,y,z");
  ExpectRefused("localize --data " + good + " --tag-z 0.3 --methods nwls --dims 3 --start 1,2", "--start: 3-D needs x, y and z");
  ExpectRefused("localize --data " + good + " --tag-z 0.3 --model " + dir_ + "/missing.uwbmodel --methods nwls,wls", "missing.uwbmodel");
  std::string out;
  EXPECT_EQ(Run("evaluate --results " + good, &out), 2) << out;
  EXPECT_NE(out.find("missing column 'method'"), std::string::npos) << out;
}

TEST_F(LocalizeCli, ModelWeightsDriveWlsAndAModelNeedingAMissingColumnIsRefused) {
  const std::string log = MakeLog(dir_ + "/log.csv");
  std::string out;
  // A tiny model: enough to exercise the wiring, not to be accurate.
  ASSERT_EQ(Run("train --data " + log + " --features rx,fp,rssd --hidden 1x4 --epochs 2 --threads 1 --out " + dir_ +
                    "/m.uwbmodel",
                &out),
            0)
      << out;
  ASSERT_EQ(Run("localize --data " + log + " --tag-z 0.3 --model " + dir_ + "/m.uwbmodel --methods nwls,wls,wls-paper --out " +
                    dir_ + "/r.csv",
                &out),
            0)
      << out;
  EXPECT_NE(out.find("| wls | 20/20 |"), std::string::npos) << out;
  EXPECT_NE(out.find("| wls-paper |"), std::string::npos) << out;
  // The same log without fp_rssi_dbm cannot feed a model that uses fp: refused before any output.
  std::string text = testing::ReadFile(log), no_fp;
  for (size_t a = 0; a < text.size();) {
    const size_t b = text.find('\n', a);
    std::string line = text.substr(a, b - a);
    const size_t c3 = line.find(',', line.find(',', line.find(',') + 1) + 1) + 1;  // after range_m
    const size_t c4 = line.find(',', c3) + 1;                                       // after rx
    const size_t c5 = line.find(',', c4) + 1;                                       // after fp
    no_fp += line.substr(0, c4) + line.substr(c5) + "\n";
    a = b + 1;
  }
  testing::WriteFile(dir_ + "/no_fp.csv", no_fp);
  ExpectRefused("localize --data " + dir_ + "/no_fp.csv --tag-z 0.3 --model " + dir_ + "/m.uwbmodel --methods nwls,wls", "fp");
}

TEST_F(LocalizeCli, ClassifiedDataDrivesWlsWithoutAModelAndTheRunMetadataGivesTheTagHeight) {
  std::string out;
  ASSERT_EQ(Run("generate --scene office --trajectory train_los --duration 4 --out " + dir_ + "/los.csv --quiet", &out), 0)
      << out;
  ASSERT_EQ(Run("generate --scene office --trajectory train_nlos --duration 4 --out " + dir_ + "/nlos.csv --quiet", &out),
            0)
      << out;
  ASSERT_EQ(Run("train --data " + dir_ + "/los.csv," + dir_ + "/nlos.csv --hidden 1x8 --epochs 1 --out " + dir_ +
                    "/m.uwbmodel",
                &out),
            0)
      << out;
  ASSERT_EQ(Run("classify --model " + dir_ + "/m.uwbmodel --data " + dir_ + "/los.csv --out " + dir_ + "/los_p.csv", &out),
            0)
      << out;
  // No --tag-z: the height comes from los.csv.meta.json (copied beside the classified file).
  ASSERT_EQ(Run("localize --data " + dir_ + "/los.csv --methods nwls --out " + dir_ + "/r0.csv", &out), 0) << out;
  EXPECT_NE(out.find("(from the run metadata)"), std::string::npos) << out;
  testing::WriteFile(dir_ + "/los_p.csv.meta.json", testing::ReadFile(dir_ + "/los.csv.meta.json"));
  ASSERT_EQ(Run("localize --data " + dir_ + "/los_p.csv --methods nwls,wls --out " + dir_ + "/r1.csv", &out), 0) << out;
  EXPECT_NE(out.find("P(LOS) from its p_los column"), std::string::npos) << out;
  EXPECT_NE(out.find("| wls |"), std::string::npos) << out;
  // Both: --model wins, and one line says the column was ignored.
  ASSERT_EQ(Run("localize --data " + dir_ + "/los_p.csv --model " + dir_ + "/m.uwbmodel --methods nwls,wls --out " +
                    dir_ + "/r2.csv",
                &out),
            0)
      << out;
  EXPECT_NE(out.find("p_los column is ignored"), std::string::npos) << out;
}

}  // namespace
}  // namespace uwb
