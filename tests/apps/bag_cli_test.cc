// ROS 2 bags end to end: `generate --format mcap`, `bag-info`, bags as --data / --in, and the damage rule
// (damage before any intact message: one line, exit 2, no output; after: exit 0, the intact messages
// used, one line counting what was skipped).
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>

#include "core/measurement_csv.h"
#include "tests/testing/testing.h"

namespace uwb {
namespace {

using BagCli = testing::UwbsimCliTest;

long Lines(const std::string& text) { return static_cast<long>(std::count(text.begin(), text.end(), '\n')); }

TEST_F(BagCli, ABagLocalizesToTheSameBytesAsTheCsvOfItsRun) {
  const std::string gen = "generate --scene corridor --anchors 5 --duration 10 --seed 4 --quiet ";
  ASSERT_EQ(Run(gen + "--out " + dir_ + "/run.csv"), 0);
  ASSERT_EQ(Run(gen + "--format mcap --out " + dir_ + "/run.mcap"), 0);
  ASSERT_EQ(Run("localize --data " + dir_ + "/run.csv --quiet --out " + dir_ + "/a.csv"), 0);
  std::string out;
  ASSERT_EQ(Run("localize --data " + dir_ + "/run.mcap --quiet --out " + dir_ + "/b.csv", &out), 0) << out;
  EXPECT_EQ(testing::ReadFile(dir_ + "/a.csv"), testing::ReadFile(dir_ + "/b.csv"));
  ASSERT_EQ(Run("frames --in " + dir_ + "/run.mcap --out " + dir_ + "/f.csv", &out), 0) << out;
  EXPECT_NE(out.find("with ground truth"), std::string::npos) << out;
  EXPECT_EQ(core::ReadMeasurementCsv(dir_ + "/f.csv").measurements.size(),
            core::ReadMeasurementCsv(dir_ + "/run.csv").measurements.size());
  ASSERT_EQ(Run("bag-info " + dir_ + "/run.mcap", &out), 0) << out;
  EXPECT_NE(out.find("/nlink_linktrack_nodeframe2    nlink_parser_ros2_interfaces/msg/LinktrackNodeframe2"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("     500 msgs"), std::string::npos) << "one NodeFrame2 per tick: " << out;
  EXPECT_NE(out.find("seed                   4"), std::string::npos) << out;
}

// bag-info prints times exactly (a double would round 1700000000.123456789 to ...123456716) and says how to
// move the default epoch (1970) to wall-clock time; a bag cut before its first message is refused.
TEST_F(BagCli, BagInfoTimesAreExactAndTheDefaultEpochIsExplained) {
  const std::string gen = "generate --scene office --duration 2 --seed 5 --quiet --format mcap ";
  ASSERT_EQ(Run(gen + "--out " + dir_ + "/zero.mcap"), 0);
  ASSERT_EQ(Run(gen + "--epoch-ns 1700000000123456789 --out " + dir_ + "/epoch.mcap"), 0);
  std::string out;
  ASSERT_EQ(Run("bag-info " + dir_ + "/zero.mcap", &out), 0) << out;
  EXPECT_NE(out.find("\nstart:     0.000000000 s\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\ntimes:     since the start of the run, not wall-clock time (uwbsim's default --epoch-ns 0); "
                     "for tools that compare stamps with the clock, generate with --epoch-ns $(date +%s%N)\n"),
            std::string::npos) << out;
  ASSERT_EQ(Run("bag-info " + dir_ + "/epoch.mcap", &out), 0) << out;
  EXPECT_NE(out.find("\nstart:     1700000000.123456789 s\n"), std::string::npos) << out;
  EXPECT_NE(out.find(" msgs  1700000000.123456789 .. 17000000"), std::string::npos) << out;
  EXPECT_EQ(out.find("\ntimes:"), std::string::npos) << out;
  // The bag up to its first chunk: the header and the metadata record, whole, then nothing.
  const std::string bytes = testing::ReadFile(dir_ + "/epoch.mcap");
  size_t at = 8;
  while (at + 9 <= bytes.size() && bytes[at] != 0x06) {
    uint64_t length = 0;
    for (int k = 7; k >= 0; --k) length = length << 8 | static_cast<unsigned char>(bytes[at + 1 + k]);
    at += 9 + length;
  }
  ASSERT_LT(at, bytes.size()) << "no chunk found";
  testing::WriteFile(dir_ + "/cut.mcap", bytes.substr(0, at));
  EXPECT_EQ(Run("bag-info " + dir_ + "/cut.mcap", &out), 2) << out;
  EXPECT_EQ(out.rfind("uwbsim: error: " + dir_ + "/cut.mcap: no intact MCAP message (read 0 messages in 0 chunks; "
                      "the file ends before its first message", 0), 0u) << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1) << "one line: " << out;
}

TEST_F(BagCli, SameSeedSameBagBytes) {
  const std::string gen = "generate --scene office --duration 3 --seed 9 --quiet --format mcap ";
  ASSERT_EQ(Run(gen + "--out " + dir_ + "/a.mcap"), 0);
  ASSERT_EQ(Run(gen + "--out " + dir_ + "/b.mcap"), 0);
  ASSERT_EQ(Run(gen + "--mcap-compression lz4 --out " + dir_ + "/c.mcap"), 0);
  EXPECT_EQ(testing::ReadFile(dir_ + "/a.mcap"), testing::ReadFile(dir_ + "/b.mcap"));
  EXPECT_NE(testing::ReadFile(dir_ + "/a.mcap"), testing::ReadFile(dir_ + "/c.mcap"));
}

TEST_F(BagCli, BadBagFlagsAreOneLineExitTwoAndNoOutput) {
  const struct {
    const char* flags;
    const char* expected;
  } rows[] = {
      {"--mcap-compression brotli", "--mcap-compression: expected zstd, lz4 or none"},
      {"--ros-msg-package Nlink-Parser", "ros_msg_package: expected a ROS 2 package name"},
      {"--nodeframe-topic uwb", "nodeframe topic: expected a ROS 2 topic name starting with '/'"},
      {"--labels-topic /uwb/ground_truth", "already another topic"},
      {"--epoch-ns -5", "--epoch-ns"},
      {"--epoch-ns 99999999999999999999", "--epoch-ns"},
      {"--linktrack-pos truth", "--linktrack-pos: expected nwls or zero"},
  };
  for (const auto& row : rows) {
    std::string out;
    EXPECT_EQ(Run("generate --scene office --duration 1 --format mcap " + std::string(row.flags) + " --out " + dir_ +
                      "/r.mcap",
                  &out),
              2)
        << row.flags << ": " << out;
    EXPECT_NE(out.find(row.expected), std::string::npos) << row.flags << ": " << out;
    EXPECT_EQ(Lines(out), 1) << row.flags << ": " << out;
    EXPECT_FALSE(testing::FileExists(dir_ + "/r.mcap")) << row.flags;
  }
}

// Each row damages a good bag (a 90 s run: several zstd chunks) and says what localize must do.
struct Damage {
  const char* name;
  std::function<std::string(const std::string&)> mutate;
  const char* extra_flags;
  int exit_code;
  const char* expected;  // in the error line (exit 2) or the note line (exit 0)
};

class BagDamageCli : public testing::UwbsimCliTest, public ::testing::WithParamInterface<Damage> {};

TEST_P(BagDamageCli, DamageBeforeAnyMessageIsExitTwoAfterIsCounted) {
  static std::string good;  // one run for every row
  if (good.empty()) {
    ASSERT_EQ(Run("generate --scene corridor --anchors 9 --duration 90 --seed 2 --quiet --format mcap --out " + dir_ +
                  "/good.mcap"),
              0);
    good = testing::ReadFile(dir_ + "/good.mcap");
  }
  const Damage& d = GetParam();
  const std::string bag = dir_ + "/damaged.mcap";
  testing::WriteFile(bag, d.mutate(good));
  std::string out;
  const int rc = Run("localize --data " + bag + " " + d.extra_flags + " --out " + dir_ + "/fixes.csv", &out);
  ASSERT_EQ(rc, d.exit_code) << out;
  EXPECT_NE(out.find(d.expected), std::string::npos) << out;
  if (d.exit_code == 2) {
    EXPECT_EQ(Lines(out), 1) << out;
    EXPECT_EQ(out.rfind("uwbsim: error: " + bag, 0), 0u) << out;
    EXPECT_FALSE(testing::FileExists(dir_ + "/fixes.csv"));
  } else {
    EXPECT_TRUE(testing::FileExists(dir_ + "/fixes.csv"));
  }
}

std::string Flip(std::string bytes, size_t at) {
  bytes[at] = static_cast<char>(bytes[at] ^ 0x5a);
  return bytes;
}

INSTANTIATE_TEST_SUITE_P(
    Table, BagDamageCli,
    ::testing::Values(
        Damage{"bad_magic", [](const std::string& b) { return Flip(b, 1); }, "", 2, "bad magic"},
        Damage{"header_cut", [](const std::string& b) { return b.substr(0, 14); }, "", 2, "byte 8"},
        Damage{"unknown_schema_on_topic", [](const std::string& b) { return b; }, "--topic /uwb/labels", 2,
               "is not a LinktrackNodeframe2"},
        Damage{"no_such_topic", [](const std::string& b) { return b; }, "--topic /robot/uwb", 2,
               "no topic /robot/uwb"},
        Damage{"truncated_tail", [](const std::string& b) { return b.substr(0, b.size() * 6 / 10); }, "", 0,
               "truncated tail"},
        Damage{"chunk_bad_crc", [](const std::string& b) { return Flip(b, b.size() * 2 / 3); }, "", 0, "skipped: 1 chunk"},
        Damage{"footer_missing", [](const std::string& b) { return b.substr(0, b.size() - 30); }, "", 0,
               "linear scan"}),
    [](const ::testing::TestParamInfo<Damage>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace uwb
