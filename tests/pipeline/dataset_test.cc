// pipeline::PlanDataset / Dataset / MergeDatasets: the plan's runs and draws, the manifest, same bytes for
// shards + merge and for a resumed run, and the recipes refused before anything is written.
#include "pipeline/dataset.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/recipe.h"
#include "io/run_metadata.h"
#include "tests/testing/testing.h"

namespace uwb::pipeline {
namespace {

using testing::ReadFile;

// 4 runs: office train_los/test x seeds 1..2, 3 s each.
constexpr const char* kRecipe =
    "defaults: {duration_s: 3, seeds: [1, 2]}\n"
    "runs:\n"
    "  - scene: office\n"
    "    trajectories: [train_los, train_nlos]\n";

std::string WriteRecipe(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/recipe.yaml";
  testing::WriteFile(path, text);
  return path;
}

// Options writing `recipe_text`'s dataset into dir/out.
DatasetOptions OptionsFor(const std::string& dir, const std::string& out, const std::string& recipe_text) {
  DatasetOptions o;
  o.recipe = WriteRecipe(dir, recipe_text);
  o.out = dir + "/" + out;
  return o;
}

// A table row's name for the test's name.
template <typename Row>
std::string RowName(const ::testing::TestParamInfo<Row>& info) {
  return info.param.name;
}

// Every file of a folder, name -> bytes.
std::map<std::string, std::string> Files(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const std::string& name : testing::ListDir(dir)) files[name] = ReadFile(dir + "/" + name);
  return files;
}

TEST(PlanDataset, ExpandsLayoutsTrajectoriesAndSeedsInOrderWithDeterministicNames) {
  const io::Recipe r = io::ParseRecipe(
      "runs:\n"
      "  - {scene: office, trajectories: [train_los, test], seeds: [3, 4]}\n"
      "  - {scene: corridor, layouts: ['5', '9']}\n",
      "r.yaml");
  const DatasetPlan plan = PlanDataset(r);
  ASSERT_EQ(plan.runs.size(), 6u);
  EXPECT_EQ(plan.runs[0].file, "run-0000-office-default-train_los-s3.csv");
  EXPECT_EQ(plan.runs[1].file, "run-0001-office-default-train_los-s4.csv");
  EXPECT_EQ(plan.runs[2].file, "run-0002-office-default-test-s3.csv");
  EXPECT_EQ(plan.runs[4].file, "run-0004-corridor-5-test-s1.csv");  // the scene's default trajectory
  EXPECT_EQ(plan.runs[5].generate.layout, "9");
  EXPECT_EQ(plan.runs[5].generate.rate_hz, 50.0);
  EXPECT_EQ(PlanDataset(r).fingerprint, plan.fingerprint);
  const io::Recipe other = io::ParseRecipe("runs:\n  - {scene: office, seeds: [3, 4]}\n", "r.yaml");
  EXPECT_NE(PlanDataset(other).fingerprint, plan.fingerprint);
}

TEST(PlanDataset, RangesAreDrawnPerRunWithinBoundsAndReproducibly) {
  const io::Recipe r = io::ParseRecipe(
      "runs:\n  - {scene: office, seeds: [1, 20], duration_s: [10, 20], set: {nlos_bias_scale: [0.5, 1.5]}}\n",
      "r.yaml");
  const DatasetPlan a = PlanDataset(r);
  const DatasetPlan b = PlanDataset(r);
  std::set<double> durations;
  for (size_t i = 0; i < a.runs.size(); ++i) {
    const GenerateOptions& g = a.runs[i].generate;
    EXPECT_GE(g.duration_s, 10.0);
    EXPECT_LE(g.duration_s, 20.0);
    ASSERT_EQ(g.sets.size(), 1u);
    const double bias = std::stod(g.sets[0].second);
    EXPECT_GE(bias, 0.5);
    EXPECT_LE(bias, 1.5);
    EXPECT_EQ(g.duration_s, b.runs[i].generate.duration_s);
    EXPECT_EQ(g.sets, b.runs[i].generate.sets);
    durations.insert(g.duration_s);
  }
  EXPECT_GT(durations.size(), 15u) << "draws differ between runs";
}

TEST(PlanDataset, RandomizeKeyReachesGenerateOptions) {
  const DatasetPlan plan =
      PlanDataset(io::ParseRecipe("runs:\n  - {scene: office, randomize: true}\n  - {scene: lobby}\n", "r.yaml"));
  ASSERT_EQ(plan.runs.size(), 2u);
  EXPECT_TRUE(plan.runs[0].generate.randomize);
  EXPECT_FALSE(plan.runs[1].generate.randomize);
}

struct BadPlan {
  const char* name;
  const char* yaml;
  const char* expected;
};

class PlanRefuses : public ::testing::TestWithParam<BadPlan> {};

TEST_P(PlanRefuses, NamingFileLineAndKey) {
  try {
    PlanDataset(io::ParseRecipe(GetParam().yaml, "r.yaml"));
    FAIL() << "accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().expected), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, PlanRefuses,
    ::testing::Values(BadPlan{"NoSuchScene", "runs:\n  - scene: offfice\n", "r.yaml:2: runs[0].scene: 'offfice': offfice: no such scene"},
                      BadPlan{"NoSuchLayout", "runs:\n  - {scene: corridor, layouts: ['7']}\n", "r.yaml:2: runs[0].layouts:"},
                      BadPlan{"NoSuchTrajectory", "runs:\n  - scene: office\n    trajectories: [tset]\n",
                              "r.yaml:3: runs[0].trajectories:"},
                      BadPlan{"UnknownSetKey", "runs:\n  - scene: office\n    set: {nlos_bias_scael: 2}\n",
                              "r.yaml:3: runs[0].set.nlos_bias_scael:"},
                      BadPlan{"SetRangeEndRefused", "runs:\n  - scene: office\n    set: {nlos_bias_scale: [1, -4]}\n",
                              "r.yaml:3: runs[0].set.nlos_bias_scale: expected a range"}),
    RowName<BadPlan>);

TEST(Dataset, WritesRunsSidecarsAndAManifestWithCounts) {
  const std::string dir = testing::MakeTempDir();
  DatasetOptions o;
  o.recipe = WriteRecipe(dir, kRecipe);
  o.out = dir + "/out";
  const DatasetReport report = Dataset(o);
  EXPECT_EQ(report.runs_planned, 4);
  EXPECT_EQ(report.runs_generated, 4);
  const auto files = Files(o.out);
  ASSERT_EQ(files.size(), 9u);  // 4 CSVs, 4 sidecars, the manifest
  const nlohmann::json m = nlohmann::json::parse(files.at("manifest.json"));
  EXPECT_EQ(m["format"], "uwbsim-dataset-manifest");
  EXPECT_EQ(m["uwbsim_version"], Version());
  ASSERT_EQ(m["runs"].size(), 4u);
  long rows = 0;
  for (const auto& r : m["runs"]) {
    const std::string file = r["file"];
    const RowCounts c = CountRows(o.out + "/" + file);
    EXPECT_EQ(r["rows"], c.rows);
    EXPECT_EQ(r["rows_by_class"]["los"].get<long>() + r["rows_by_class"]["nlos"].get<long>(), c.rows);
    EXPECT_EQ(r["rows_by_condition"]["nlos_soft"], c.nlos_soft);
    EXPECT_EQ(r["bytes"], files.at(file).size());
    EXPECT_EQ(r["parameters"]["duration_s"], 3.0);
    const io::RunMetadata meta = io::ReadRunMetadata(o.out + "/" + r["meta"].get<std::string>());
    EXPECT_EQ(meta.seed, r["seed"].get<unsigned long long>());
    EXPECT_EQ(meta.trajectory, r["trajectory"]);
    rows += c.rows;
  }
  EXPECT_EQ(m["totals"]["rows"], rows);
  EXPECT_GT(m["runs"][1]["rows_by_class"]["nlos"].get<long>() + m["runs"][2]["rows_by_class"]["nlos"].get<long>(), 0)
      << "train_nlos has NLOS rows";
  // Same recipe, same bytes.
  DatasetOptions again = o;
  again.out = dir + "/again";
  Dataset(again);
  EXPECT_EQ(Files(again.out), files);
}

// The tests every run format passes: a bag dataset shards, merges and resumes as a CSV one does.
struct FormatCase {
  const char* name;
  std::string recipe_head;  // the recipe's format line, if any
  std::string ext;          // the run files' extension
};

class DatasetFormats : public ::testing::TestWithParam<FormatCase> {};

TEST_P(DatasetFormats, ShardsMergeToTheUnshardedBytes) {
  const std::string dir = testing::MakeTempDir();
  const DatasetOptions whole = OptionsFor(dir, "whole", GetParam().recipe_head + kRecipe);
  Dataset(whole);
  MergeOptions merge;
  for (int k = 1; k <= 3; ++k) {
    DatasetOptions part = whole;
    part.out = dir + "/part" + std::to_string(k);
    part.shard = ParseShard(std::to_string(k) + "/3");
    const DatasetReport r = Dataset(part);
    EXPECT_EQ(r.runs_in_shard, k == 1 ? 2 : 1);  // round-robin: runs 0 and 3 in shard 1
    EXPECT_FALSE(testing::FileExists(part.out + "/manifest.json")) << "a partial output is never a dataset";
    merge.inputs.push_back(part.out);
  }
  merge.out = dir + "/merged";
  MergeDatasets(merge);
  EXPECT_EQ(Files(merge.out), Files(whole.out));
  // Merging into one of the inputs works too.
  MergeOptions in_place = merge;
  in_place.out = merge.inputs[0];
  MergeDatasets(in_place);
  EXPECT_EQ(ReadFile(in_place.out + "/manifest.json"), ReadFile(whole.out + "/manifest.json"));
  // A non-empty folder that is not an input is refused (nothing of another dataset is mixed in).
  MergeOptions onto = merge;
  onto.out = whole.out;
  EXPECT_THROW(MergeDatasets(onto), core::InputError);
}

TEST_P(DatasetFormats, ResumeFinishesAKilledRunWithTheSameBytes) {
  const std::string dir = testing::MakeTempDir();
  const DatasetOptions o = OptionsFor(dir, "whole", GetParam().recipe_head + kRecipe);
  const std::string ext = GetParam().ext;
  Dataset(o);
  const auto expected = Files(o.out);
  // What a kill leaves: no manifest, a run file whose sidecar was not written yet, a missing run, and a hidden
  // temporary of the run being written.
  DatasetOptions killed = o;
  killed.out = dir + "/killed";
  Dataset(killed);
  std::remove((killed.out + "/manifest.json").c_str());
  std::remove((killed.out + "/run-0001-office-default-train_los-s2." + ext + ".meta.json").c_str());
  std::remove((killed.out + "/run-0003-office-default-train_nlos-s2." + ext).c_str());
  std::remove((killed.out + "/run-0003-office-default-train_nlos-s2." + ext + ".meta.json").c_str());
  testing::WriteFile(killed.out + "/run-0001-office-default-train_los-s2." + ext, "t_s,range_m\n1,");  // not its bytes
  testing::WriteFile(killed.out + "/.run-0003-office-default-train_nlos-s2." + ext + ".tmp." + core::TemporaryHostName() +
                         ".999999999.0", "half");
  // Without resume the folder is refused.
  EXPECT_THROW(Dataset(killed), core::InputError);
  killed.resume = true;
  const DatasetReport r = Dataset(killed);
  EXPECT_EQ(r.runs_kept, 2);
  EXPECT_EQ(r.runs_generated, 2);
  EXPECT_EQ(Files(killed.out), expected);
}

INSTANTIATE_TEST_SUITE_P(Table, DatasetFormats,
                         ::testing::Values(FormatCase{"Csv", "", "csv"}, FormatCase{"Mcap", "format: mcap\n", "mcap"}),
                         RowName<FormatCase>);

TEST(Dataset, McapRunsAreTheCsvRunsAsBagsWithTheSameRowCounts) {
  const std::string dir = testing::MakeTempDir();
  const DatasetOptions csv = OptionsFor(dir, "csv", kRecipe);
  Dataset(csv);
  DatasetOptions mcap = csv;
  mcap.out = dir + "/mcap";
  mcap.format = DataFormat::kMcap;  // as dataset --format mcap, over the recipe's default csv
  const DatasetReport r = Dataset(mcap);
  const nlohmann::json a = nlohmann::json::parse(ReadFile(csv.out + "/manifest.json"));
  const nlohmann::json b = nlohmann::json::parse(ReadFile(mcap.out + "/manifest.json"));
  ASSERT_EQ(b["runs"].size(), 4u);
  EXPECT_EQ(b["runs"][0]["file"], "run-0000-office-default-train_los-s1.mcap");
  EXPECT_EQ(b["runs"][0]["meta"], "run-0000-office-default-train_los-s1.mcap.meta.json");
  for (size_t i = 0; i < 4; ++i) {
    const nlohmann::json& ra = a["runs"][i];
    const nlohmann::json& rb = b["runs"][i];
    EXPECT_GT(rb["rows"].get<long>(), 0);
    EXPECT_EQ(rb["rows"], ra["rows"]) << i;
    EXPECT_EQ(rb["rows_by_class"], ra["rows_by_class"]) << i;
    EXPECT_EQ(rb["rows_by_condition"], ra["rows_by_condition"]) << i;
    EXPECT_EQ(rb["bytes"], ReadFile(mcap.out + "/" + rb["file"].get<std::string>()).size());
    EXPECT_EQ(io::ReadRunMetadata(mcap.out + "/" + rb["meta"].get<std::string>()).data_format, "mcap");
  }
  EXPECT_EQ(b["totals"]["rows_by_condition"], a["totals"]["rows_by_condition"]);
  EXPECT_EQ(r.rows, a["totals"]["rows"].get<long>());
  EXPECT_NE(b["fingerprint"], a["fingerprint"]);
  EXPECT_EQ(ExpandDatasetPaths({mcap.out})[3], mcap.out + "/run-0003-office-default-train_nlos-s2.mcap");
}

TEST(Dataset, ResumeRefusesAFolderOfAnotherFormatOrOtherBagOptions) {
  const std::string dir = testing::MakeTempDir();
  DatasetOptions o = OptionsFor(dir, "part", kRecipe);
  o.shard = ParseShard("1/2");
  o.format = DataFormat::kMcap;
  Dataset(o);
  const auto written = Files(o.out);
  o.resume = true;
  for (const bool other_format : {true, false}) {
    DatasetOptions again = o;
    if (other_format) {
      again.format = DataFormat::kCsv;
    } else {
      again.mcap.compression = io::McapCompression::kLz4;
    }
    try {
      Dataset(again);
      ADD_FAILURE() << "resumed across " << (other_format ? "formats" : "bag options");
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("is another recipe's"), std::string::npos) << e.what();
    }
    EXPECT_EQ(Files(o.out), written);
  }
}

TEST(Dataset, MergeRefusesMissingShardsAndOtherRecipes) {
  const std::string dir = testing::MakeTempDir();
  DatasetOptions a;
  a.recipe = WriteRecipe(dir, kRecipe);
  a.out = dir + "/a1";
  a.shard = ParseShard("1/2");
  Dataset(a);
  MergeOptions m;
  m.inputs = {a.out};
  m.out = dir + "/m";
  EXPECT_THROW(
      {
        try {
          MergeDatasets(m);
        } catch (const core::InputError& e) {
          EXPECT_NE(std::string(e.what()).find("shard 2/2 is missing"), std::string::npos) << e.what();
          throw;
        }
      },
      core::InputError);
  DatasetOptions b = a;
  b.recipe = dir + "/other.yaml";
  testing::WriteFile(b.recipe, "defaults: {duration_s: 2, seeds: [1, 2]}\nruns:\n  - scene: office\n");
  b.out = dir + "/b2";
  b.shard = ParseShard("2/2");
  Dataset(b);
  m.inputs = {a.out, b.out};
  try {
    MergeDatasets(m);
    FAIL() << "merged two recipes";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fingerprint"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(testing::FileExists(m.out + "/manifest.json"));
}

TEST(Dataset, RefusedRecipesWriteNothing) {
  const std::string dir = testing::MakeTempDir();
  for (const std::string& yaml : {std::string("runs:\n  - {scene: office, seeds: [5, 1]}\n"),
                                  std::string("runs:\n  - {scene: office}\n  - {scene: nowhere}\n")}) {
    DatasetOptions o;
    o.recipe = WriteRecipe(dir, yaml);
    o.out = dir + "/out";
    try {
      Dataset(o);
      FAIL() << "accepted " << yaml;
    } catch (const core::InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(o.recipe + ":", 0), 0u) << e.what();
    }
    EXPECT_FALSE(testing::FileExists(o.out)) << yaml;
  }
}

TEST(Dataset, RandomizeReachesGenerateAndIsRecordedPerRun) {
  const std::string dir = testing::MakeTempDir();
  DatasetOptions o;
  o.recipe = WriteRecipe(dir, "runs:\n  - scene: office\n    duration_s: 2\n    seeds: [1, 2]\n    randomize: true\n");
  o.out = dir + "/out";
  Dataset(o);
  const io::RunMetadata a = io::ReadRunMetadata(o.out + "/run-0000-office-default-test-s1.csv.meta.json");
  const io::RunMetadata b = io::ReadRunMetadata(o.out + "/run-0001-office-default-test-s2.csv.meta.json");
  EXPECT_TRUE(a.randomized);
  ASSERT_FALSE(a.randomization.empty());
  EXPECT_NE(a.randomization, b.randomization) << "each run draws its own site and module from its seed";
}

TEST(ExpandDatasetPaths, AFolderOrItsManifestStandsForItsRuns) {
  const std::string dir = testing::MakeTempDir();
  DatasetOptions o;
  o.recipe = WriteRecipe(dir, kRecipe);
  o.out = dir + "/ds";
  Dataset(o);
  const std::vector<std::string> files = ExpandDatasetPaths({o.out, "x.csv"});
  ASSERT_EQ(files.size(), 5u);
  EXPECT_EQ(files[0], o.out + "/run-0000-office-default-train_los-s1.csv");
  EXPECT_EQ(files[4], "x.csv");
  EXPECT_EQ(ExpandDatasetPaths({o.out + "/manifest.json"}), std::vector<std::string>(files.begin(), files.end() - 1));
  DatasetOptions part = o;
  part.out = dir + "/part";
  part.shard = ParseShard("1/2");
  Dataset(part);
  try {
    ExpandDatasetPaths({part.out});
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("merge the shards first"), std::string::npos) << e.what();
  }
}

TEST(ParseShard, AcceptsKOfNAndRefusesTheRest) {
  EXPECT_EQ(ParseShard("2/3").index, 2);
  EXPECT_EQ(ParseShard("2/3").count, 3);
  EXPECT_TRUE(ParseShard("1/1").whole());
  EXPECT_TRUE(ParseShard("2/3").Contains(4));
  EXPECT_FALSE(ParseShard("2/3").Contains(5));
  for (const char* bad : {"4/3", "0/3", "3", "a/b", "1/0", "-1/2", "1/3/4", ""}) {
    EXPECT_THROW(ParseShard(bad), core::InputError) << bad;
  }
}

}  // namespace
}  // namespace uwb::pipeline
