// pipeline::RunLayoutOptimize: on the corridor, with the built-in 9-anchor positions among the candidates,
// the chosen 5-anchor layout beats the built-in 5-anchor layout on availability and p95, and its file is a
// layout layout-check reads; bad mounts, counts and grids are refused naming them.
#include "pipeline/layout_optimize.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "sim/scene.h"
#include "tests/pipeline/tiny_model.h"
#include "tests/testing/testing.h"

namespace uwb::pipeline {
namespace {

class LayoutOptimizeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(uwb::testing::MakeTempDir());
    model_ = new std::string(testing_util::MakeTinyOfficeModel(*dir_));
  }
  LayoutOptimizeOptions Options(const std::string& name) const {
    LayoutOptimizeOptions o;
    o.scene = "corridor";
    o.mounts = sim::DataDir() + "/scenes/layouts/corridor_mounts.yaml";
    o.count = 5;
    o.model = *model_;
    o.sampling.grid_m = 1.0;
    o.sampling.draws = 2;
    o.out = *dir_ + "/" + name + ".yaml";
    return o;
  }
  static std::string* dir_;
  static std::string* model_;
};
std::string* LayoutOptimizeTest::dir_ = nullptr;
std::string* LayoutOptimizeTest::model_ = nullptr;

TEST_F(LayoutOptimizeTest, ChosenFiveBeatTheBuiltInFiveOnTheCorridor) {
  const LayoutOptimizeReport r = RunLayoutOptimize(Options("corridor_5"));
  ASSERT_EQ(r.chosen_ids.size(), 5u);
  EXPECT_EQ(r.compared_with, "5");
  EXPECT_GT(r.evaluations, 20);
  ASSERT_FALSE(r.progress.empty());
  for (size_t i = 1; i < r.progress.size(); ++i) {
    EXPECT_LE(r.progress[i].objective, r.progress[i - 1].objective + 1e-9) << "the best never gets worse";
  }
  // The report's coverage maps re-simulate both layouts alone on the same cells.
  const std::string md = uwb::testing::ReadFile(r.report_md);
  EXPECT_NE(md.find("![coverage_p_fix](coverage/coverage_p_fix.png)"), std::string::npos) << md;
  EXPECT_NE(md.find("![progress](search_progress.png)"), std::string::npos) << md;
  const nlohmann::json maps = nlohmann::json::parse(uwb::testing::ReadFile(
      (std::filesystem::path(r.report_md).parent_path() / "coverage" / "summary.json").string()));
  ASSERT_EQ(maps["floor"].size(), 2u);
  const nlohmann::json& builtin = maps["floor"][0];
  const nlohmann::json& chosen = maps["floor"][1];
  EXPECT_EQ(builtin["layout"], "5");
  EXPECT_EQ(chosen["layout"], "optimized");
  EXPECT_GE(chosen["p_fix"].get<double>(), builtin["p_fix"].get<double>());
  EXPECT_LT(chosen["error_p95_m"].get<double>(), builtin["error_p95_m"].get<double>());

  // The layout file is one layout-check reads.
  const sim::Scene corridor = sim::LoadScene("corridor");
  const sim::AnchorLayout layout = sim::LoadAnchorLayoutFile(r.layout_yaml, corridor);
  EXPECT_EQ(layout.name, "optimized");
  ASSERT_EQ(layout.anchors.size(), 5u);
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(layout.anchors[i].id, r.chosen_ids[i]);
}

// --name is the layout's key in the YAML written (and a name the layout's files go by): a plain name.
TEST(LayoutOptimizeOptions, NameIsAPlainName) {
  LayoutOptimizeOptions o;
  o.scene = "corridor";
  o.mounts = "mounts.yaml";
  o.count = 5;
  o.model = "m.uwbmodel";  // wls needs one
  o.out = "o.yaml";
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  for (const char* bad : {"../x", "a: b", "a\nb", ".hidden", ""}) {
    o.name = bad;
    EXPECT_FALSE(o.IsValid(&why)) << bad;
    EXPECT_EQ(why.rfind("name: expected a plain name", 0), 0u) << why;
  }
}

TEST_F(LayoutOptimizeTest, RefusesBadMountsCountsAndGrids) {
  auto expect_error = [&](const LayoutOptimizeOptions& o, const std::string& text) {
    try {
      RunLayoutOptimize(o);
      ADD_FAILURE() << "accepted; expected: " << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(o.out)) << "nothing written";
  };
  uwb::testing::WriteFile(*dir_ + "/inside.yaml",
                          "mounts:\n  - {id: 0, position: [2.0, 0.4, 2.5]}\n  - {id: 1, position: [6.0, 0.3, 2.0]}\n"
                          "  - {id: 2, position: [39.6, 0.4, 2.8]}\n");
  LayoutOptimizeOptions o = Options("bad");
  o.mounts = *dir_ + "/inside.yaml";
  o.count = 3;
  expect_error(o, *dir_ + "/inside.yaml:3: mounts[1].position: mounts[1] at (6, 0.3), z 2 m is inside pillar_s06");
  o = Options("bad");
  o.count = 17;
  expect_error(o, "count: expected at most the 16 mounts of ");
  o = Options("bad");
  o.count = 2;
  expect_error(o, "count: expected at least 3 anchors");
  o = Options("bad");
  o.mounts = *dir_ + "/none.yaml";
  expect_error(o, *dir_ + "/none.yaml: no such mounts file");
  uwb::testing::WriteFile(*dir_ + "/empty.yaml", "mounts: []\n");
  o.mounts = *dir_ + "/empty.yaml";
  expect_error(o, "no mounts: expected at least one candidate");
  // A scene where the robot fits nowhere: an empty grid.
  uwb::testing::WriteFile(*dir_ + "/narrow.yaml",
                          "name: narrow\nwalls:\n"
                          "  - {from: [0, 0], to: [4, 0], thickness: 0.2, height: 3.0, material: concrete}\n"
                          "  - {from: [0, 0.5], to: [4, 0.5], thickness: 0.2, height: 3.0, material: concrete}\n"
                          "anchor_layouts:\n  a:\n    - {id: 0, position: [0.5, 0.25, 2.5]}\n"
                          "    - {id: 1, position: [2, 0.25, 2.5]}\n    - {id: 2, position: [3.5, 0.25, 2.5]}\n"
                          "trajectories:\n  t: {waypoints: [[-1, -1], [-2, -1]], speed: 0.5}\n");
  uwb::testing::WriteFile(*dir_ + "/narrow_mounts.yaml",
                          "mounts:\n  - {position: [0.5, 0.25, 2.5]}\n  - {position: [2, 0.25, 2.5]}\n"
                          "  - {position: [3.5, 0.25, 2.5]}\n");
  o = Options("bad");
  o.scene = *dir_ + "/narrow.yaml";
  o.mounts = *dir_ + "/narrow_mounts.yaml";
  o.count = 3;
  expect_error(o, "has no cell of 1.00 m where the robot (radius 0.32 m) can stand");
}

// Shards of the simulation, searched together, choose what one whole run chooses; a cells file is refused
// when it was simulated from other inputs, when a shard is missing or given twice, and when it is corrupt.
TEST_F(LayoutOptimizeTest, ShardsSearchedTogetherChooseWhatOneRunChooses) {
  // A coarse grid and one draw: the equality, not the layout's quality, is under test.
  auto coarse = [&](const std::string& name) {
    LayoutOptimizeOptions o = Options(name);
    o.sampling.grid_m = 2.0;
    o.sampling.draws = 1;
    o.count = 4;
    return o;
  };
  LayoutOptimizeOptions whole = coarse("whole");
  whole.budget_s = 1e6;  // the search runs to the end: the same layouts are scored in both runs
  whole.save_cells = *dir_ + "/whole.uwbcells";
  const LayoutOptimizeReport one = RunLayoutOptimize(whole);
  ASSERT_GT(one.cells_simulated, 0);
  EXPECT_EQ(one.cells_written, whole.save_cells);

  std::vector<std::string> parts;
  int simulated = 0;
  for (int k = 1; k <= 3; ++k) {
    LayoutOptimizeOptions shard = coarse("unused");
    shard.shard = ParseShard(std::to_string(k) + "/3");
    shard.out = *dir_ + "/part" + std::to_string(k) + ".uwbcells";
    const LayoutOptimizeReport r = RunLayoutOptimize(shard);
    EXPECT_EQ(r.cells_written, shard.out);
    EXPECT_EQ(r.evaluations, 0) << "a shard searches nothing";
    simulated += r.cells_simulated;
    parts.push_back(shard.out);
  }
  EXPECT_EQ(simulated, one.cells_simulated);
  EXPECT_FALSE(std::filesystem::exists(*dir_ + "/unused.yaml"));

  LayoutOptimizeOptions merged = coarse("merged");
  merged.budget_s = 1e6;
  merged.cells = {parts[2], parts[0], parts[1]};  // any order
  const LayoutOptimizeReport m = RunLayoutOptimize(merged);
  EXPECT_EQ(m.cells_simulated, 0);
  EXPECT_EQ(m.chosen_ids, one.chosen_ids);
  EXPECT_DOUBLE_EQ(m.objective, one.objective);
  EXPECT_EQ(m.evaluations, one.evaluations);
  // The whole run's own file searches again with another count, without simulating.
  LayoutOptimizeOptions again = coarse("again");
  again.cells = {whole.save_cells};
  again.count = 5;
  EXPECT_EQ(RunLayoutOptimize(again).chosen_ids.size(), 5u);

  auto expect_error = [&](LayoutOptimizeOptions o, const std::string& text) {
    try {
      RunLayoutOptimize(o);
      ADD_FAILURE() << "accepted; expected: " << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(o.out)) << o.out;
  };
  LayoutOptimizeOptions bad = coarse("bad_cells");
  bad.cells = {parts[0], parts[1]};
  expect_error(bad, "shard(s) 3/3 missing");
  bad.cells = {parts[0], parts[1], parts[1]};
  expect_error(bad, parts[1] + ": holds shard 2/3, as " + parts[1] + " does");
  bad.cells = parts;
  bad.sampling.seed = 7;
  expect_error(bad, parts[0] + ": simulated with other inputs than this run: seed is '1' in the file, '7' in this run");
  bad = coarse("bad_cells");
  uwb::testing::WriteFile(*dir_ + "/cut.uwbcells", uwb::testing::ReadFile(parts[0]).substr(0, 300));
  bad.cells = {*dir_ + "/cut.uwbcells"};
  expect_error(bad, *dir_ + "/cut.uwbcells: not a valid uwbsim cells file: ");
  bad.cells = {whole.out};
  expect_error(bad, whole.out + ": not a valid uwbsim cells file: expected the header UWBCELLS");
  LayoutOptimizeOptions yaml_shard = coarse("shard_yaml");
  yaml_shard.shard = ParseShard("1/2");
  expect_error(yaml_shard, "out: a shard writes a cells file, not a layout");
}

}  // namespace
}  // namespace uwb::pipeline
