// `uwbsim frames` on LinkTrack NodeFrame2 streams (io::LoadMeasurementLog itself: tests/io).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "io/linktrack_log.h"
#include "io/measurement_log.h"
#include "core/error.h"
#include "core/linktrack.h"
#include "core/measurement_csv.h"
#include "tests/testing/linktrack_golden.h"
#include "tests/testing/testing.h"

namespace uwb {
namespace {

using testing::Frame;
using testing::MixedStream;

std::string Garbage(unsigned seed, int n) { return testing::RandomBytes(seed, n); }

std::string Quote(const std::string& s) { return "'" + s + "'"; }

using FramesCommand = testing::UwbsimCliTest;

TEST_F(FramesCommand, CountsFramesAndWritesTheRowsAsCsv) {
  const std::string in = dir_ + "/log.bin", out = dir_ + "/log.csv";
  testing::WriteFile(in, MixedStream());
  std::string output;
  ASSERT_EQ(Run("frames --in " + Quote(in) + " --out " + Quote(out), &output), 0) << output;
  EXPECT_NE(output.find("3 frames read, 1 rejected"), std::string::npos) << output;
  EXPECT_NE(output.find("10 rows"), std::string::npos) << output;
  // Checked as text: frames carry no ground truth, so the truth columns are empty.
  const std::string csv = testing::ReadFile(out);
  EXPECT_EQ(csv.rfind(core::kMeasurementCsvHeader, 0), 0u) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 11) << csv;  // header + 10 rows
  EXPECT_NE(csv.find("\n0.100,0,1.500,-80.5,-90.0,9.5,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n0.400,1,2.500,-80.5,-89.0,8.5,"), std::string::npos) << csv;
}

TEST_F(FramesCommand, PureGarbageExitsTwoWithOneLineCarryingTheSkipCountAndWritesNothing) {
  const std::string in = dir_ + "/garbage.bin", out = dir_ + "/garbage.csv";
  testing::WriteFile(in, Garbage(9, 5000));
  std::string output;
  ASSERT_EQ(Run("frames --in " + Quote(in) + " --out " + Quote(out), &output), 2) << output;
  EXPECT_EQ(output, "uwbsim: error: " + in + ": no intact NodeFrame2 frame with a range (0 frames read, 0 rejected (0 bad "
                    "length, 0 bad checksum, 0 truncated), 5000 of 5000 bytes skipped), expected at least one\n");
  EXPECT_FALSE(testing::FileExists(out));
}

// Table: bad input and a piece of the one-line error it must give, with exit code 2.
TEST_F(FramesCommand, BadInputExitsTwoWithOneClearLine) {
  testing::WriteFile(dir_ + "/empty.bin", "");
  testing::WriteFile(dir_ + "/ok.bin", core::EncodeNodeFrame2(Frame(1, 1)));
  testing::WriteFile(dir_ + "/ok.bin.anchors.yaml", "anchors:\n  - {id: 0, p_WA: [1, 2]}\n");
  struct Row {
    std::string args;
    std::string message;
  };
  const Row rows[] = {
      {"frames --in " + Quote(dir_ + "/empty.bin"), dir_ + "/empty.bin: empty file"},
      {"frames --in " + Quote(dir_ + "/missing.bin"), dir_ + "/missing.bin: cannot open"},
      {"frames --in " + Quote(dir_ + "/ok.bin"), "ok.bin.anchors.yaml:2"},
      {"frames", "--in is required"},
  };
  for (const Row& row : rows) {
    std::string output;
    EXPECT_EQ(Run(row.args, &output), 2) << row.args << "\n" << output;
    EXPECT_NE(output.find(row.message), std::string::npos) << "expected '" << row.message << "' in: " << output;
  }
}

}  // namespace
}  // namespace uwb
