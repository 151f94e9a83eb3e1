// `uwbsim experiment` end to end: 3 shards through GNU parallel merge to the unsharded summary bytes,
// refused configs and flags exit 2 with one line and nothing written, and a SIGKILLed run leaves complete
// files only while --resume finishes it with the same summary.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/testing/testing.h"

namespace uwb {
namespace {

using testing::ReadFile;
using testing::ShellQuote;

// 4 jobs (baseline-t, model-office-all, model-office-no_std, model-lobby-all), 20 s recordings.
constexpr const char* kConfig =
    "profiles:\n"
    "  tiny: {train_duration_s: 20, test_duration_s: 20, hidden: 1x8, epochs: 2}\n"
    "training:\n"
    "  office: {scene: office, los: train_los, nlos: train_nlos}\n"
    "  lobby: {scene: lobby, los: train_los, nlos: train_nlos}\n"
    "feature_sets:\n"
    "  all: {features: [rx, fp, rssd, std]}\n"
    "  no_std: {features: [rx, fp, rssd]}\n"
    "tests: {t: {scene: corridor, layout: '5', trajectory: test}}\n"
    "tables:\n"
    "  - {id: A, training: office, feature_sets: [all, no_std], tests: [t]}\n"
    "  - {id: B, training: lobby, feature_sets: [all], tests: [t]}\n";

class ExperimentCli : public testing::UwbsimCliTest {
 protected:
  std::string Config(const std::string& text) {
    const std::string path = dir_ + "/experiment.yaml";
    testing::WriteFile(path, text);
    return path;
  }
  std::string Common(const std::string& config) { return " --quiet --config " + config + " --profile tiny"; }
};

TEST_F(ExperimentCli, ThreeShardsThroughGnuParallelMergeToTheUnshardedSummary) {
  std::string out;
  if (testing::RunCommand("command -v parallel", &out) != 0) {
    if (testing::RunningUnderCi()) GTEST_FAIL() << "GNU parallel is not installed (scripts/setup.sh installs it)";
    GTEST_SKIP() << "GNU parallel is not installed: sharding through it NOT checked";
  }
  const std::string config = Config(kConfig);
  ASSERT_EQ(Run("experiment" + Common(config) + " --out " + dir_ + "/whole", &out), 0) << out;
  const std::string command = "parallel --will-cite --halt now,fail=1 -j 3 " + ShellQuote(bin_) + " experiment" +
                              Common(ShellQuote(config)) + " --out " + ShellQuote(dir_) + "/part{} --shard {}/3 ::: 1 2 3";
  ASSERT_EQ(testing::RunCommand(command, &out), 0) << out;
  EXPECT_TRUE(testing::FileExists(dir_ + "/part2/partial-2-of-3.json"));
  EXPECT_FALSE(testing::FileExists(dir_ + "/part2/summary.json"));
  ASSERT_EQ(Run("merge " + dir_ + "/part1 " + dir_ + "/part2 " + dir_ + "/part3 --out " + dir_ + "/merged", &out), 0)
      << out;
  EXPECT_EQ(ReadFile(dir_ + "/merged/summary.json"), ReadFile(dir_ + "/whole/summary.json"));
  const nlohmann::json s = nlohmann::json::parse(ReadFile(dir_ + "/merged/summary.json"));
  EXPECT_EQ(s["tables"].size(), 2u);
  EXPECT_EQ(Run("merge " + dir_ + "/part1 " + dir_ + "/part3 --out " + dir_ + "/m2 2>&1", &out), 2);
  EXPECT_NE(out.find("shard(s) 2 of 3 missing"), std::string::npos) << out;
}

struct BadInput {
  const char* name;
  const char* config;  // empty: kConfig
  const char* args;
  const char* expected;  // in the one stderr line; CONFIG stands for the config's path
};

class ExperimentCliRefuses : public ExperimentCli, public ::testing::WithParamInterface<BadInput> {};

TEST_P(ExperimentCliRefuses, Exit2OneLineNothingWritten) {
  const std::string config = Config(*GetParam().config ? GetParam().config : kConfig);
  std::string out;
  const std::string args = GetParam().args;
  const std::string config_flag = args.find("--config") == std::string::npos ? " --config " + config : "";
  EXPECT_EQ(Run("experiment" + config_flag + " --out " + dir_ + "/out " + args + " 2>&1", &out), 2);
  std::string expected = GetParam().expected;
  const size_t at = expected.find("CONFIG");
  if (at != std::string::npos) expected.replace(at, 6, config);
  EXPECT_NE(out.find(expected), std::string::npos) << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1) << "one line: " << out;
  EXPECT_FALSE(testing::FileExists(dir_ + "/out"));
}

INSTANTIATE_TEST_SUITE_P(
    Table, ExperimentCliRefuses,
    ::testing::Values(
        BadInput{"UnknownKey", "seeds: 3\n", "", "CONFIG:1: unknown key 'seeds' in the top level"},
        BadInput{"UnknownProfile", "", "--profile fast", "no profile 'fast'"},
        BadInput{"NoSuchLayout",
                 "profiles: {tiny: {epochs: 1}}\n"
                 "training: {office: {scene: office, los: train_los, nlos: train_nlos}}\n"
                 "feature_sets: {all: {features: [rx]}}\n"
                 "tests: {t: {scene: corridor, layout: '7'}}\n"
                 "tables: [{id: A, training: office, feature_sets: [all], tests: [t]}]\n",
                 "--profile tiny", "CONFIG:4: tests.t.layout: "},
        BadInput{"UnknownRunsFormat", "runs_format: xml\n", "", "CONFIG:1: runs_format: expected csv or mcap, got 'xml'"},
        BadInput{"UnknownFormatFlag", "", "--profile tiny --format xml", "--format: expected csv or mcap, got 'xml'"},
        BadInput{"BadShard", "", "--profile tiny --shard 4/3", "--shard: expected K/N with 1 <= K <= N"},
        BadInput{"BadSeed", "", "--profile tiny --seed -1", "--seed: expected a decimal integer in [0, 18446744073709551615], got '-1'"},
        BadInput{"MissingConfig", "", "--profile tiny --config /nonexistent/x.yaml", "/nonexistent/x.yaml: cannot open"}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return info.param.name; });

TEST_F(ExperimentCli, AKilledRunLeavesCompleteFilesAndResumeFinishesIt) {
  // 60 s recordings: the kill lands once the first job is complete, while the next generates its data.
  std::string text = kConfig;
  text.replace(text.find("train_duration_s: 20"), 20, "train_duration_s: 60");
  const std::string config = Config(text);
  const std::string killed = dir_ + "/killed";
  const std::string first = killed + "/jobs/baseline-t.json";
  const std::string script = ShellQuote(bin_) + " experiment" + Common(ShellQuote(config)) + " --out " +
                             ShellQuote(killed) + " & pid=$!; while [ ! -e " + ShellQuote(first) +
                             " ]; do sleep 0.005; done; kill -9 $pid; wait $pid; echo status $?";
  std::string out;
  testing::RunCommand(script, &out);
  EXPECT_NE(out.find("status 137"), std::string::npos) << "killed by SIGKILL: " << out;
  EXPECT_FALSE(testing::FileExists(killed + "/summary.json"));
  EXPECT_FALSE(testing::FileExists(killed + "/report.md"));
  for (const auto& e : std::filesystem::recursive_directory_iterator(killed)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || name[0] == '.') continue;
    if (e.path().extension() == ".json") {
      EXPECT_NO_THROW(nlohmann::json::parse(ReadFile(e.path().string()))) << name << " is complete";
    } else if (e.path().extension() == ".csv") {
      EXPECT_EQ(ReadFile(e.path().string()).back(), '\n') << name;
    }
  }
  ASSERT_EQ(Run("experiment" + Common(config) + " --out " + killed + " --resume 2>&1", &out), 0) << out;
  EXPECT_NE(out.find("kept"), std::string::npos) << out;
  ASSERT_EQ(Run("experiment" + Common(config) + " --out " + dir_ + "/whole", &out), 0) << out;
  EXPECT_EQ(ReadFile(killed + "/summary.json"), ReadFile(dir_ + "/whole/summary.json"));
  for (const auto& e : std::filesystem::recursive_directory_iterator(killed)) {
    EXPECT_FALSE(e.path().filename().string().find(".tmp.") != std::string::npos) << "temporary left: " << e.path();
  }
}

TEST_F(ExperimentCli, ResumeRefusesOtherSettingsAndTrainsAgainADamagedModel) {
  const std::string config = Config(kConfig);
  const std::string dir = dir_ + "/exp";
  std::string out;
  ASSERT_EQ(Run("experiment" + Common(config) + " --out " + dir, &out), 0) << out;
  const std::string summary = ReadFile(dir + "/summary.json");
  // Another seed into the same folder would recompute every job in place.
  EXPECT_EQ(Run("experiment" + Common(config) + " --out " + dir + " --resume --seed 5", &out), 2) << out;
  EXPECT_NE(out.find(dir + "/jobs/baseline-t.json: was written with other settings (experiment fingerprint"),
            std::string::npos) << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1) << "one line: " << out;
  EXPECT_EQ(ReadFile(dir + "/summary.json"), summary);
  // A model with one byte changed (its CRC fails): the jobs using it run again and train it again.
  const std::string model = dir + "/models/office-all.uwbmodel";
  const std::string good = ReadFile(model);
  std::string bad = good;
  bad[bad.size() / 2] = static_cast<char>(bad[bad.size() / 2] ^ 0x10);
  testing::WriteFile(model, bad);
  ASSERT_EQ(Run("experiment --config " + config + " --profile tiny --out " + dir + " --resume 2>&1", &out), 0) << out;
  EXPECT_NE(out.find(model + " is missing or not the size and SHA-256 its record holds"), std::string::npos) << out;
  EXPECT_EQ(ReadFile(model), good);
  EXPECT_EQ(ReadFile(dir + "/summary.json"), summary);
}

}  // namespace
}  // namespace uwb
