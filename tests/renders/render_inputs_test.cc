#include "renders/render_inputs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include <string>
#include <vector>

#include "core/error.h"
#include "core/measurement_csv.h"
#include "tests/renders/test_scene.h"
#include "tests/testing/testing.h"

namespace uwb::renders {
namespace {

// Two ticks of the small test scene: anchors 0 and 1 heard at t = 0; at t = 1 only anchor 0 (hard NLOS
// via a reflection), so anchor 1 is lost then.
std::string SmallDataCsv(const std::string& extra_header = "", const std::vector<std::string>& extra = {}) {
  std::string csv = std::string(core::kMeasurementCsvHeader) + extra_header + "\n";
  struct R {
    double t;
    int id;
    core::Condition c;
    Eigen::Vector3d p_WA, refl;
  };
  const Eigen::Vector3d none = Eigen::Vector3d::Constant(core::kNaN);
  const R rows[] = {{0.0, 0, core::Condition::kLos, {0.5, 0.5, 2.0}, none},
                    {0.0, 1, core::Condition::kNlosSoft, {9.5, 0.5, 2.0}, none},
                    {0.1, 0, core::Condition::kLos, {0.5, 0.5, 2.0}, none},
                    {0.1, 1, core::Condition::kNlosSoft, {9.5, 0.5, 2.0}, none},
                    {1.0, 0, core::Condition::kNlosHard, {0.5, 0.5, 2.0}, {2.0, 0.0, 1.0}}};
  size_t i = 0;
  for (const R& r : rows) {
    core::Measurement m;
    m.t_s = r.t;
    m.anchor_id = r.id;
    m.range_m = 4.0;
    m.rx_rssi_dbm = -80;
    m.fp_rssi_dbm = -85;
    m.range_std_m = 0.01;
    m.p_WA = r.p_WA;
    core::GroundTruth g;
    g.los = r.c == core::Condition::kLos ? 1 : 0;
    g.condition = r.c;
    g.true_range_m = 3.9;
    g.p_WT = Eigen::Vector3d(4.0 + r.t, 3.5, 0.68);
    g.tag_yaw_rad = 0.5;
    g.p_WReflection = r.refl;
    csv += core::FormatMeasurementRow(m, g);
    if (i < extra.size()) csv += extra[i];
    csv += "\n";
    ++i;
  }
  return csv;
}

std::string WriteTemp(const std::string& name, const std::string& contents) {
  const std::string path = uwb::testing::MakeTempDir() + "/" + name;
  uwb::testing::WriteFile(path, contents);
  return path;
}

TEST(ReadRenderData, ReadsRaysReflectionsAndPLos) {
  const std::string path = WriteTemp("d.csv", SmallDataCsv(",p_los", {",0.9", ",0.2", ",0.8", ",0.4", ",0.3"}));
  const RenderData d = ReadRenderData(path);
  ASSERT_EQ(d.rows.size(), 5u);
  EXPECT_TRUE(d.has_p_los);
  EXPECT_TRUE(d.scene_name.empty()) << "names come from the run metadata, which the caller adds";
  EXPECT_EQ(d.rows[4].condition, core::Condition::kNlosHard);
  EXPECT_NEAR(d.rows[4].p_WReflection.x(), 2.0, 1e-9);
  EXPECT_FALSE(d.rows[0].p_WReflection.allFinite());
  EXPECT_NEAR(d.rows[0].p_los, 0.9, 1e-12);
  EXPECT_NEAR(d.rows[3].p_los, 0.4, 1e-12);
  EXPECT_NEAR(d.rows[1].tag_yaw_rad, 0.5, 1e-9);
}

TEST(ReadRenderData, RejectsBadFiles) {
  struct Row {
    std::string name, contents, expect;
  };
  const std::string good = SmallDataCsv();
  const std::vector<Row> rows = {
      {"empty", "", "empty"},
      {"no rows", std::string(core::kMeasurementCsvHeader) + "\n", "no data rows"},
      {"no tag", "t_s,anchor_id,range_m,anchor_x,anchor_y,anchor_z\n0,0,1,0,0,0\n", "tag_x"},
      {"no time", "anchor_id,range_m,anchor_x,anchor_y,anchor_z,tag_x,tag_y,tag_z\n0,1,0,0,0,1,1,0\n", "t_s"},
      {"no anchor pos", "t_s,anchor_id,range_m,tag_x,tag_y,tag_z\n0,0,1,1,1,0\n", "anchor_x"},
      {"bad p_los", SmallDataCsv(",p_los", {",0.5", ",1.5", ",0.5", ",0.5", ",0.5"}), "p_los"},
      {"bad condition", "t_s,anchor_id,range_m,condition,anchor_x,anchor_y,anchor_z,tag_x,tag_y,tag_z\n"
                        "0,0,1,foggy,0,0,0,1,1,0\n", "condition"},
      {"empty p_los", SmallDataCsv(",p_los", {",0.5", ",", ",0.5", ",0.5", ",0.5"}), "p_los"},
  };
  for (const Row& r : rows) {
    const std::string path = WriteTemp("bad.csv", r.contents);
    try {
      ReadRenderData(path);
      ADD_FAILURE() << r.name << ": accepted";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(r.expect), std::string::npos) << r.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << r.name << ": " << e.what();
    }
  }
}

TEST(ContinuousRuns, SplitsAtInvalidEntriesAndLongSteps) {
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3, 0.4, 2.0, 2.1, 2.2};
  const std::vector<bool> valid = {true, true, false, true, true, true, true, false};
  const std::vector<IndexRun> runs = ContinuousRuns(t, valid, 0.5);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].begin, 0u);
  EXPECT_EQ(runs[0].end, 2u);
  EXPECT_EQ(runs[1].begin, 3u);
  EXPECT_EQ(runs[1].end, 5u);
  EXPECT_EQ(runs[2].begin, 5u);  // 1.6 s after 0.4 s: a gap
  EXPECT_EQ(runs[2].end, 7u);
  EXPECT_TRUE(ContinuousRuns({}, {}, 0.5).empty());
}

TEST(SplitAtJumps, BreaksWhereAFixJumpsFartherThanAMetreFasterThanThreeMetresPerSecond) {
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3, 2.3};
  const std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {0.2, 0, 0}, {4, 0, 0}, {4.2, 0, 0}, {8.2, 0, 0}};
  // 3.8 m in 0.1 s: a jump. 4 m in 2 s (2 m/s): walking pace, still joined.
  const std::vector<IndexRun> runs = SplitAtJumps({{0, 5}}, t, p);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].end, 2u);
  EXPECT_EQ(runs[1].begin, 2u);
  EXPECT_EQ(runs[1].end, 5u);
}

TEST(MaxJoinStepS, FiveMedianStepsAtLeastHalfASecond) {
  EXPECT_DOUBLE_EQ(MaxJoinStepS({0.0, 0.02, 0.04, 0.06}), 0.5);           // 50 Hz: the floor
  EXPECT_NEAR(MaxJoinStepS({0.0, 1.0, 2.0, 3.0, 30.0}), 5.0, 1e-12);      // 1 Hz with one pause
  EXPECT_DOUBLE_EQ(MaxJoinStepS({1.0}), 0.5);
}

TEST(AnchorsInData, EachIdOnceAtItsFirstPositionSortedById) {
  RenderData data;
  for (const auto& [id, x] : std::vector<std::pair<int, double>>{{3, 1.0}, {1, 2.0}, {3, 9.0}}) {
    RayRow r;
    r.anchor_id = id;
    r.p_WA = Eigen::Vector3d(x, 0, 2);
    data.rows.push_back(r);
  }
  const std::vector<core::Anchor> anchors = AnchorsInData(data);
  ASSERT_EQ(anchors.size(), 2u);
  EXPECT_EQ(anchors[0].id, 1);
  EXPECT_EQ(anchors[1].id, 3);
  EXPECT_DOUBLE_EQ(anchors[1].p_WA.x(), 1.0);
}

TEST(GroupByMethod, SortsEachMethodsEstimatesByTime) {
  std::vector<core::EpochEstimate> e(4);
  e[0] = {0.1, core::Method::kNwls, core::SolveStatus::kOk, {4.1, 3.5, 0.68}, 2, 0.10};
  e[1] = {0.0, core::Method::kNwls, core::SolveStatus::kOk, {4.0, 3.6, 0.68}, 2, 0.10};
  e[2] = {0.0, core::Method::kWls, core::SolveStatus::kOk, {4.0, 3.5, 0.68}, 2, 0.0};
  e[3].t_s = 1.0;
  e[3].method = core::Method::kWls;
  e[3].status = core::SolveStatus::kTooFewAnchors;
  const auto tracks = GroupByMethod(e);
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0].method, "nwls");
  EXPECT_EQ(tracks[0].t_s, (std::vector<double>{0.0, 0.1}));
  EXPECT_NEAR(tracks[0].p_W[0].y(), 3.6, 1e-12);
  EXPECT_EQ(tracks[1].method, "wls");
  EXPECT_TRUE(std::isnan(tracks[1].error_m[1]));
  EXPECT_FALSE(tracks[1].p_W[1].allFinite());
}

TEST(CheckInputsMatchScene, AcceptsTheRightSceneAndRejectsOthers) {
  const core::StaticSceneSnapshot scene = testing::SmallScene().scene;
  const RenderData data = ReadRenderData(WriteTemp("d.csv", SmallDataCsv()));
  MethodTrack inside;
  inside.method = "nwls";
  inside.t_s = {0.0, 0.1};
  inside.p_W = {{4, 3.5, 0.7}, {4.1, 3.5, 0.7}};
  inside.error_m = {0.1, 0.1};
  EXPECT_NO_THROW(CheckInputsMatchScene(scene, data, {inside}, "d.csv", "r.csv"));

  struct Row {
    std::string name;
    std::function<void(core::StaticSceneSnapshot*, RenderData*, MethodTrack*)> mutate;
    std::string expect;
  };
  const std::vector<Row> rows = {
      {"metadata names another scene",
       [](auto* s, RenderData* d, auto*) { d->scene_name = "lobby"; d->layout_name = s->layout_name; },
       "its run metadata names scene 'lobby'"},
      {"metadata names another layout",
       [](auto* s, RenderData* d, auto*) { d->scene_name = s->scene_name; d->layout_name = "9"; },
       "layout '9', expected"},
      {"anchor missing", [](core::StaticSceneSnapshot* s, auto*, auto*) { s->anchors.erase(s->anchors.begin()); },
       "anchor 0 is not in layout"},
      {"anchor 2 cm off (no metadata)",
       [](core::StaticSceneSnapshot* s, auto*, auto*) { s->anchors[1].p_WA.x() += 0.02; }, "more than 1 cm away"},
      {"results another run", [](auto*, auto*, MethodTrack* t) { t->t_s = {500, 501}; }, "do not overlap"},
      {"results another run, same times, inside the scene",
       [](auto*, auto*, MethodTrack* t) { t->p_W = {{6, 3.5, 0.7}, {6.1, 3.5, 0.7}}; }, "own error_m"},
  };
  // With run metadata naming this scene and layout, positions are not compared: names decide.
  RenderData named = data;
  named.scene_name = scene.scene_name;
  named.layout_name = scene.layout_name;
  core::StaticSceneSnapshot moved = scene;
  moved.anchors[1].p_WA.x() += 0.5;
  EXPECT_NO_THROW(CheckInputsMatchScene(moved, named, {inside}, "d.csv", "r.csv"));
  // Without metadata a real survey within 1 cm passes.
  core::StaticSceneSnapshot surveyed = scene;
  surveyed.anchors[1].p_WA.x() += 0.008;
  EXPECT_NO_THROW(CheckInputsMatchScene(surveyed, data, {inside}, "d.csv", "r.csv"));

  for (const Row& r : rows) {
    core::StaticSceneSnapshot s = scene;
    RenderData d = data;
    MethodTrack t = inside;
    r.mutate(&s, &d, &t);
    try {
      CheckInputsMatchScene(s, d, {t}, "d.csv", "r.csv");
      ADD_FAILURE() << r.name << ": accepted";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(r.expect), std::string::npos) << r.name << ": " << e.what();
    }
  }
}

TEST(RayTimeline, LatestRowPerAnchorAndLostWhenStale) {
  const RenderData data = ReadRenderData(WriteTemp("d.csv", SmallDataCsv()));
  const std::vector<core::Anchor> anchors = testing::SmallScene().scene.anchors;  // ids 0, 1, 2
  const RayTimeline timeline(data, anchors);
  EXPECT_NEAR(timeline.stale_s(), 0.25, 1e-9);  // 2.5 x the 0.1 s median interval
  std::vector<core::RaySnapshot> rays;
  Eigen::Vector3d p_WT;
  double yaw = 0;
  timeline.At(0.15, &rays, &p_WT, &yaw);
  ASSERT_EQ(rays.size(), 3u);
  EXPECT_EQ(rays[0].condition, core::Condition::kLos);
  EXPECT_EQ(rays[1].condition, core::Condition::kNlosSoft);
  EXPECT_FALSE(rays[0].lost);
  EXPECT_TRUE(rays[2].lost);  // anchor 2 is never heard
  EXPECT_NEAR(p_WT.x(), 4.1, 1e-9);
  EXPECT_NEAR(yaw, 0.5, 1e-9);
  timeline.At(1.0, &rays, &p_WT, &yaw);
  EXPECT_EQ(rays[0].condition, core::Condition::kNlosHard);
  EXPECT_NEAR(rays[0].p_WReflection.x(), 2.0, 1e-9);
  EXPECT_TRUE(rays[1].lost);
  EXPECT_NEAR(rays[1].p_WT.x(), 5.0, 1e-9);  // lost rays still start at the current tag
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  timeline.TruthTrack(&t, &p);
  EXPECT_EQ(t, (std::vector<double>{0.0, 0.1, 1.0}));
}

}  // namespace
}  // namespace uwb::renders
