// core::CsvReader's block reader and number parsing, and the streaming measurement reader: records across
// block boundaries, long lines, CRLF, no final newline, the counted (unsplit) tail of a record, and
// numbers bit-identical to std::from_chars.
#include <gtest/gtest.h>

#include <charconv>
#include <cstring>
#include <random>
#include <string>

#include "core/csv.h"
#include "core/error.h"
#include "core/measurement_csv.h"
#include "tests/testing/testing.h"

namespace uwb::core {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::MakeTempDir() + "/" + name;
  testing::WriteFile(path, text);
  return path;
}

TEST(CsvReader, ReadsRecordsAcrossBlockBoundariesAndLongLines) {
  // ~3 MiB: several 1 MiB blocks, with one 1.5 MiB field in the middle (longer than a block).
  std::string text = "a,b\n";
  const int n = 120000;
  for (int i = 0; i < n; ++i) {
    text += std::to_string(i) + "," + std::to_string(i * 3) + "\n";
    if (i == n / 2) text += "-1," + std::string(1500000, '7') + "\n";
  }
  const std::string path = WriteTemp("big.csv", text);
  CsvReader csv(path);
  long rows = 0;
  bool saw_long = false;
  long expected = 0;
  while (csv.Next()) {
    ++rows;
    if (csv.Integer(0) == -1) {
      saw_long = true;
      EXPECT_EQ(csv.Field(1).size(), 1500000u);
      continue;
    }
    ASSERT_EQ(csv.Integer(0), expected) << csv.Where();
    ASSERT_EQ(csv.Integer(1), expected * 3) << csv.Where();
    ++expected;
  }
  EXPECT_EQ(rows, n + 1);
  EXPECT_TRUE(saw_long);
}

TEST(CsvReader, CrlfBlankLinesAndNoFinalNewline) {
  const std::string path = WriteTemp("crlf.csv", "\xEF\xBB\xBFx, y\r\n1,2\r\n\r\n   \n3,4");
  CsvReader csv(path);
  EXPECT_EQ(csv.header()[1], "y");
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(csv.record(), "1,2");
  EXPECT_EQ(csv.line(), 2);
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(csv.record(), "3,4");
  EXPECT_EQ(csv.line(), 5);
  EXPECT_EQ(csv.Number(1), 4.0);
  EXPECT_FALSE(csv.Next());
}

TEST(CsvReader, FieldCountIsCheckedBeyondTheLastUsedColumn) {
  const std::string path = WriteTemp("short.csv", "a,b,c,d\n1,2,3,4\n1,2,3\n");
  CsvReader csv(path);
  csv.SetLastUsedColumn(1);
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(csv.Number(1), 2.0);
  try {
    csv.Next();
    FAIL() << "a 3-field record was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":3: expected 4 fields as in the header, got 3"), std::string::npos) << e.what();
  }
}

TEST(CsvReader, NumbersAreBitIdenticalToFromChars) {
  std::mt19937_64 rng(7);
  std::string text = "v\n";
  std::vector<std::string> values = {"0", "-0.000", "+1.5", ".5", "1.", "007.250", "123456789012345", "1e3",
                                     "-1.25E-2", "0.1", "-97.6", "12345678901234567"};
  for (int i = 0; i < 20000; ++i) {
    const int decimals = static_cast<int>(rng() % 7);
    const double v = (static_cast<double>(rng() % 2000000) - 1000000.0) / 997.0;
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
    values.push_back(buffer);
  }
  for (const std::string& v : values) text += v + "\n";
  CsvReader csv(WriteTemp("numbers.csv", text));
  for (const std::string& v : values) {
    ASSERT_TRUE(csv.Next());
    const char* begin = v.data() + (v[0] == '+');
    double expected = 0.0;
    std::from_chars(begin, v.data() + v.size(), expected);
    const double got = csv.Number(0);
    ASSERT_EQ(std::memcmp(&got, &expected, sizeof got), 0) << v << ": " << got << " vs " << expected;
  }
}

TEST(CsvReader, RefusesNonNumbers) {
  CsvReader csv(WriteTemp("bad.csv", "v\n1.2.3\n--1\n"));
  ASSERT_TRUE(csv.Next());
  EXPECT_THROW(csv.Number(0), InputError);
  ASSERT_TRUE(csv.Next());
  EXPECT_THROW(csv.Number(0), InputError);
}

TEST(MeasurementCsvRows, StreamsTheRowsReadMeasurementCsvKeeps) {
  std::string text = std::string(kMeasurementCsvHeader) + "\n";
  for (int i = 0; i < 50; ++i) {
    Measurement m;
    m.t_s = 0.02 * i;
    m.anchor_id = i % 3;
    m.range_m = 1.0 + 0.001 * i;
    m.rx_rssi_dbm = -80.0 - 0.5 * (i % 7);
    m.fp_rssi_dbm = -85.5;
    m.range_std_m = 0.01;
    m.p_WA = {1, 2, 3};
    GroundTruth g;
    g.los = i % 2;
    g.condition = i % 2 ? Condition::kLos : Condition::kNlosSoft;
    g.true_range_m = 1.0;
    g.p_WT = {0, 0, 0.3};
    g.tag_yaw_rad = 0.1;
    text += FormatMeasurementRow(m, g) + "\n";
  }
  const std::string path = WriteTemp("m.csv", text);
  const MeasurementLog log = ReadMeasurementCsv(path);
  MeasurementColumns columns;
  long n = 0;
  MeasurementCsvCallbacks callbacks;
  callbacks.columns = [&](const MeasurementColumns& c) { columns = c; };
  callbacks.row = [&](const Measurement& m, const GroundTruth& g, double p_los) {
    EXPECT_EQ(m.range_m, log.measurements[n].range_m);
    EXPECT_EQ(m.rx_rssi_dbm, log.measurements[n].rx_rssi_dbm);
    EXPECT_EQ(m.t_s, log.measurements[n].t_s);
    EXPECT_EQ(g.los, log.truth[n].los);
    EXPECT_TRUE(std::isnan(g.true_range_m)) << "outside the scope: not parsed";
    EXPECT_TRUE(std::isnan(p_los));
    ++n;
  };
  EXPECT_EQ(ReadMeasurementCsvRows(path, callbacks, MeasurementCsvScope::kFeaturesAndLabels), 50);
  EXPECT_EQ(n, 50);
  EXPECT_TRUE(columns.los && columns.range_std_m && columns.t_s);
  EXPECT_FALSE(columns.true_range_m || columns.tag_position || columns.anchor_position || columns.condition);
  EXPECT_TRUE(log.columns.true_range_m && log.columns.condition);
  const MeasurementColumns header = ReadMeasurementCsvColumns(path, MeasurementCsvScope::kAll);
  EXPECT_TRUE(header.reflection && header.tag_yaw);
}

}  // namespace
}  // namespace uwb::core
