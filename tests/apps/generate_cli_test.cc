// `uwbsim generate` end to end: schema, determinism, atomic output, and exit code 2 on bad input.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include "io/linktrack_log.h"
#include "core/measurement_csv.h"
#include "tests/testing/testing.h"

namespace uwb {
namespace {

using GenerateCli = testing::UwbsimCliTest;

TEST_F(GenerateCli, WritesTheDocumentedSchemaAndSummary) {
  std::string out;
  ASSERT_EQ(Run("generate --scene office --duration 2 --out " + dir_ + "/a.csv", &out), 0) << out;
  EXPECT_NE(out.find("ticks 100"), std::string::npos) << out;
  EXPECT_NE(out.find("no signal"), std::string::npos) << out;
  const std::string text = testing::ReadFile(dir_ + "/a.csv");
  EXPECT_EQ(text.substr(0, text.find('\n')), core::kMeasurementCsvHeader);
  const core::MeasurementLog log = core::ReadMeasurementCsv(dir_ + "/a.csv");
  EXPECT_GT(log.measurements.size(), 100u);
  EXPECT_TRUE(log.columns.los && log.columns.tag_position && log.columns.range_std_m);
}

TEST_F(GenerateCli, SameSeedSameBytes) {
  ASSERT_EQ(Run("generate --scene corridor --anchors 5 --duration 3 --seed 11 --quiet --out " + dir_ + "/a.csv"), 0);
  ASSERT_EQ(Run("generate --scene corridor --anchors 5 --duration 3 --seed 11 --quiet --out " + dir_ + "/b.csv"), 0);
  ASSERT_EQ(Run("generate --scene corridor --anchors 5 --duration 3 --seed 12 --quiet --out " + dir_ + "/c.csv"), 0);
  EXPECT_EQ(testing::ReadFile(dir_ + "/a.csv"), testing::ReadFile(dir_ + "/b.csv"));
  EXPECT_NE(testing::ReadFile(dir_ + "/a.csv"), testing::ReadFile(dir_ + "/c.csv"));
}

TEST_F(GenerateCli, SetChangesTheBias) {
  ASSERT_EQ(Run("generate --scene office --trajectory train_nlos --duration 4 --quiet --out " + dir_ + "/a.csv"), 0);
  ASSERT_EQ(Run("generate --scene office --trajectory train_nlos --duration 4 --quiet --set nlos_bias_scale=3 "
                "--set material.concrete.relative_permittivity=9 --out " + dir_ + "/b.csv"), 0);
  auto mean_error = [](const std::string& path) {
    const core::MeasurementLog log = core::ReadMeasurementCsv(path);
    double sum = 0.0;
    for (size_t i = 0; i < log.measurements.size(); ++i) sum += log.measurements[i].range_m - log.truth[i].true_range_m;
    return sum / static_cast<double>(log.measurements.size());
  };
  EXPECT_GT(mean_error(dir_ + "/b.csv"), mean_error(dir_ + "/a.csv") + 0.05);
}

TEST_F(GenerateCli, LinkTrackFramesRoundTrip) {
  ASSERT_EQ(Run("generate --scene office --duration 2 --format linktrack --quiet --out " + dir_ + "/a.bin"), 0);
  ASSERT_EQ(Run("generate --scene office --duration 2 --quiet --out " + dir_ + "/a.csv"), 0);
  core::NodeFrame2StreamStats stats;
  const core::MeasurementLog frames = io::ReadLinkTrackLog(dir_ + "/a.bin", &stats);
  const core::MeasurementLog csv = core::ReadMeasurementCsv(dir_ + "/a.csv");
  ASSERT_EQ(frames.measurements.size(), csv.measurements.size());
  for (size_t i = 0; i < csv.measurements.size(); ++i) {
    EXPECT_NEAR(frames.measurements[i].range_m, csv.measurements[i].range_m, 1e-9);
    EXPECT_NEAR(frames.measurements[i].fp_rssi_dbm, csv.measurements[i].fp_rssi_dbm, 1e-9);
    EXPECT_EQ(frames.measurements[i].anchor_id, csv.measurements[i].anchor_id);
  }
  EXPECT_TRUE(testing::FileExists(dir_ + "/a.bin.anchors.yaml"));
}

struct BadArgs {
  const char* name;
  const char* args;
  const char* expected;
};

class GenerateCliBad : public GenerateCli, public ::testing::WithParamInterface<BadArgs> {};

TEST_P(GenerateCliBad, OneClearLineExitTwoAndNoOutput) {
  std::string out;
  const std::string target = dir_ + "/out.csv";
  EXPECT_EQ(Run(std::string("generate ") + GetParam().args + " --out " + target, &out), 2) << out;
  EXPECT_NE(out.find(GetParam().expected), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_FALSE(testing::FileExists(target));
}

INSTANTIATE_TEST_SUITE_P(
    Table, GenerateCliBad,
    ::testing::Values(BadArgs{"unknown_scene", "--scene atlantis", "atlantis: no such scene file"},
                      BadArgs{"unknown_trajectory", "--scene office --trajectory moonwalk", "trajectory 'moonwalk' not found"},
                      BadArgs{"unknown_layout", "--scene corridor --anchors 7", "anchor layout '7' not found"},
                      BadArgs{"unknown_set_key", "--scene office --set warp_factor=9", "warp_factor"},
                      BadArgs{"bad_set_value", "--scene office --set sigma_los_m=-1", "sigma_los_m"},
                      BadArgs{"bad_probability", "--scene office --set packet_loss_probability=1.5", "packet_loss_probability"},
                      BadArgs{"unknown_anchor_offset_id", "--scene office --set anchor_offset.99=0.1", "no anchor 99"},
                      BadArgs{"unknown_material", "--scene office --set material.cheese.relative_permittivity=2", "unknown material 'cheese'"},
                      BadArgs{"missing_tag_link", "--scene office --tag-link antenna", "no link named 'antenna'"},
                      BadArgs{"unknown_flag", "--scene office --frobnicate", "frobnicate"},
                      BadArgs{"bad_format", "--scene office --format xml", "expected csv or linktrack"},
                      BadArgs{"negative_duration", "--scene office --duration -3", "duration"}),
    [](const ::testing::TestParamInfo<BadArgs>& info) { return std::string(info.param.name); });

TEST_F(GenerateCli, BadSceneFileNamesFileAndField) {
  const std::string scene = dir_ + "/bad.yaml";
  std::string text = testing::ReadFile(testing::RepoPath("scenes/office.yaml"));
  text.replace(text.find("thickness: 0.2"), 14, "thickness: -0.2");
  testing::WriteFile(scene, text);
  std::string out;
  EXPECT_EQ(Run("generate --scene " + scene + " --out " + dir_ + "/o.csv", &out), 2);
  EXPECT_NE(out.find(scene), std::string::npos) << out;
  EXPECT_NE(out.find("walls[0].thickness: expected a positive number"), std::string::npos) << out;
}

TEST_F(GenerateCli, KilledRunLeavesNoFileUnderTheFinalName) {
  const std::string target = dir_ + "/long.csv";
  // A run of 10 simulated hours takes many seconds; kill it after a moment.
  std::string out;
  testing::RunCommand("timeout -s KILL 0.5 " + bin_ + " generate --scene corridor --duration 36000 --quiet --out " + target, &out);
  EXPECT_FALSE(testing::FileExists(target));
}

TEST_F(GenerateCli, HelpDescribesTheCommand) {
  std::string out;
  EXPECT_EQ(Run("generate --help", &out), 0);
  EXPECT_NE(out.find("--set"), std::string::npos);
  EXPECT_NE(out.find("--seed"), std::string::npos);
}

}  // namespace
}  // namespace uwb
