#include "core/text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "core/csv.h"
#include "core/plain_name.h"
#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::core {
namespace {

TEST(SplitList, KeepsEmptyItemsSoCallersCanRefuseThem) {
  EXPECT_EQ(SplitList("a,b,,c"), (std::vector<std::string>{"a", "b", "", "c"}));
  EXPECT_EQ(SplitList(""), (std::vector<std::string>{""}));
  EXPECT_EQ(SplitList("1280x720", 'x'), (std::vector<std::string>{"1280", "720"}));
  EXPECT_EQ(SplitList("a,", ','), (std::vector<std::string>{"a", ""}));
}

TEST(JoinAlternatives, ListsTheChoicesWithOrBeforeTheLast) {
  EXPECT_EQ(JoinAlternatives({"csv", "linktrack", "mcap"}), "csv, linktrack or mcap");
  EXPECT_EQ(JoinAlternatives({"none", "classes"}), "none or classes");
  EXPECT_EQ(JoinAlternatives({"top"}), "top");
  EXPECT_EQ(JoinAlternatives({}), "");
}

TEST(ParseFiniteDouble, AcceptsOnlyAWholeFiniteNumber) {
  double v = -1.0;
  EXPECT_TRUE(ParseFiniteDouble("+2.5", &v));
  EXPECT_DOUBLE_EQ(v, 2.5);
  EXPECT_TRUE(ParseFiniteDouble("-1e-3", &v));
  EXPECT_DOUBLE_EQ(v, -1e-3);
  for (const char* bad : {"", " 1", "1 ", "1.5x", "nan", "inf", "1e999", "--1", "+"}) {
    v = 7.0;
    EXPECT_FALSE(ParseFiniteDouble(bad, &v)) << bad;
    EXPECT_EQ(v, 7.0) << "untouched on failure: " << bad;
  }
}

TEST(ParseInteger, RefusesFractionsAndOverflow) {
  long v = 0;
  EXPECT_TRUE(ParseInteger("-42", &v));
  EXPECT_EQ(v, -42);
  EXPECT_FALSE(ParseInteger("4.0", &v));
  EXPECT_FALSE(ParseInteger("99999999999999999999999", &v));
  EXPECT_FALSE(ParseInteger("", &v));
}

// A p_los column of `values`, 6 decimals, as classify appends it.
std::string AppendedPLos(const std::string& path, const std::vector<double>& values) {
  return CsvWithAppendedColumns(path, {"p_los"}, values.size(),
                                [&](size_t row, std::string* out) { AppendFixed(out, values[row], 6); });
}

TEST(IsPlainName, AcceptsIdentifiersAndRefusesAnythingThatCouldLeaveItsFolder) {
  for (const char* ok : {"II", "office_los", "corridor-9", "v1.2", "a", "9", "-x", "a..b"}) {
    EXPECT_TRUE(IsPlainName(ok)) << ok;
    EXPECT_EQ(PlainNameProblem(ok), "") << ok;
  }
  for (const char* bad : {"", ".", "..", "../../ESCAPED", "a/b", "/abs", ".hidden", ".x.tmp.host.1.2", "a b", "a\\b",
                          "tab\tname", "new\nline", "caf\xc3\xa9", "a:b", "*", "~"}) {
    EXPECT_FALSE(IsPlainName(bad)) << bad;
  }
  EXPECT_TRUE(IsPlainName(std::string(kMaxPlainNameLength, 'a')));
  EXPECT_FALSE(IsPlainName(std::string(kMaxPlainNameLength + 1, 'a')));
  EXPECT_FALSE(IsPlainName(std::string("a\0b", 3)));
  EXPECT_EQ(PlainNameProblem("../x"),
            "expected a plain name (letters, digits, '_', '-' and '.', not starting with '.', at most 128 characters; "
            "it names files), got '../x'");
}

TEST(CsvWithAppendedColumns, KeepsEveryColumnAndRecordVerbatim) {
  const std::string dir = testing::MakeTempDir();
  // A BOM, CRLF line ends, an unknown column with odd spacing and a blank line, as real exports have.
  testing::WriteFile(dir + "/in.csv", "\xEF\xBB\xBFstamp_ns,range_m\r\n123, 1.50\r\n\r\n456,2\r\n");
  const std::string out = AppendedPLos(dir + "/in.csv", {0.25, 1.0 / 3.0});
  EXPECT_EQ(out, "stamp_ns,range_m,p_los\n123, 1.50,0.250000\n456,2,0.333333\n");
}

TEST(CsvWithAppendedColumns, RefusesAColumnAlreadyThereAndAWrongCount) {
  const std::string dir = testing::MakeTempDir();
  testing::WriteFile(dir + "/p.csv", "range_m,p_los\n1,0.5\n");
  EXPECT_THROW(AppendedPLos(dir + "/p.csv", {0.5}), InputError);
  testing::WriteFile(dir + "/q.csv", "range_m\n1\n2\n");
  EXPECT_THROW(AppendedPLos(dir + "/q.csv", {0.5}), InputError);
  EXPECT_THROW(AppendedPLos(dir + "/q.csv", {0.5, 0.5, 0.5}), InputError);
}

TEST(CsvWithAppendedColumns, AppendsEachRowsFieldsAndRefusesAnyColumnAlreadyThere) {
  const std::string dir = testing::MakeTempDir();
  testing::WriteFile(dir + "/in.csv", "range_m\n1.5\n2\n");
  auto fields = [](size_t row, std::string* out) {
    AppendFixed(out, 0.25 * static_cast<double>(row), 2);
    *out += ',';
    AppendShortestFloat(out, 0.1f * static_cast<float>(row + 1));
  };
  EXPECT_EQ(CsvWithAppendedColumns(dir + "/in.csv", {"p_los", "feature_rx"}, 2, fields),
            "range_m,p_los,feature_rx\n1.5,0.00,0.1\n2,0.25,0.2\n");
  testing::WriteFile(dir + "/has.csv", "range_m,feature_rx\n1,2\n");
  EXPECT_THROW(CsvWithAppendedColumns(dir + "/has.csv", {"p_los", "feature_rx"}, 1, fields), InputError);
  try {
    CsvWithAppendedColumns(dir + "/in.csv", {"p_los", "feature_rx"}, 3, fields);
    ADD_FAILURE() << "3 values for 2 rows accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fewer rows than values for columns p_los, feature_rx"), std::string::npos)
        << e.what();
  }
}

TEST(AppendShortestFloat, ReadsBackAsTheSameFloat32) {
  for (float v : {0.1f, -81.25f, 1e-5f, 3.4028235e38f, -0.0f, 16777217.0f}) {
    std::string text;
    AppendShortestFloat(&text, v);
    EXPECT_EQ(std::strtof(text.c_str(), nullptr), v) << text;
  }
  std::string text;
  AppendShortestFloat(&text, 0.1f);
  EXPECT_EQ(text, "0.1");
  text.clear();
  AppendShortestFloat(&text, std::nanf(""));
  EXPECT_EQ(text, "");
}

TEST(Utf8, WellFormedTextPassesAndMalformedBytesDoNot) {
  EXPECT_TRUE(IsUtf8("office"));
  EXPECT_TRUE(IsUtf8("B\xc3\xbcro \xe2\x82\xac \xf0\x9f\x93\xa1"));  // Büro € and a 4-byte emoji
  EXPECT_TRUE(IsUtf8(""));
  for (const char* bad : {"\xff", "caf\xc3", "\xc0\xaf", "\x80", "\xe2\x82", "\xf5\x80\x80\x80"}) {
    EXPECT_FALSE(IsUtf8(bad)) << bad;
  }
  EXPECT_EQ(Utf8SequenceLength("\xe2\x82\xac", 0), 3u);
  EXPECT_EQ(Utf8SequenceLength("a", 0), 0u);
}

}  // namespace
}  // namespace uwb::core
