#include "core/measurement_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/csv.h"
#include "core/error.h"
#include "core/measurement_csv.h"
#include "tests/testing/testing.h"

namespace uwb::core {
namespace {

// A few rows as `generate` writes them: every column, a reflection on the hard row only.
MeasurementLog GeneratedLikeLog() {
  MeasurementLog log;
  log.source = "rows";
  log.columns = MeasurementCsvSchemaColumns();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 30; ++i) {
    Measurement m;
    GroundTruth g;
    m.t_s = 0.02 * i + u(rng) * 1e-4;
    m.anchor_id = i % 4;
    m.range_m = 1.0 + 20.0 * u(rng);
    m.rx_rssi_dbm = -80.0 - 0.5 * std::floor(40.0 * u(rng));
    m.fp_rssi_dbm = m.rx_rssi_dbm - 0.5 * std::floor(30.0 * u(rng));
    m.range_std_m = i < 3 ? kNaN : 0.05 * u(rng);
    m.p_WA = Eigen::Vector3d(10 * u(rng), 10 * u(rng), 2.5);
    g.los = i % 3 == 0 ? 0 : 1;
    g.condition = g.los == 1 ? Condition::kLos : (i % 2 == 0 ? Condition::kNlosHard : Condition::kNlosSoft);
    g.true_range_m = m.range_m - 0.1 * u(rng);
    g.p_WT = Eigen::Vector3d(10 * u(rng), 10 * u(rng), 0.8);
    g.tag_yaw_rad = 6.0 * u(rng) - 3.0;
    if (g.condition == Condition::kNlosHard) g.p_WReflection = Eigen::Vector3d(u(rng), u(rng), 1.0);
    log.measurements.push_back(m);
    log.truth.push_back(g);
  }
  return log;
}

TEST(MeasurementTable, HasTheCsvColumnsInTheCsvOrder) {
  const MeasurementTable t = ToMeasurementTable(GeneratedLikeLog());
  std::string names;
  for (const TableColumn& c : t.columns) names += (names.empty() ? "" : ",") + c.name;
  EXPECT_EQ(names, kMeasurementCsvHeader);
  EXPECT_EQ(t.rows, 30);
  EXPECT_EQ(t.Find("anchor_id")->type, TableColumn::Type::kInteger);
  EXPECT_EQ(t.Find("los")->type, TableColumn::Type::kInteger);
  EXPECT_EQ(t.Find("condition")->type, TableColumn::Type::kCondition);
  EXPECT_DOUBLE_EQ(t.Find("rssd_db")->real[7], t.Find("rx_rssi_dbm")->real[7] - t.Find("fp_rssi_dbm")->real[7]);
}

TEST(MeasurementTable, LeavesOutColumnsTheLogDoesNotHaveAndLabelsWithGapsAreReal) {
  MeasurementLog log = GeneratedLikeLog();
  log.columns.reflection = log.columns.tag_yaw = log.columns.condition = false;
  log.truth[4].los = -1;
  const MeasurementTable t = ToMeasurementTable(log);
  EXPECT_EQ(t.Find("refl_x"), nullptr);
  EXPECT_EQ(t.Find("tag_yaw"), nullptr);
  EXPECT_EQ(t.Find("condition"), nullptr);
  ASSERT_NE(t.Find("los"), nullptr);
  EXPECT_EQ(t.Find("los")->type, TableColumn::Type::kReal);  // as pandas reads a label column with a gap
  EXPECT_TRUE(std::isnan(t.Find("los")->real[4]));
  EXPECT_EQ(t.Find("los")->real[5], log.truth[5].los);
}

TEST(MeasurementTable, RoundTripsEveryField) {
  const MeasurementLog log = GeneratedLikeLog();
  const MeasurementLog back = FromMeasurementTable(ToMeasurementTable(log));
  ASSERT_EQ(back.measurements.size(), log.measurements.size());
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    EXPECT_EQ(FormatMeasurementRow(back.measurements[i], back.truth[i]),
              FormatMeasurementRow(log.measurements[i], log.truth[i]))
        << "row " << i;
    EXPECT_EQ(back.truth[i].condition, log.truth[i].condition);
  }
  EXPECT_TRUE(back.columns.reflection && back.columns.tag_position && back.columns.anchor_position);
}

TEST(MeasurementTable, RoundedRowsEqualTheCsvReadBack) {
  MeasurementLog log = GeneratedLikeLog();
  const std::string dir = testing::MakeTempDir();
  {
    MeasurementCsvWriter writer(dir + "/rows.csv");
    for (size_t i = 0; i < log.measurements.size(); ++i) writer.Write(log.measurements[i], log.truth[i]);
    writer.Commit();
  }
  const MeasurementTable from_csv = ToMeasurementTable(ReadMeasurementCsv(dir + "/rows.csv"));
  for (size_t i = 0; i < log.measurements.size(); ++i) RoundAsMeasurementCsv(&log.measurements[i], &log.truth[i]);
  const MeasurementTable rounded = ToMeasurementTable(log);
  ASSERT_EQ(from_csv.columns.size(), rounded.columns.size());
  for (size_t k = 0; k < rounded.columns.size(); ++k) {
    const TableColumn& a = rounded.columns[k];
    const TableColumn& b = from_csv.columns[k];
    ASSERT_EQ(a.name, b.name);
    for (long r = 0; r < rounded.rows; ++r) {
      const double x = a.At(r), y = b.At(r);
      // Bit for bit (NaN for an empty field on both sides).
      EXPECT_TRUE((std::isnan(x) && std::isnan(y)) || x == y) << a.name << " row " << r << ": " << x << " vs " << y;
    }
  }
}

TEST(RoundFixed, IsWhatAReaderParsesFromAppendFixed) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-2000.0, 2000.0);
  for (int i = 0; i < 20000; ++i) {
    const double v = i < 4 ? std::vector<double>{0.0005, -0.0005, 2.675, -1e17}[i] : u(rng);
    for (int d : {0, 1, 3, 4}) {
      std::string text;
      AppendFixed(&text, v, d);
      EXPECT_EQ(RoundFixed(v, d), std::strtod(text.c_str(), nullptr)) << v << " at " << d << " decimals: " << text;
    }
  }
  EXPECT_TRUE(std::isnan(RoundFixed(kNaN, 3)));
  EXPECT_FALSE(std::signbit(RoundFixed(-0.0001, 3)));  // printed "0.000", read back +0
}

// The message FromMeasurementTable throws for `t` ("" when it accepts it).
std::string ErrorOf(const MeasurementTable& t) {
  try {
    FromMeasurementTable(t);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A one-column-changed copy of a valid table.
MeasurementTable With(const std::string& name, long row, double value) {
  MeasurementTable t = ToMeasurementTable(GeneratedLikeLog());
  for (TableColumn& c : t.columns) {
    if (c.name != name) continue;
    if (c.type == TableColumn::Type::kInteger) {
      c.type = TableColumn::Type::kReal;
      c.real.assign(c.integer.begin(), c.integer.end());
      c.integer.clear();
    }
    if (c.type == TableColumn::Type::kCondition) {
      c.condition[row] = static_cast<uint8_t>(value);
    } else {
      c.real[row] = value;
    }
  }
  return t;
}

TEST(MeasurementTable, RefusesBadValuesNamingRowAndColumn) {
  struct Case {
    MeasurementTable table;
    std::string message;
  };
  const double nan = kNaN, inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {With("range_m", 2, nan), "rows: row 3: column 'range_m': expected a finite number, got nan"},
      {With("range_m", 0, 2e5), "rows: row 1: column 'range_m': expected a value in [-1e3, 1e5] m, got 200000"},
      {With("rx_rssi_dbm", 5, 3.0), "rows: row 6: column 'rx_rssi_dbm': expected a value in [-150, 0] dBm, got 3"},
      {With("fp_rssi_dbm", 1, inf), "rows: row 2: column 'fp_rssi_dbm': expected a finite number, got inf"},
      {With("t_s", 9, -1.0), "rows: row 10: column 't_s': expected a value in [0, 1e10] s, got -1"},
      {With("anchor_id", 3, 1.5), "rows: row 4: column 'anchor_id': expected an integer, got 1.5"},
      {With("los", 7, 2.0), "rows: row 8: column 'los': expected 0 or 1, got 2"},
      {With("range_std_m", 8, -0.1), "rows: row 9: column 'range_std_m': expected a value in [0, 1e5] m, got -0.1"},
      {With("tag_x", 4, 1e6), "rows: row 5: column 'tag_x': expected a value in [-1e5, 1e5] m, got 1000000"},
      {With("condition", 6, 9), "rows: row 7: column 'condition': expected los, nlos_soft or nlos_hard, got 9"},
  };
  for (const Case& c : cases) EXPECT_EQ(ErrorOf(c.table), c.message);
}

TEST(MeasurementTable, RefusesBadShapes) {
  MeasurementTable no_range = ToMeasurementTable(GeneratedLikeLog());
  no_range.columns.erase(no_range.columns.begin() + 2);  // range_m
  EXPECT_EQ(ErrorOf(no_range), "rows: missing required column 'range_m'");
  MeasurementTable short_column = ToMeasurementTable(GeneratedLikeLog());
  short_column.columns[3].real.pop_back();
  EXPECT_EQ(ErrorOf(short_column), "rows: column 'rx_rssi_dbm' has 29 rows, expected 30 as the others");
  MeasurementTable two_of_xyz = ToMeasurementTable(GeneratedLikeLog());
  for (auto it = two_of_xyz.columns.begin(); it != two_of_xyz.columns.end(); ++it) {
    if (it->name == "tag_z") {
      two_of_xyz.columns.erase(it);
      break;
    }
  }
  EXPECT_EQ(ErrorOf(two_of_xyz), "rows: columns tag_x/y/z: expected all three or none");
  MeasurementTable empty;
  empty.source = "rows";
  TableColumn range;
  range.name = "range_m";
  empty.columns.push_back(range);
  EXPECT_EQ(ErrorOf(empty), "rows: no data rows");
}

TEST(MeasurementTable, ReadsTheCsvAliasesAndIgnoresUnknownColumns) {
  MeasurementTable t;
  t.source = "ewine-like";
  t.rows = 2;
  auto real = [&](const std::string& name, std::vector<double> v) {
    TableColumn c;
    c.name = name;
    c.real.assign(v.begin(), v.end());
    t.columns.push_back(std::move(c));
  };
  real("range_m", {3.9, 0.66});
  real("nlos", {0, 1});
  real("gt_range_m", {3.8, 0.6});
  real("ch", {2, 2});
  const MeasurementLog log = FromMeasurementTable(t);
  EXPECT_EQ(log.truth[0].los, 1);
  EXPECT_EQ(log.truth[1].los, 0);
  EXPECT_DOUBLE_EQ(log.truth[1].true_range_m, 0.6);
  EXPECT_TRUE(log.columns.los && log.columns.true_range_m && !log.columns.rx_rssi_dbm);
}

}  // namespace
}  // namespace uwb::core
