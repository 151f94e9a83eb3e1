#include "renders/playback.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/renders/test_scene.h"
#include "tests/testing/testing.h"

namespace uwb::renders {
namespace {

using Eigen::Vector3d;
constexpr double kNaN = core::kNaN;

MethodTrack Track(const std::string& method, const std::vector<double>& t_s, const std::vector<Vector3d>& p_W,
                  const std::vector<double>& error_m) {
  MethodTrack t;
  t.method = method;
  t.t_s = t_s;
  t.p_W = p_W;
  t.error_m = error_m;
  return t;
}

TEST(BuildTrails, MethodsInOrderThenTheTruthLastOnTop) {
  const std::vector<double> truth_t = {0.0, 0.5, 1.0};
  const std::vector<Vector3d> truth_p = {{1, 1, 0.7}, {1.5, 1, 0.7}, {2, 1, 0.8}};
  const std::vector<MethodTrack> tracks = {
      Track("nwls", {0.0, 0.5, 1.0}, {{1.1, 1, 0.6}, {kNaN, 1, 0.6}, {2.1, 1, kNaN}}, {0.1, kNaN, 0.1}),
      Track("wls", {0.0, 1.0}, {{1, kNaN, 0.6}, {2, 1.2, 0.5}}, {kNaN, 0.2})};
  const std::vector<Trail> trails = BuildTrails(truth_t, truth_p, tracks);
  ASSERT_EQ(trails.size(), 3u);
  EXPECT_EQ(trails[0].name, "nwls");
  EXPECT_EQ(trails[1].name, "wls");
  EXPECT_EQ(trails[2].name, "truth");
  EXPECT_TRUE(trails[0].rgba.isApprox(MethodColor(0)));
  EXPECT_TRUE(trails[1].rgba.isApprox(MethodColor(1)));
  EXPECT_TRUE(trails[2].rgba.isApprox(TruthColor()));
  EXPECT_FALSE(MethodColor(0).isApprox(MethodColor(1)));
  EXPECT_TRUE(MethodColor(6).isApprox(MethodColor(0)));  // six colours, repeating
  // The estimate without x at 0.5 s is left out; the one without z is drawn at the truth's height.
  ASSERT_EQ(trails[0].t_s, (std::vector<double>{0.0, 1.0}));
  ASSERT_EQ(trails[0].points_W.size(), 2u);
  EXPECT_TRUE(trails[0].points_W[0].isApprox(Vector3d(1.1, 1, 0.6)));
  EXPECT_TRUE(trails[0].points_W[1].isApprox(Vector3d(2.1, 1, 0.7))) << trails[0].points_W[1].transpose();
  // Without y, left out too.
  ASSERT_EQ(trails[1].t_s, (std::vector<double>{1.0}));
  EXPECT_TRUE(trails[1].points_W[0].isApprox(Vector3d(2, 1.2, 0.5)));
  // The truth as given.
  EXPECT_EQ(trails[2].t_s, truth_t);
  ASSERT_EQ(trails[2].points_W.size(), 3u);
  EXPECT_TRUE(trails[2].points_W[2].isApprox(truth_p[2]));
}

TEST(BuildTrails, BreaksAMethodsTrailAtFailedEpochsAndTimeGaps) {
  // 10 Hz: a failed epoch at 0.2 s, then a 3 s pause after 0.4 s. The max step is 0.5 s.
  const std::vector<MethodTrack> tracks = {Track(
      "nwls", {0.0, 0.1, 0.2, 0.3, 0.4, 3.4, 3.5},
      {{0, 0, 0}, {0.1, 0, 0}, {kNaN, kNaN, kNaN}, {0.3, 0, 0}, {0.4, 0, 0}, {0.5, 0, 0}, {0.6, 0, 0}},
      {0.1, 0.1, kNaN, 0.1, 0.1, 0.1, 0.1})};
  const std::vector<Trail> trails = BuildTrails({}, {}, tracks);
  ASSERT_EQ(trails[0].t_s.size(), 6u);
  // Kept points: 0.0 0.1 | 0.3 0.4 | 3.4 3.5: no line from 0.1 to 0.3 nor from 0.4 to 3.4.
  EXPECT_EQ(trails[0].breaks, (std::vector<std::size_t>{2, 4}));
  EXPECT_TRUE(trails[1].breaks.empty());  // the truth track has none here
  // A 5 m jump in 0.1 s (50 m/s) is the estimator jumping: the trail breaks there too.
  const std::vector<Trail> jumpy = BuildTrails(
      {}, {}, {Track("nwls", {0.0, 0.1, 0.2, 0.3}, {{0, 0, 0}, {0.1, 0, 0}, {5.1, 0, 0}, {5.2, 0, 0}}, {0, 0, 0, 0})});
  EXPECT_EQ(jumpy[0].breaks, (std::vector<std::size_t>{2}));
}

TEST(RenderOptions, TrailDefaultsToTenSeconds) {
  // A whole-history trail tangles on long runs; 10 s shows where each estimate has just been.
  EXPECT_DOUBLE_EQ(RenderOptions().trail_s, 10.0);
}

TEST(BuildTrails, WithoutATruthTrackEstimatesWithoutHeightSitOnTheFloor) {
  const std::vector<Trail> trails = BuildTrails({}, {}, {Track("nwls", {0.0}, {{3, 4, kNaN}}, {kNaN})});
  ASSERT_EQ(trails.size(), 2u);
  ASSERT_EQ(trails[0].points_W.size(), 1u);
  EXPECT_EQ(trails[0].points_W[0].z(), 0.0);
  EXPECT_EQ(trails[1].name, "truth");
  EXPECT_TRUE(trails[1].t_s.empty());
}

TEST(MethodErrorCursor, LatestErrorAtOrBeforeEachTimeAndStartsOverWhenTimeGoesBack) {
  const Vector3d p(0, 0, 0);
  const std::vector<MethodTrack> tracks = {Track("nwls", {1.0, 2.0, 3.0}, {p, p, p}, {0.1, 0.2, 0.3}),
                                           Track("wls", {2.5}, {p}, {0.7})};
  MethodErrorCursor cursor(tracks);
  std::vector<MethodError> errors;
  cursor.At(0.5, &errors);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].method, "nwls");
  EXPECT_EQ(errors[1].method, "wls");
  EXPECT_TRUE(std::isnan(errors[0].error_m));  // before the first estimate
  EXPECT_TRUE(std::isnan(errors[1].error_m));
  cursor.At(2.0, &errors);  // exactly at an estimate: that one
  EXPECT_DOUBLE_EQ(errors[0].error_m, 0.2);
  EXPECT_TRUE(std::isnan(errors[1].error_m));
  cursor.At(2.9, &errors);
  EXPECT_DOUBLE_EQ(errors[0].error_m, 0.2);
  EXPECT_DOUBLE_EQ(errors[1].error_m, 0.7);
  cursor.At(10.0, &errors);  // after the last: the last
  EXPECT_DOUBLE_EQ(errors[0].error_m, 0.3);
  cursor.At(1.5, &errors);  // back in time
  EXPECT_DOUBLE_EQ(errors[0].error_m, 0.1);
  EXPECT_TRUE(std::isnan(errors[1].error_m));
}

TEST(PlaybackFrameCount, CoversTheDataSpanIncludingItsEnd) {
  // 2 s of data at 50 Hz ends at 1.98 s: frames at 0, 1/30, ..., 59/30 s.
  EXPECT_EQ(PlaybackFrameCount(0.0, 1.98, 30.0, 1.0), 60);
  // A span that is a whole number of frames includes its last time (1e-9 slack for rounding).
  EXPECT_EQ(PlaybackFrameCount(0.0, 2.0, 30.0, 1.0), 61);
  EXPECT_EQ(PlaybackFrameCount(10.0, 10.3, 10.0, 1.0), 4);
  // Faster playback shows the same data in fewer frames.
  EXPECT_EQ(PlaybackFrameCount(0.0, 19.98, 30.0, 4.0), 150);
  EXPECT_EQ(PlaybackFrameCount(5.0, 5.0, 30.0, 1.0), 1);
}

PlaybackOptions SmallOptions(const std::string& out_path) {
  PlaybackOptions o;
  o.frame.width_px = o.video.width_px = 320;
  o.frame.height_px = o.video.height_px = 240;
  o.video.fps = 10.0;
  o.out_path = out_path;
  return o;
}

TEST(PlaybackOptions, RejectsOutOfRangeValues) {
  std::string why;
  EXPECT_TRUE(SmallOptions("out/").IsValid(&why)) << why;
  struct Row {
    std::string name;
    void (*edit)(PlaybackOptions*);
    std::string expect;
  };
  const std::vector<Row> rows = {
      {"speed 0", [](PlaybackOptions* o) { o->speed = 0.0; }, "speed"},
      {"speed 1001", [](PlaybackOptions* o) { o->speed = 1001.0; }, "speed"},
      {"speed NaN", [](PlaybackOptions* o) { o->speed = kNaN; }, "speed"},
      {"no output", [](PlaybackOptions* o) { o->out_path.clear(); }, "out_path"},
      {"snapshot to mp4", [](PlaybackOptions* o) { o->snapshot_s = 1.0; o->out_path = "a.mp4"; }, "FILE.png"},
      {"video size differs", [](PlaybackOptions* o) { o->video.width_px = 640; }, "video"},
      {"odd frame", [](PlaybackOptions* o) { o->frame.width_px = o->video.width_px = 321; }, "size"},
      {"fps 0", [](PlaybackOptions* o) { o->video.fps = 0.0; }, "fps"},
  };
  for (const Row& r : rows) {
    PlaybackOptions o = SmallOptions("out/");
    r.edit(&o);
    why.clear();
    EXPECT_FALSE(o.IsValid(&why)) << r.name;
    EXPECT_NE(why.find(r.expect), std::string::npos) << r.name << ": " << why;
  }
  PlaybackOptions snapshot = SmallOptions("t.PNG");
  snapshot.snapshot_s = 0.5;
  EXPECT_TRUE(snapshot.IsValid(&why)) << why;
}

// One second of data at 10 Hz for testing::SmallScene's three anchors; the tag moves 1 m along +x.
RenderData OneSecondOfData() {
  RenderData data;
  data.source = "test";
  const auto anchors = testing::SmallScene().scene.anchors;
  for (int k = 0; k <= 10; ++k) {
    for (const auto& a : anchors) {
      RayRow r;
      r.t_s = k / 10.0;  // as the frame times i * speed / fps are computed
      r.anchor_id = a.id;
      r.condition = core::Condition::kLos;
      r.p_WA = a.p_WA;
      r.p_WT = Vector3d(3.0 + k / 10.0, 3.0, 0.68);
      r.tag_yaw_rad = 0.0;
      data.rows.push_back(r);
    }
  }
  return data;
}

TEST(RenderPlayback, WritesAFramePerStepWithTheBodiesOfItsTime) {
  const SceneContent content = testing::SmallScene();
  const RenderData data = OneSecondOfData();
  const RayTimeline timeline(data, content.scene.anchors);
  const std::vector<MethodTrack> tracks = {Track("nwls", {0.0, 0.5}, {{3, 3, kNaN}, {3.5, 3, kNaN}}, {0.1, 0.2})};
  const std::string dir = uwb::testing::MakeTempDir() + "/frames";
  std::vector<double> asked_t;
  std::vector<double> asked_x;
  auto fill = [&](double t_s, const Vector3d& p_WT, double, core::FrameSnapshot* frame) {
    asked_t.push_back(t_s);
    asked_x.push_back(p_WT.x());
    frame->X_WR.translation() = Vector3d(p_WT.x(), p_WT.y(), 0.0);
  };
  int notes = 0;
  const PlaybackSummary s =
      RenderPlayback(SmallOptions(dir), content, timeline, tracks, fill, [&](const std::string&) { ++notes; });
  // 0 .. 1 s at 10 fps, speed 1: 11 frames, one PNG each.
  EXPECT_EQ(s.n_frames, 11);
  EXPECT_EQ(s.final_path, dir);
  EXPECT_DOUBLE_EQ(s.t_begin_s, 0.0);
  EXPECT_DOUBLE_EQ(s.t_end_s, 1.0);
  EXPECT_EQ(uwb::testing::ListDir(dir).size(), 11u);
  EXPECT_EQ(notes, 0);
  ASSERT_EQ(asked_t.size(), 11u);
  for (size_t i = 0; i < asked_t.size(); ++i) {
    EXPECT_NEAR(asked_t[i], static_cast<double>(i) / 10.0, 1e-12);
    // The tag position of the latest row at or before the frame's time.
    EXPECT_NEAR(asked_x[i], 3.0 + static_cast<double>(i) / 10.0, 1e-9) << i;
  }
  // Frames differ as the tag moves.
  EXPECT_NE(uwb::testing::ReadFile(dir + "/frame_000000.png"), uwb::testing::ReadFile(dir + "/frame_000010.png"));
}

TEST(RenderPlayback, SnapshotWritesOnePngAndRejectsATimeOutsideTheData) {
  const SceneContent content = testing::SmallScene();
  const RenderData data = OneSecondOfData();
  const RayTimeline timeline(data, content.scene.anchors);
  const std::string dir = uwb::testing::MakeTempDir();
  int calls = 0;
  auto fill = [&](double t_s, const Vector3d&, double, core::FrameSnapshot*) {
    ++calls;
    EXPECT_DOUBLE_EQ(t_s, 0.45);
  };
  PlaybackOptions o = SmallOptions(dir + "/t.png");
  o.snapshot_s = 0.45;
  const PlaybackSummary s = RenderPlayback(o, content, timeline, {}, fill);
  EXPECT_EQ(s.n_frames, 1);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(uwb::testing::ReadFile(dir + "/t.png").substr(1, 3), "PNG");

  o.out_path = dir + "/late.png";
  o.snapshot_s = 1.5;
  EXPECT_THROW(RenderPlayback(o, content, timeline, {}, fill), core::InputError);
  o.snapshot_s = 0.5;
  o.speed = -1.0;
  EXPECT_THROW(RenderPlayback(o, content, timeline, {}, fill), core::InputError);
  EXPECT_EQ(uwb::testing::ListDir(dir), (std::vector<std::string>{"t.png"}));
}

TEST(RenderPlayback, PassesTheSinksNoteOnWhenFfmpegIsMissing) {
  const SceneContent content = testing::SmallScene();
  const RenderData data = OneSecondOfData();
  const RayTimeline timeline(data, content.scene.anchors);
  const std::string dir = uwb::testing::MakeTempDir();
  PlaybackOptions o = SmallOptions(dir + "/run.mp4");
  o.video.ffmpeg = "uwbsim_no_such_ffmpeg";
  o.speed = 5.0;  // 0 .. 1 s at 10 fps: frames at 0, 0.5 and 1 s
  std::vector<std::string> notes;
  const PlaybackSummary s = RenderPlayback(
      o, content, timeline, {}, [](double, const Vector3d&, double, core::FrameSnapshot*) {},
      [&](const std::string& note) { notes.push_back(note); });
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("run_frames"), std::string::npos) << notes[0];
  EXPECT_EQ(s.n_frames, 3);
  EXPECT_EQ(uwb::testing::ListDir(dir + "/run_frames").size(), 3u);
}

}  // namespace
}  // namespace uwb::renders
