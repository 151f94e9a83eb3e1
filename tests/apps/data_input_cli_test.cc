// Issue 13 "Reliability", the input items: every command that reads data refuses what it cannot use with
// exit code 2, one "uwbsim: error:" line and no output file; --skip-invalid-rows drops bad rows of a real
// log and says so in one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "tests/model/model_test_util.h"
#include "tests/testing/testing.h"

namespace uwb {
namespace {

class DataInputCli : public testing::UwbsimCliTest {
 protected:
  // Expects exit code 2 and exactly one output line, "uwbsim: error: <message>\n", and no file at `out`.
  void ExpectRefused(const std::string& args, const std::string& out, const std::string& message) {
    std::string output;
    EXPECT_EQ(Run(args, &output), 2) << args << "\n" << output;
    EXPECT_EQ(output, "uwbsim: error: " + message + "\n") << args;
    EXPECT_FALSE(testing::FileExists(out)) << args;
  }

  // A generated 10 s office run (with its .meta.json), once per test.
  std::string GeneratedRun() {
    const std::string run = dir_ + "/run.csv";
    std::string output;
    EXPECT_EQ(Run("generate --scene office --trajectory test --duration 10 --seed 4 --out " + run, &output), 0) << output;
    return run;
  }

  // A tiny model trained on 3 s each of the office's LOS and NLOS training runs.
  std::string TinyModel() {
    std::string output;
    for (const char* t : {"train_los", "train_nlos"}) {
      EXPECT_EQ(Run(std::string("generate --scene office --duration 3 --trajectory ") + t + " --out " + dir_ + "/" + t +
                        ".csv",
                    &output),
                0)
          << output;
    }
    const std::string model = dir_ + "/m.uwbmodel";
    EXPECT_EQ(Run("train --data " + dir_ + "/train_los.csv," + dir_ + "/train_nlos.csv --features rx,fp,rssd --hidden 4 "
                  "--epochs 1 --out " + model,
                  &output),
              0)
        << output;
    return model;
  }
};

// Replaces field `column` of data row `row` (0-based, after the header) of a CSV text.
std::string WithField(const std::string& csv, int row, int column, const std::string& value) {
  size_t line = csv.find('\n') + 1;
  for (int r = 0; r < row; ++r) line = csv.find('\n', line) + 1;
  size_t a = line;
  for (int c = 0; c < column; ++c) a = csv.find(',', a) + 1;
  const size_t b = std::min(csv.find(',', a), csv.find('\n', a));
  return csv.substr(0, a) + value + csv.substr(b);
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  size_t start = 0;
  for (size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1) {
    lines.push_back(text.substr(start, nl - start));
  }
  return lines;
}

// Item 14: garbage frames are no data for any command, as an empty CSV is.
TEST_F(DataInputCli, GarbageLinkTrackFileIsRefusedByEveryCommandThatReadsData) {
  const std::string bin = dir_ + "/garbage.bin", out = dir_ + "/out.csv";
  testing::WriteFile(bin, std::string(3000, '\x7f'));  // no 0x55 0x04 header anywhere
  const std::string message = bin + ": no intact NodeFrame2 frame with a range (0 frames read, 0 rejected (0 bad length, "
                                    "0 bad checksum, 0 truncated), 3000 of 3000 bytes skipped), expected at least one";
  const std::string model = TinyModel();
  ExpectRefused("classify --model " + model + " --data " + bin + " --out " + out, out, message);
  ExpectRefused("localize --data " + bin + " --tag-z 0.3 --out " + out, out, message);
  ExpectRefused("features --data " + bin + " --out " + out, out, message);
  ExpectRefused("frames --in " + bin + " --out " + out, out, message);
}

// Item 18.
TEST_F(DataInputCli, DirectoryAsDataSaysItIsADirectory) {
  const std::string data = testing::MakeTempDir(), out = dir_ + "/out.csv";
  ASSERT_EQ(Run("generate --scene office --duration 1 --out " + dir_ + "/unused.csv"), 0);
  const std::string message = data + ": is a directory, expected a file";
  ExpectRefused("localize --data " + data + " --tag-z 0.3 --out " + out, out, message);
  ExpectRefused("features --data " + data + " --out " + out, out, message);
  ExpectRefused("classify --model " + data + " --data " + dir_ + "/unused.csv --out " + out, out, message);
  ExpectRefused("evaluate --results " + data, out, message);
}

// Item 6: a valid-CRC model whose weights overflow is refused at load, naming the file and the weight.
TEST_F(DataInputCli, ClassifyRefusesAModelWithAbsurdWeights) {
  const std::string model = TinyModel(), out = dir_ + "/p.csv";
  std::string bytes = testing::ReadFile(model);
  const size_t payload = bytes.find("end_header\n") + 11;
  for (size_t i = payload; i + 4 <= bytes.size() - 15; i += 4) {
    const float w = ((i - payload) / 4) % 2 ? 3e38f : -3e38f;
    std::memcpy(bytes.data() + i, &w, 4);
  }
  const std::string huge = dir_ + "/huge.uwbmodel";
  testing::WriteFile(huge, model::testing::Reseal(bytes));
  ExpectRefused("classify --model " + huge + " --data " + dir_ + "/train_los.csv --out " + out, out,
                huge + ": weight 0 is -3e+38: expected |w| <= 1e4 (trained networks stay far below)");
}

// Item 7: a coordinate beyond the documented range is refused where it is read, so localize never writes
// error_m=inf, and evaluate refuses a negative anchor count.
TEST_F(DataInputCli, OutOfRangeValuesAreRefusedNamingFileLineAndColumn) {
  const std::string run = GeneratedRun(), out = dir_ + "/r.csv";
  const std::string bad = dir_ + "/far.csv";
  testing::WriteFile(bad, WithField(testing::ReadFile(run), 2, 13, "1e308"));  // tag_x of data row 2
  ExpectRefused("localize --data " + bad + " --out " + out, out,
                bad + ":4: column 'tag_x': expected a value in [-1e5, 1e5] m, got '1e308'");
  const std::string results = dir_ + "/results.csv";
  testing::WriteFile(results, "t_s,method,x,y,z,status,n_anchors,error_m\n0,nwls,1,2,0,ok,-1,0.1\n");
  ExpectRefused("evaluate --results " + results, out,
                results + ":2: column 'n_anchors': expected a count in [0, 1000000], got '-1'");
}

// Item 20: a real log's few bad rows refuse it by default; --skip-invalid-rows drops them with one line
// counting them by reason, and still refuses a log with more than --max-invalid-fraction of them.
TEST_F(DataInputCli, SkipInvalidRowsDropsThemWithOneSummaryLineWithinTheLimit) {
  const std::string run = GeneratedRun();
  std::string csv = testing::ReadFile(run);
  const long records = static_cast<long>(std::count(csv.begin(), csv.end(), '\n')) - 1;
  ASSERT_GT(records, 300);  // 3 bad rows stay under 1 %
  csv = WithField(csv, 10, 3, "-inf");  // rx_rssi_dbm, line 12
  csv = WithField(csv, 20, 3, "nan");   // line 22
  csv = WithField(csv, 30, 2, "");      // range_m, line 32
  const std::string bad = dir_ + "/bad.csv", out = dir_ + "/r.csv";
  testing::WriteFile(bad, csv);
  testing::WriteFile(bad + ".meta.json", testing::ReadFile(run + ".meta.json"));
  ExpectRefused("localize --data " + bad + " --methods nwls --out " + out, out,
                bad + ":12: column 'rx_rssi_dbm': expected a finite number, got '-inf'");

  const std::string summary = "skipped 3 invalid rows of " + std::to_string(records) + " in " + bad +
                              ": 2 \u00d7 rx_rssi_dbm not finite (first at line 12), 1 \u00d7 empty field range_m (first "
                              "at line 32)";
  std::string output;
  ASSERT_EQ(Run("localize --data " + bad + " --methods nwls --skip-invalid-rows --quiet --out " + out, &output), 0)
      << output;
  EXPECT_NE(output.find(summary + "\n"), std::string::npos) << output;
  EXPECT_TRUE(testing::FileExists(out));

  // classify leaves the dropped rows out of its output: every other row keeps its text, plus p_los.
  const std::string model = TinyModel(), p = dir_ + "/p.csv";
  ASSERT_EQ(Run("classify --model " + model + " --data " + bad + " --skip-invalid-rows --out " + p, &output), 0) << output;
  EXPECT_NE(output.find(summary + "\n"), std::string::npos) << output;
  const std::vector<std::string> in = Lines(csv), classified = Lines(testing::ReadFile(p));
  ASSERT_EQ(classified.size(), in.size() - 3);
  EXPECT_EQ(classified[11].rfind(in[12] + ",", 0), 0u) << classified[11];  // line 12 dropped

  // render and plot read the same log with the same rule.
  const std::string png = dir_ + "/t5.png";
  ExpectRefused("render --scene office --data " + bad + " --snapshot 5 --out " + png, png,
                bad + ":12: column 'rx_rssi_dbm': expected a finite number, got '-inf'");
  ASSERT_EQ(Run("render --scene office --data " + bad + " --snapshot 5 --skip-invalid-rows --out " + png, &output), 0)
      << output;
  EXPECT_NE(output.find(summary + "\n"), std::string::npos) << output;
  EXPECT_TRUE(testing::FileExists(png));
  const std::string results = dir_ + "/r_nwls.csv", plots = dir_ + "/plots";
  ASSERT_EQ(Run("localize --data " + run + " --methods nwls --quiet --out " + results, &output), 0) << output;
  ExpectRefused("plot --results " + results + " --data " + bad + " --out " + plots, plots,
                bad + ":12: column 'rx_rssi_dbm': expected a finite number, got '-inf'");
  ASSERT_EQ(Run("plot --results " + results + " --data " + bad + " --skip-invalid-rows --out " + plots, &output), 0)
      << output;
  EXPECT_NE(output.find(summary + "\n"), std::string::npos) << output;

  const std::string refused = dir_ + "/refused.csv";
  ExpectRefused("localize --data " + bad + " --methods nwls --skip-invalid-rows --max-invalid-fraction 0.001 --out " +
                    refused,
                refused,
                bad + ": 3 of " + std::to_string(records) + " rows are invalid (" +
                    [&] {
                      char share[32];
                      std::snprintf(share, sizeof share, "%.1f %%", 300.0 / static_cast<double>(records));
                      return std::string(share);
                    }() +
                    "), more than --max-invalid-fraction 0.001 allows; first: " + bad +
                    ":12: column 'rx_rssi_dbm': expected a finite number, got '-inf'");
}

// Item 11: a scene with a misspelt key or a key given twice is refused, naming the line.
TEST_F(DataInputCli, SceneWithAnUnknownOrDuplicateKeyIsRefused) {
  const std::string scene = testing::ReadFile(testing::RepoPath("scenes/office.yaml"));
  const std::string out = dir_ + "/run.csv";
  const std::string misspelt = dir_ + "/misspelt.yaml";
  std::string text = scene;
  const size_t at = text.find("default_trajectory:");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::strlen("default_trajectory"), "default_trajectroy");
  testing::WriteFile(misspelt, text);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  std::string output;
  EXPECT_EQ(Run("generate --scene " + misspelt + " --duration 1 --out " + out, &output), 2) << output;
  EXPECT_EQ(output.rfind("uwbsim: error: " + misspelt + ":" + std::to_string(line) +
                             ": unknown key 'default_trajectroy' in the top level; expected one of: ",
                         0),
            0u)
      << output;
  EXPECT_FALSE(testing::FileExists(out));

  const std::string twice = dir_ + "/twice.yaml";
  testing::WriteFile(twice, scene + "name: office_again\n");
  const int last = 1 + static_cast<int>(std::count(scene.begin(), scene.end(), '\n'));
  const int first = 1 + static_cast<int>(std::count(scene.begin(), scene.begin() + static_cast<long>(scene.find("\nname:") + 1), '\n'));
  ExpectRefused("generate --scene " + twice + " --duration 1 --out " + out, out,
                twice + ":" + std::to_string(last) + ": duplicate key 'name' (first at line " + std::to_string(first) + ")");
}

}  // namespace
}  // namespace uwb
