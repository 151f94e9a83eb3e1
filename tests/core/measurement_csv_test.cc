#include "core/measurement_csv.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "core/csv.h"
#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::core {
namespace {

Measurement SampleMeasurement() {
  Measurement m;
  m.t_s = 1.24;
  m.anchor_id = 7;
  m.range_m = 4.567;
  m.rx_rssi_dbm = -80.5;
  m.fp_rssi_dbm = -90.0;
  m.range_std_m = 0.0123;
  m.p_WA = {1.0, -2.0, 2.5};
  return m;
}

GroundTruth SampleTruth() {
  GroundTruth g;
  g.los = 0;
  g.condition = Condition::kNlosHard;
  g.true_range_m = 4.1234;
  g.p_WT = {0.5, 0.25, 0.3};
  g.tag_yaw_rad = 1.5708;
  return g;
}

TEST(MeasurementCsv, RoundTripPreservesEveryColumn) {
  const std::string path = testing::MakeTempDir() + "/m.csv";
  MeasurementCsvWriter writer(path);
  GroundTruth hard = SampleTruth();
  hard.p_WReflection = {3.0, 4.0, 1.5};
  writer.Write(SampleMeasurement(), hard);
  Measurement los = SampleMeasurement();
  GroundTruth los_truth = SampleTruth();
  los_truth.los = 1;
  los_truth.condition = Condition::kLos;
  writer.Write(los, los_truth);
  writer.Commit();
  EXPECT_EQ(writer.rows_written(), 2);

  const MeasurementLog log = ReadMeasurementCsv(path);
  ASSERT_EQ(log.measurements.size(), 2u);
  const Measurement& m = log.measurements[0];
  EXPECT_DOUBLE_EQ(m.t_s, 1.24);
  EXPECT_EQ(m.anchor_id, 7);
  EXPECT_DOUBLE_EQ(m.range_m, 4.567);
  EXPECT_DOUBLE_EQ(m.rx_rssi_dbm, -80.5);
  EXPECT_DOUBLE_EQ(m.fp_rssi_dbm, -90.0);
  EXPECT_DOUBLE_EQ(m.range_std_m, 0.0123);
  EXPECT_EQ(m.p_WA, Eigen::Vector3d(1.0, -2.0, 2.5));
  const GroundTruth& g = log.truth[0];
  EXPECT_EQ(g.los, 0);
  EXPECT_EQ(g.condition, Condition::kNlosHard);
  EXPECT_DOUBLE_EQ(g.true_range_m, 4.1234);
  EXPECT_EQ(g.p_WT, Eigen::Vector3d(0.5, 0.25, 0.3));
  EXPECT_DOUBLE_EQ(g.tag_yaw_rad, 1.5708);
  EXPECT_EQ(g.p_WReflection, Eigen::Vector3d(3.0, 4.0, 1.5));
  EXPECT_EQ(log.truth[1].los, 1);
  EXPECT_EQ(log.truth[1].condition, Condition::kLos);
  EXPECT_TRUE(log.truth[1].p_WReflection.array().isNaN().all());  // empty refl_* fields
  EXPECT_DOUBLE_EQ(log.truth[1].tag_yaw_rad, 1.5708);
  EXPECT_TRUE(log.columns.tag_position);
  EXPECT_TRUE(log.columns.tag_yaw);
  EXPECT_TRUE(log.columns.reflection);
  EXPECT_FALSE(log.columns.p_los);
  EXPECT_TRUE(log.p_los.empty());
}

TEST(MeasurementCsv, PLosColumnRoundTripsAndIsRangeChecked) {
  const std::string dir = testing::MakeTempDir();
  MeasurementCsvWriter writer(dir + "/p.csv", {"p_los"});
  writer.Write(SampleMeasurement(), SampleTruth(), [](std::string* out) { AppendFixed(out, 0.25, 6); });
  writer.Write(SampleMeasurement(), SampleTruth(), [](std::string* out) { AppendFixed(out, 1.0, 6); });
  writer.Commit();
  const std::string text = testing::ReadFile(dir + "/p.csv");
  EXPECT_NE(text.find(",refl_z,p_los\n"), std::string::npos);
  const MeasurementLog log = ReadMeasurementCsv(dir + "/p.csv");
  EXPECT_TRUE(log.columns.p_los);
  ASSERT_EQ(log.p_los.size(), 2u);
  EXPECT_DOUBLE_EQ(log.p_los[0], 0.25);
  EXPECT_DOUBLE_EQ(log.p_los[1], 1.0);

  testing::WriteFile(dir + "/bad.csv", "range_m,p_los\n1.0,0.5\n2.0,1.5\n");
  try {
    ReadMeasurementCsv(dir + "/bad.csv");
    FAIL() << "p_los 1.5 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3: column 'p_los'"), std::string::npos) << e.what();
  }
}

TEST(MeasurementCsv, HeaderMatchesDocumentedSchema) {
  const std::string path = testing::MakeTempDir() + "/m.csv";
  MeasurementCsvWriter writer(path);
  writer.Commit();
  const std::string text = testing::ReadFile(path);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "t_s,anchor_id,range_m,rx_rssi_dbm,fp_rssi_dbm,rssd_db,range_std_m,los,condition,true_range_m,"
            "anchor_x,anchor_y,anchor_z,tag_x,tag_y,tag_z,tag_yaw,refl_x,refl_y,refl_z");
}

TEST(MeasurementCsv, FormatsAtModuleResolution) {
  EXPECT_EQ(FormatMeasurementRow(SampleMeasurement(), SampleTruth()),
            "1.240,7,4.567,-80.5,-90.0,9.5,0.0123,0,nlos_hard,4.1234,1.000,-2.000,2.500,0.5000,0.2500,0.3000,"
            "1.5708,,,");
}

TEST(AppendFixed, RoundsToTheRequestedDecimals) {
  auto fmt = [](double v, int d) {
    std::string s;
    AppendFixed(&s, v, d);
    return s;
  };
  EXPECT_EQ(fmt(4.567, 3), "4.567");
  EXPECT_EQ(fmt(-80.5, 1), "-80.5");
  EXPECT_EQ(fmt(0.0123, 4), "0.0123");
  EXPECT_EQ(fmt(-0.0004, 3), "0.000");  // no negative zero
  EXPECT_EQ(fmt(0.5, 0), "1");
  EXPECT_EQ(fmt(-2.25, 1), "-2.3");     // half away from zero (2.25 is exact in binary)
  EXPECT_EQ(fmt(123456.0, 2), "123456.00");
  EXPECT_EQ(fmt(0.05, 3), "0.050");
  EXPECT_EQ(fmt(1e20, 3), "100000000000000000000.000");  // beyond the fast path
  EXPECT_EQ(fmt(std::nan(""), 3), "");
}

TEST(MeasurementCsv, ReadsEwineConventionNlosColumn) {
  const std::string path = testing::MakeTempDir() + "/e.csv";
  testing::WriteFile(path, "part,row,nlos,range_m,fp_rssi_dbm,rx_rssi_dbm,rssd_db\n0,0,1,3.5,-99,-90,9\n0,1,0,2,-85,-81,4\n");
  const MeasurementLog log = ReadMeasurementCsv(path);
  ASSERT_EQ(log.truth.size(), 2u);
  EXPECT_EQ(log.truth[0].los, 0);
  EXPECT_EQ(log.truth[1].los, 1);
  EXPECT_FALSE(log.columns.t_s);
}

struct BadCsv {
  BadCsv(const char* name, const char* contents, const char* expected, size_t size = 0)
      : name(name), contents(contents), expected(expected), size(size != 0 ? size : std::strlen(contents)) {}
  const char* name;
  const char* contents;  // `size` bytes (a NUL byte included)
  const char* expected;  // substring of the error
  size_t size;
};

class MeasurementCsvBad : public ::testing::TestWithParam<BadCsv> {};

// Every reader refuses the same rows: the training read (which keeps fewer columns) as the full one.
TEST_P(MeasurementCsvBad, RejectsWithFileLineAndColumn) {
  const std::string path = testing::MakeTempDir() + "/bad.csv";
  testing::WriteFile(path, std::string(GetParam().contents, GetParam().size));
  for (const MeasurementCsvScope scope : {MeasurementCsvScope::kAll, MeasurementCsvScope::kFeaturesAndLabels}) {
    MeasurementCsvCallbacks callbacks;
    callbacks.row = [](const Measurement&, const GroundTruth&, double) {};
    try {
      ReadMeasurementCsvRows(path, callbacks, scope);
      ADD_FAILURE() << "expected InputError for " << GetParam().name << " (scope " << static_cast<int>(scope) << ")";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(GetParam().expected), std::string::npos) << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, MeasurementCsvBad,
    ::testing::Values(BadCsv{"empty", "", "file is empty"},
                      BadCsv{"header_only", "t_s,range_m\n", "no data rows"},
                      BadCsv{"missing_range", "t_s,rx_rssi_dbm\n0,-80\n", "missing required column 'range_m'"},
                      BadCsv{"nan", "t_s,range_m\n0,1\n0.1,nan\n", ":3: column 'range_m': expected a finite number, got 'nan'"},
                      BadCsv{"inf", "t_s,range_m,rx_rssi_dbm\n0,1,inf\n", "column 'rx_rssi_dbm': expected a finite number"},
                      BadCsv{"text", "t_s,range_m\n0,abc\n", "got 'abc'"},
                      BadCsv{"short_row", "t_s,range_m\n0\n", "expected 2 fields"},
                      BadCsv{"bad_label", "range_m,los\n1,2\n", "column 'los': expected 0 or 1"},
                      BadCsv{"bad_condition", "range_m,condition\n1,foggy\n", "column 'condition'"},
                      BadCsv{"partial_xyz", "range_m,anchor_x,anchor_y\n1,2,3\n", "expected all three or none"},
                      BadCsv{"huge_tag_x", "range_m,tag_x,tag_y,tag_z\n1,0,0,0\n1,1e308,0,0\n",
                             ":3: column 'tag_x': expected a value in [-1e5, 1e5] m, got '1e308'"},
                      BadCsv{"huge_anchor_z", "range_m,anchor_x,anchor_y,anchor_z\n1,0,0,-100001\n",
                             ":2: column 'anchor_z': expected a value in [-1e5, 1e5] m, got '-100001'"},
                      BadCsv{"huge_refl_y", "range_m,refl_x,refl_y,refl_z\n1,0,2e5,0\n",
                             ":2: column 'refl_y': expected a value in [-1e5, 1e5] m, got '2e5'"},
                      BadCsv{"very_negative_range", "range_m\n-1000.5\n",
                             ":2: column 'range_m': expected a value in [-1e3, 1e5] m, got '-1000.5'"},
                      BadCsv{"positive_power", "range_m,rx_rssi_dbm\n1,3\n",
                             ":2: column 'rx_rssi_dbm': expected a value in [-150, 0] dBm, got '3'"},
                      BadCsv{"tiny_power", "range_m,fp_rssi_dbm\n1,-151\n",
                             ":2: column 'fp_rssi_dbm': expected a value in [-150, 0] dBm, got '-151'"},
                      BadCsv{"negative_std", "range_m,range_std_m\n1,-0.1\n",
                             ":2: column 'range_std_m': expected a value in [0, 1e5] m, got '-0.1'"},
                      BadCsv{"negative_true_range", "range_m,true_range_m\n1,-2\n",
                             ":2: column 'true_range_m': expected a value in [0, 1e5] m, got '-2'"},
                      BadCsv{"negative_time", "t_s,range_m\n-1,1\n",
                             ":2: column 't_s': expected a value in [0, 1e10] s, got '-1'"},
                      BadCsv{"negative_anchor_id", "anchor_id,range_m\n-1,1\n",
                             ":2: column 'anchor_id': expected an anchor id in [0, 255], got '-1'"},
                      BadCsv{"anchor_id_beyond_a_byte", "anchor_id,range_m\n256,1\n",
                             ":2: column 'anchor_id': expected an anchor id in [0, 255], got '256'"},
                      // A NUL byte in a field: the message goes on past it (as the text \x00).
                      BadCsv{"nul_byte", "range_m,rx_rssi_dbm\n1,-8\0x\n", "got '-8\\x00x'", 27}),
    [](const ::testing::TestParamInfo<BadCsv>& info) { return std::string(info.param.name); });

TEST(MeasurementCsv, AcceptsTheEdgesOfEveryRange) {
  const std::string path = testing::MakeTempDir() + "/edges.csv";
  testing::WriteFile(path, "t_s,range_m,rx_rssi_dbm,fp_rssi_dbm,range_std_m,anchor_x,anchor_y,anchor_z\n"
                           "0,-1000,-150,0,0,-1e5,1e5,0\n"
                           "1e10,1e5,0,-150,1e5,0,0,0\n");
  const MeasurementLog log = ReadMeasurementCsv(path);
  ASSERT_EQ(log.measurements.size(), 2u);
  EXPECT_DOUBLE_EQ(log.measurements[0].range_m, -1000.0);
  EXPECT_DOUBLE_EQ(log.measurements[0].p_WA.x(), -1e5);
  EXPECT_DOUBLE_EQ(log.measurements[1].t_s, 1e10);
}

// A 400-row log with a -inf, a nan and an empty field (and one short row), as a real DWM1001 log has.
std::string LogWithBadRows() {
  std::string text = "t_s,anchor_id,range_m,rx_rssi_dbm,fp_rssi_dbm\n";
  for (int i = 0; i < 400; ++i) {
    const std::string rx = i == 116 ? "-inf" : i == 200 ? "nan" : "-80.5";
    const std::string range = i == 300 ? "" : "3.25";
    text += i == 350 ? "1.0,2\n" : std::to_string(i) + ".0,1," + range + "," + rx + ",-85.0\n";
  }
  return text;
}

TEST(MeasurementCsv, InvalidRowsRefuseTheFileByDefault) {
  const std::string path = testing::MakeTempDir() + "/run.csv";
  testing::WriteFile(path, LogWithBadRows());
  try {
    ReadMeasurementCsv(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":118: column 'rx_rssi_dbm': expected a finite number, got '-inf'");
  }
}

TEST(MeasurementCsv, SkippingInvalidRowsCountsThemByReasonAndKeepsTheRest) {
  const std::string path = testing::MakeTempDir() + "/run.csv";
  testing::WriteFile(path, LogWithBadRows());
  InvalidRowOptions skip;
  skip.skip = true;
  InvalidRowTally tally;
  const MeasurementLog log = ReadMeasurementCsv(path, skip, &tally);
  EXPECT_EQ(log.measurements.size(), 396u);
  EXPECT_EQ(tally.lines(), (std::vector<int>{118, 202, 302, 352}));
  EXPECT_EQ(tally.Summary(400, "run.csv"),
            "skipped 4 invalid rows of 400 in run.csv: 2 \u00d7 rx_rssi_dbm not finite (first at line 118), 1 \u00d7 "
            "empty field range_m (first at line 302), 1 \u00d7 wrong field count (first at line 352)");
  EXPECT_DOUBLE_EQ(log.measurements[116].t_s, 117.0);  // row 116 was dropped

  // classify's output leaves the same rows out.
  const std::string out = CsvWithAppendedColumns(
      path, {"p_los"}, 396, [](size_t, std::string* o) { AppendFixed(o, 0.5, 1); }, tally.lines());
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 397);
  EXPECT_EQ(out.find("-inf"), std::string::npos);
  EXPECT_NE(out.find("\n115.0,1,3.25,-80.5,-85.0,0.5\n117.0,"), std::string::npos);

  // More than the limit still refuses the file, naming the share and the first bad row.
  skip.max_fraction = 0.005;
  try {
    ReadMeasurementCsv(path, skip);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": 4 of 400 rows are invalid (1.0 %), more than max_invalid_fraction 0.005 "
                                            "allows; first: " + path +
                                            ":118: column 'rx_rssi_dbm': expected a finite number, got '-inf'");
  }
  std::string why;
  skip.max_fraction = 1.5;
  EXPECT_FALSE(skip.IsValid(&why));
  EXPECT_EQ(why, "max_invalid_fraction: expected a share in [0, 1]");
}

TEST(MeasurementCsv, DirectoryIsRefusedSayingSo) {
  const std::string dir = testing::MakeTempDir();
  try {
    ReadMeasurementCsv(dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir + ": is a directory, expected a file");
  }
}

TEST(MeasurementCsv, ReadsRealEwineFile) {
  UWB_REQUIRE_SHARED_DATA(path, "ewine_features.csv", "reading the real eWINE file");
  const MeasurementLog log = ReadMeasurementCsv(path);
  EXPECT_EQ(log.measurements.size(), 37573u);
  long los = 0;
  for (const auto& g : log.truth) los += g.los;
  EXPECT_EQ(los, 19432);  // figures from ../shared/data/README.md
}

TEST(MeasurementCsv, ReadsRealHanyangFile) {
  UWB_REQUIRE_SHARED_DATA(path, "hanyang_los_trajA_case1.csv", "reading the real Hanyang log");
  const MeasurementLog log = ReadMeasurementCsv(path);
  EXPECT_EQ(log.measurements.size(), 8389u);
  EXPECT_TRUE(log.columns.anchor_position);
  EXPECT_TRUE(log.columns.tag_position);
  EXPECT_TRUE(log.columns.true_range_m);
}

}  // namespace
}  // namespace uwb::core
