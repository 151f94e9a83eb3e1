// `uwbsim dataset` and `uwbsim merge` end to end: 3 shards through GNU parallel merge to the unsharded
// bytes, refused recipes exit 2 naming file:line and key with nothing written, a SIGKILLed run leaves
// complete files only and --resume finishes it, and `train --data DIR` reads a dataset folder.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "core/atomic_file.h"
#include "core/measurement_csv.h"
#include "tests/testing/testing.h"

namespace uwb {
namespace {

using testing::ReadFile;
using testing::ShellQuote;

class DatasetCli : public testing::UwbsimCliTest {
 protected:
  std::string Recipe(const std::string& text) {
    const std::string path = dir_ + "/recipe.yaml";
    testing::WriteFile(path, text);
    return path;
  }
  std::map<std::string, std::string> Files(const std::string& dir) {
    std::map<std::string, std::string> files;
    for (const std::string& name : testing::ListDir(dir)) files[name] = ReadFile(dir + "/" + name);
    return files;
  }
};

// 5 runs, so that 3 shards get 2, 2 and 1.
constexpr const char* kRecipe =
    "defaults: {duration_s: 3}\n"
    "runs:\n"
    "  - {scene: office, trajectories: [train_los, train_nlos], seeds: [1, 2]}\n"
    "  - {scene: corridor, layouts: ['5'], seeds: 4, set: {nlos_bias_scale: [0.8, 1.2]}}\n";

TEST_F(DatasetCli, ThreeShardsThroughGnuParallelMergeToTheUnshardedBytes) {
  std::string out;
  if (testing::RunCommand("command -v parallel", &out) != 0) {
    if (testing::RunningUnderCi()) GTEST_FAIL() << "GNU parallel is not installed (scripts/setup.sh installs it)";
    GTEST_SKIP() << "GNU parallel is not installed (scripts/setup.sh installs it): sharding through it NOT checked";
  }
  const std::string recipe = Recipe(kRecipe);
  // The whole run casts on 3 threads, the shards on one each: the files do not depend on it.
  ASSERT_EQ(Run("dataset --quiet --jobs 3 --recipe " + recipe + " --out " + dir_ + "/whole", &out), 0) << out;
  const std::string command = "parallel --will-cite --halt now,fail=1 -j 3 " + ShellQuote(bin_) +
                              " dataset --quiet --jobs 1 --recipe " + ShellQuote(recipe) + " --out " + ShellQuote(dir_) +
                              "/part{} --shard {}/3 ::: 1 2 3";
  ASSERT_EQ(testing::RunCommand(command, &out), 0) << out;
  EXPECT_EQ(testing::ListDir(dir_ + "/part3").size(), 3u) << "1 run + its sidecar + partial-3-of-3.json";
  ASSERT_EQ(Run("merge " + dir_ + "/part1 " + dir_ + "/part2 " + dir_ + "/part3 --out " + dir_ + "/merged", &out), 0)
      << out;
  const auto whole = Files(dir_ + "/whole");
  EXPECT_EQ(whole.size(), 11u);  // 5 CSVs, 5 sidecars, manifest.json
  EXPECT_EQ(Files(dir_ + "/merged"), whole);
  // A missing shard is refused.
  EXPECT_EQ(Run("merge " + dir_ + "/part1 " + dir_ + "/part3 --out " + dir_ + "/m2", &out), 2);
  EXPECT_NE(out.find("shard 2/3 is missing"), std::string::npos) << out;
}

struct BadInput {
  const char* name;
  const char* recipe;
  const char* extra_args;
  const char* expected;  // in the one stderr line
};

class DatasetCliRefuses : public DatasetCli, public ::testing::WithParamInterface<BadInput> {};

TEST_P(DatasetCliRefuses, Exit2OneLineNothingWritten) {
  const std::string recipe = Recipe(GetParam().recipe);
  std::string out;
  EXPECT_EQ(Run("dataset --recipe " + recipe + " --out " + dir_ + "/out " + GetParam().extra_args + " 2>&1", &out), 2);
  std::string expected = GetParam().expected;
  const size_t at = expected.find("RECIPE");
  if (at != std::string::npos) expected.replace(at, 6, recipe);
  EXPECT_NE(out.find(expected), std::string::npos) << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1) << "one line: " << out;
  EXPECT_FALSE(testing::FileExists(dir_ + "/out"));
}

INSTANTIATE_TEST_SUITE_P(
    Table, DatasetCliRefuses,
    ::testing::Values(
        BadInput{"UnknownKey", "runs:\n  - scene: office\n    seed: 3\n", "", "RECIPE:3: unknown key 'seed' in runs[0]"},
        BadInput{"NoSuchScene", "runs:\n  - scene: office\n  - scene: warehouse\n", "",
                 "RECIPE:3: runs[1].scene: 'warehouse': "},
        BadInput{"ReversedSeeds", "runs:\n  - {scene: office, seeds: [5, 1]}\n", "",
                 "RECIPE:2: runs[0].seeds: expected [first, last] with first <= last"},
        BadInput{"ReversedRange", "defaults:\n  duration_s: [30, 10]\nruns: [{scene: office}]\n", "",
                 "RECIPE:2: defaults.duration_s: expected a range [min, max] with min <= max"},
        BadInput{"EmptyRange", "runs:\n  - {scene: office, rate_hz: []}\n", "", "RECIPE:2: runs[0].rate_hz: expected"},
        BadInput{"UnknownFormat", "format: xml\nruns: [{scene: office}]\n", "",
                 "RECIPE:1: format: expected csv or mcap, got 'xml'"},
        BadInput{"UnknownFormatFlag", "runs: [{scene: office}]\n", "--format xml", "--format: expected csv or mcap, got 'xml'"},
        BadInput{"BadBagTopic", "runs: [{scene: office}]\n", "--format mcap --truth-topic /tf_static",
                 "mcap.ground-truth topic: '/tf_static' is already another topic of the bag"},
        BadInput{"BadShard", "runs: [{scene: office}]\n", "--shard 4/3", "--shard: expected K/N with 1 <= K <= N"},
        BadInput{"ShardNotANumber", "runs: [{scene: office}]\n", "--shard one/3", "--shard: expected K/N"},
        BadInput{"TooManyJobs", "runs: [{scene: office}]\n", "--jobs 65", "--jobs: expected an integer in [0, 64], got '65'"}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return info.param.name; });

TEST_F(DatasetCli, AKilledRunLeavesCompleteFilesAndResumeFinishesIt) {
  // 6 runs of 300 s: long enough that the kill lands mid-way.
  const std::string recipe = Recipe("defaults: {duration_s: 300}\nruns:\n  - {scene: office, seeds: [1, 6]}\n");
  const std::string killed = dir_ + "/killed";
  const std::string first_sidecar = killed + "/run-0000-office-default-test-s1.csv.meta.json";
  const std::string script = ShellQuote(bin_) + " dataset --quiet --recipe " + ShellQuote(recipe) + " --out " +
                             ShellQuote(killed) + " & pid=$!; while [ ! -e " + ShellQuote(first_sidecar) +
                             " ]; do sleep 0.005; done; kill -9 $pid; wait $pid; echo status $?";
  std::string out;
  testing::RunCommand(script, &out);
  EXPECT_NE(out.find("status 137"), std::string::npos) << "killed by SIGKILL: " << out;
  EXPECT_FALSE(testing::FileExists(killed + "/manifest.json"));
  int csvs = 0;
  for (const std::string& name : testing::ListDir(killed)) {
    if (name[0] == '.' || name.size() < 4 || name.substr(name.size() - 4) != ".csv") continue;
    ++csvs;
    const std::string text = ReadFile(killed + "/" + name);
    EXPECT_EQ(text.back(), '\n') << name;
    EXPECT_NO_THROW(core::ReadMeasurementCsv(killed + "/" + name)) << name << " is complete";
  }
  EXPECT_GE(csvs, 1);
  EXPECT_LT(csvs, 6);
  EXPECT_EQ(Run("dataset --quiet --recipe " + recipe + " --out " + killed, &out), 2) << "not empty: needs --resume";
  EXPECT_NE(out.find("is not empty"), std::string::npos) << out;
  // A killed run's temporary under this host's name and a process that is gone (whether the kill also left
  // one of its own depends on where it landed): --resume removes them with the documented line.
  testing::WriteFile(killed + "/.run-0005-office-default-test-s6.csv.tmp." + core::TemporaryHostName() +
                         ".2147483646.0", "half");
  int stale = 0;
  for (const std::string& name : testing::ListDir(killed)) stale += core::IsStaleTemporaryName(name);
  ASSERT_EQ(Run("dataset --recipe " + recipe + " --out " + killed + " --resume", &out), 0) << out;
  EXPECT_NE(out.find("complete, kept"), std::string::npos) << out;
  EXPECT_NE(out.find("removed " + std::to_string(stale) + " stale temp file" + (stale == 1 ? "" : "s") +
                     " of killed runs in " + killed + "\n"),
            std::string::npos) << out;
  ASSERT_EQ(Run("dataset --quiet --recipe " + recipe + " --out " + dir_ + "/whole", &out), 0) << out;
  EXPECT_EQ(Files(killed), Files(dir_ + "/whole")) << "no temporaries left, every file as an unkilled run writes it";
}

TEST_F(DatasetCli, ResumeGeneratesAgainRunsDamagedUnderTheirFinalNames) {
  const std::string recipe = Recipe(kRecipe);
  std::string out;
  ASSERT_EQ(Run("dataset --quiet --recipe " + recipe + " --out " + dir_ + "/whole", &out), 0) << out;
  const auto whole = Files(dir_ + "/whole");
  ASSERT_EQ(Run("dataset --quiet --recipe " + recipe + " --out " + dir_ + "/ds", &out), 0) << out;
  const std::string truncated = dir_ + "/ds/run-0000-office-default-train_los-s1.csv";
  const std::string altered = dir_ + "/ds/run-0004-corridor-5-test-s4.csv";
  const std::string text = ReadFile(truncated);
  testing::WriteFile(truncated, text.substr(0, text.size() - 100));  // a whole row and more lost
  testing::ChangeOneDigit(altered);
  ASSERT_EQ(Run("dataset --recipe " + recipe + " --out " + dir_ + "/ds --resume", &out), 0) << out;
  EXPECT_NE(out.find("run-0000-office-default-train_los-s1.csv is not the size and SHA-256 its sidecar records"),
            std::string::npos) << out;
  EXPECT_NE(out.find("run-0004-corridor-5-test-s4.csv is not the size and SHA-256 its sidecar records"),
            std::string::npos) << out;
  EXPECT_EQ(Files(dir_ + "/ds"), whole) << "the damaged runs generated again, the manifest as a whole run writes it";
  // The manifest vouches for every run by its SHA-256 too.
  EXPECT_NE(whole.at("manifest.json").find("\"sha256\": \""), std::string::npos);
  EXPECT_NE(whole.at("manifest.json").find("\"meta_sha256\": \""), std::string::npos);
  EXPECT_NE(whole.at("run-0000-office-default-train_los-s1.csv.meta.json").find("\"data_sha256\": \""),
            std::string::npos);
}

TEST_F(DatasetCli, ResumeRefusesAFolderOfOtherShardsOrAnotherRecipe) {
  const std::string recipe = Recipe(kRecipe);
  std::string out;
  ASSERT_EQ(Run("dataset --quiet --recipe " + recipe + " --out " + dir_ + "/ds", &out), 0) << out;
  const auto before = Files(dir_ + "/ds");
  // A complete folder resumed as one shard would get a partial manifest and keep the other shards' runs.
  EXPECT_EQ(Run("dataset --quiet --recipe " + recipe + " --out " + dir_ + "/ds --resume --shard 1/2", &out), 2) << out;
  EXPECT_NE(out.find(dir_ + "/ds/manifest.json: was written by a run of the whole recipe, this one is of shard 1/2"),
            std::string::npos) << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1) << "one line: " << out;
  // A killed run (no manifest yet) resumed as another shard: another shard's run is in the folder.
  std::remove((dir_ + "/ds/manifest.json").c_str());
  EXPECT_EQ(Run("dataset --quiet --recipe " + recipe + " --out " + dir_ + "/ds --resume --shard 2/2", &out), 2) << out;
  EXPECT_NE(out.find(dir_ + "/ds/run-0000-office-default-train_los-s1.csv: is run 0, which shard 2/2 does not hold"),
            std::string::npos) << out;
  // ... or with another recipe: its runs' sidecars describe other runs, or its file names are others.
  const std::string other = dir_ + "/other.yaml";
  std::string text = kRecipe;
  testing::WriteFile(other, text.replace(text.find("duration_s: 3"), 13, "duration_s: 4"));
  EXPECT_EQ(Run("dataset --quiet --recipe " + other + " --out " + dir_ + "/ds --resume", &out), 2) << out;
  EXPECT_NE(out.find(dir_ + "/ds/run-0000-office-default-train_los-s1.csv.meta.json: describes another run"),
            std::string::npos) << out;
  text = kRecipe;
  testing::WriteFile(other, text.replace(text.find("seeds: [1, 2]"), 13, "seeds: [5, 6]"));
  EXPECT_EQ(Run("dataset --quiet --recipe " + other + " --out " + dir_ + "/ds --resume", &out), 2) << out;
  EXPECT_NE(out.find(dir_ + "/ds/run-0000-office-default-train_los-s1.csv: is not a run of this recipe"),
            std::string::npos) << out;
  auto after = Files(dir_ + "/ds");
  after["manifest.json"] = before.at("manifest.json");
  EXPECT_EQ(after, before) << "nothing recomputed in place";
}

TEST_F(DatasetCli, MergeChecksContentsAndAFailedMergeLeavesNothing) {
  const std::string recipe = Recipe(kRecipe);
  std::string out;
  for (int k = 1; k <= 2; ++k) {
    ASSERT_EQ(Run("dataset --quiet --recipe " + recipe + " --out " + dir_ + "/part" + std::to_string(k) + " --shard " +
                      std::to_string(k) + "/2", &out), 0) << out;
  }
  const std::string parts = dir_ + "/part1 " + dir_ + "/part2";
  const std::string run = dir_ + "/part2/run-0001-office-default-train_los-s2.csv";
  const std::string good = ReadFile(run);
  testing::ChangeOneDigit(run);  // same size: the old size check passed it
  EXPECT_EQ(Run("merge " + parts + " --out " + dir_ + "/merged", &out), 2) << out;
  EXPECT_NE(out.find(run + ": is missing or not the size (" + std::to_string(good.size()) + " bytes) and SHA-256 that " +
                     dir_ + "/part2/partial-2-of-2.json records"), std::string::npos) << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1) << "one line: " << out;
  EXPECT_FALSE(testing::FileExists(dir_ + "/merged")) << "a failed merge leaves nothing";
  const auto part1 = Files(dir_ + "/part1");
  EXPECT_EQ(Run("merge " + parts + " --out " + dir_ + "/part1", &out), 2) << out;
  EXPECT_EQ(Files(dir_ + "/part1"), part1) << "merged into an input: the input as it was";
  // A damaged sidecar is found too.
  testing::WriteFile(run, good);
  std::string sidecar = ReadFile(run + ".meta.json");
  ASSERT_NE(sidecar.find("\"tag_link\": \"uwb_tag\""), std::string::npos) << sidecar;
  sidecar.replace(sidecar.find("\"uwb_tag\""), 9, "\"uwb_tah\"");  // a field resume's plan check does not cover
  testing::WriteFile(run + ".meta.json", sidecar);
  EXPECT_EQ(Run("merge " + parts + " --out " + dir_ + "/merged", &out), 2) << out;
  EXPECT_NE(out.find(run + ".meta.json: is missing or not the SHA-256 that"), std::string::npos) << out;
  // What a merge killed mid-copy leaves (some run files of these partials) does not stop the next one.
  ASSERT_EQ(testing::RunCommand("mkdir " + dir_ + "/killed && cp " + dir_ + "/part1/run-0000-* " + dir_ + "/killed/", &out),
            0) << out;
  EXPECT_EQ(Run("merge " + parts + " --out " + dir_ + "/killed", &out), 2) << out;
  EXPECT_NE(out.find(run + ".meta.json: is missing or not the SHA-256 that"), std::string::npos) << out;
  // Repaired, the same merge runs (nothing of the failed one is in the way).
  ASSERT_EQ(Run("dataset --quiet --recipe " + recipe + " --out " + dir_ + "/part2 --shard 2/2 --resume", &out), 0) << out;
  ASSERT_EQ(Run("merge " + parts + " --out " + dir_ + "/part1", &out), 0) << out;
  ASSERT_EQ(Run("dataset --quiet --recipe " + recipe + " --out " + dir_ + "/whole", &out), 0) << out;
  EXPECT_EQ(Files(dir_ + "/part1"), Files(dir_ + "/whole")) << "merged in place: exactly the whole run's files";
  for (int k = 1; k <= 2; ++k) {
    ASSERT_EQ(Run("dataset --quiet --recipe " + recipe + " --out " + dir_ + "/again" + std::to_string(k) + " --shard " +
                      std::to_string(k) + "/2", &out), 0) << out;
  }
  ASSERT_EQ(Run("merge " + dir_ + "/again1 " + dir_ + "/again2 --out " + dir_ + "/killed", &out), 0) << out;
  EXPECT_EQ(Files(dir_ + "/killed"), Files(dir_ + "/whole")) << "a killed merge's folder merged into again";
  // A folder holding anything else is another dataset's: refused.
  ASSERT_EQ(testing::RunCommand("mkdir " + dir_ + "/other && echo x > " + dir_ + "/other/notes.txt", &out), 0) << out;
  EXPECT_EQ(Run("merge " + dir_ + "/again1 " + dir_ + "/again2 --out " + dir_ + "/other", &out), 2) << out;
  EXPECT_NE(out.find("is not empty"), std::string::npos) << out;
}

TEST_F(DatasetCli, TrainReadsADatasetFolderOrItsManifest) {
  const std::string recipe = Recipe("defaults: {duration_s: 4}\nruns:\n  - {scene: office, trajectories: [train_los, train_nlos]}\n");
  std::string out;
  ASSERT_EQ(Run("dataset --quiet --recipe " + recipe + " --out " + dir_ + "/ds", &out), 0) << out;
  const std::string common = " --features rx,fp,rssd,std --hidden 8 --epochs 1 --seed 3";
  ASSERT_EQ(Run("train --data " + dir_ + "/ds" + common + " --out " + dir_ + "/a.uwbmodel", &out), 0) << out;
  EXPECT_NE(out.find("from 2 file(s)"), std::string::npos) << out;
  ASSERT_EQ(Run("train --data " + dir_ + "/ds/manifest.json" + common + " --out " + dir_ + "/b.uwbmodel", &out), 0)
      << out;
  const std::string files = dir_ + "/ds/run-0000-office-default-train_los-s1.csv," + dir_ +
                            "/ds/run-0001-office-default-train_nlos-s1.csv";
  ASSERT_EQ(Run("train --data " + files + common + " --out " + dir_ + "/c.uwbmodel", &out), 0) << out;
  EXPECT_EQ(ReadFile(dir_ + "/a.uwbmodel"), ReadFile(dir_ + "/c.uwbmodel"));
  EXPECT_EQ(ReadFile(dir_ + "/b.uwbmodel"), ReadFile(dir_ + "/c.uwbmodel"));
  EXPECT_EQ(Run("train --data " + dir_ + common + " --out " + dir_ + "/d.uwbmodel", &out), 2);
  EXPECT_NE(out.find("without manifest.json"), std::string::npos) << out;
}

TEST_F(DatasetCli, FormatMcapWritesBagsThatTrainReads) {
  const std::string recipe = Recipe("defaults: {duration_s: 4}\nruns:\n  - {scene: office, trajectories: [train_los, train_nlos]}\n");
  std::string out;
  ASSERT_EQ(Run("dataset --quiet --recipe " + recipe + " --out " + dir_ + "/ds --format mcap --nodeframe-topic /robot/uwb", &out), 0)
      << out;
  EXPECT_NE(out.find(dir_ + "/ds/manifest.json: 2 of 2 run(s)"), std::string::npos) << out;
  EXPECT_EQ(out.find(", 0 rows"), std::string::npos) << "rows counted from the bags on their own topic: " << out;
  ASSERT_TRUE(testing::FileExists(dir_ + "/ds/run-0001-office-default-train_nlos-s1.mcap"));
  EXPECT_FALSE(testing::FileExists(dir_ + "/ds/run-0001-office-default-train_nlos-s1.csv"));
  ASSERT_EQ(Run("bag-info " + dir_ + "/ds/run-0001-office-default-train_nlos-s1.mcap", &out), 0) << out;
  EXPECT_NE(out.find("/robot/uwb "), std::string::npos) << "the bag options reach every run: " << out;
  const std::string common = " --features rx,fp,rssd,std --hidden 8 --epochs 1 --seed 3";
  ASSERT_EQ(Run("train --data " + dir_ + "/ds" + common + " --out " + dir_ + "/a.uwbmodel", &out), 0) << out;
  EXPECT_NE(out.find("from 2 file(s)"), std::string::npos) << out;
}

TEST_F(DatasetCli, HelpDescribesShardsMergeAndResume) {
  std::string out;
  ASSERT_EQ(Run("dataset --help", &out), 0);
  for (const char* s : {"--recipe", "--shard", "--resume", "manifest.json", "uwbsim merge", "--format", "format: mcap",
                        "--mcap-compression", "--epoch-ns"}) {
    EXPECT_NE(out.find(s), std::string::npos) << s;
  }
  ASSERT_EQ(Run("merge --help", &out), 0);
  EXPECT_NE(out.find("partial-K-of-N.json"), std::string::npos) << out;
}

}  // namespace
}  // namespace uwb
