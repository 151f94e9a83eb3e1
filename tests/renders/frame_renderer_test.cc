#include "renders/frame_renderer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "renders/internal/frame_layout.h"
#include "renders/video_output.h"
#include "tests/renders/test_scene.h"
#include "tests/testing/testing.h"

namespace uwb::renders {
namespace {

using testing::SmallFrame;
using testing::SmallScene;

struct Rgb {
  int r, g, b;
};

Rgb PixelAt(const std::vector<std::uint8_t>& rgba, int width, const Eigen::Vector2d& px) {
  const int x = static_cast<int>(std::floor(px.x())), y = static_cast<int>(std::floor(px.y()));
  const size_t i = (static_cast<size_t>(y) * width + x) * 4;
  return {rgba[i], rgba[i + 1], rgba[i + 2]};
}

Rgb ToRgb(const Eigen::Vector4f& c) {
  return {static_cast<int>(std::lround(c[0] * 255)), static_cast<int>(std::lround(c[1] * 255)),
          static_cast<int>(std::lround(c[2] * 255))};
}

bool Near(const Rgb& a, const Rgb& b, int tolerance) {
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance && std::abs(a.b - b.b) <= tolerance;
}

std::string Str(const Rgb& c) {
  return "(" + std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b) + ")";
}

RenderOptions Options(View view, int w = 640, int h = 480) {
  RenderOptions o;
  o.width_px = w;
  o.height_px = h;
  o.view = view;
  return o;
}

TEST(FrameRenderer, TopViewDrawsLosRayWallAndBackground) {
  auto renderer = MakeFrameRenderer(Options(View::kTop), SmallScene());
  const auto& rgba = renderer->Render(SmallFrame(), FrameText{{{"nwls", 0.42}}});
  ASSERT_EQ(rgba.size(), 640u * 480u * 4u);
  const std::string dir = uwb::testing::MakeTempDir();
  WritePngAtomically(dir + "/top.png", rgba.data(), 640, 480);

  // The LOS ray, a third of the way from the tag to anchor 0 (open floor there), has the LOS colour.
  Eigen::Vector2d px;
  const Eigen::Vector3d p_WT(4.0, 3.5, 0.68), p_WA(0.5, 0.5, 2.0);
  ASSERT_TRUE(renderer->ProjectToPixel(View::kTop, p_WT + (p_WA - p_WT) / 3.0, &px));
  const Rgb los = PixelAt(rgba, 640, px);
  EXPECT_TRUE(Near(los, ToRgb(RayColor(core::Condition::kLos, false)), 3)) << Str(los);

  // The wall's footprint centre (no ray crosses it there) shows the grey wall, not the floor.
  ASSERT_TRUE(renderer->ProjectToPixel(View::kTop, Eigen::Vector3d(6.0, 4.2, 3.0), &px));
  const Rgb wall = PixelAt(rgba, 640, px);
  const Rgb floor_rgb{245, 245, 240};
  EXPECT_FALSE(Near(wall, floor_rgb, 20)) << Str(wall);
  EXPECT_LT(wall.r, 200) << Str(wall);
  EXPECT_NEAR(wall.r, wall.g, 12) << Str(wall);  // grey, as its material
  // A metre off the wall, the floor.
  ASSERT_TRUE(renderer->ProjectToPixel(View::kTop, Eigen::Vector3d(7.3, 4.5, 0.0), &px));
  const Rgb off_wall = PixelAt(rgba, 640, px);
  EXPECT_TRUE(Near(off_wall, floor_rgb, 4)) << Str(off_wall);

  // Outside the room, only background.
  ASSERT_TRUE(renderer->ProjectToPixel(View::kTop, Eigen::Vector3d(10.4, 4.0, 0.0), &px));
  const Rgb bg = PixelAt(rgba, 640, px);
  EXPECT_TRUE(Near(bg, ToRgb(BackgroundColor()), 2)) << Str(bg);
}

TEST(FrameRenderer, AnOffScreenEstimateIsAnArrowAtTheEdgeTowardIt) {
  SceneContent content = SmallScene();
  Trail far;
  far.name = "nwls";
  far.rgba = Eigen::Vector4f(0.84f, 0.15f, 0.16f, 1.f);
  far.t_s = {1.8, 1.9, 2.0};
  far.points_W = {{4, 4, 0.68}, {4.1, 4, 0.68}, {80, 3.75, 0.68}};
  far.breaks = {2};  // no line to the far fix, so only the arrow can be red at the edge
  content.trails.push_back(far);
  const RenderOptions o = Options(View::kTop);
  auto renderer = MakeFrameRenderer(o, content);
  const internal::FrameLayout layout = internal::MakeFrameLayout(o, content.scene);
  internal::EdgeArrow arrow;
  ASSERT_TRUE(internal::EdgeArrowFor(layout.panes[0], 480, far.points_W[2], 1.2 * o.font_px, &arrow));
  const Eigen::Vector2d inside = arrow.tip_px - 0.8 * o.font_px * arrow.direction;
  const Rgb at_arrow = PixelAt(renderer->Render(SmallFrame(), FrameText{}), 640, inside);
  EXPECT_TRUE(Near(at_arrow, ToRgb(far.rgba), 3)) << Str(at_arrow);
  // Once the far fix is older than the trail (10 s), the arrow is gone.
  core::FrameSnapshot later = SmallFrame();
  later.t_s = 12.5;
  const Rgb gone = PixelAt(renderer->Render(later, FrameText{}), 640, inside);
  EXPECT_FALSE(Near(gone, ToRgb(far.rgba), 40)) << Str(gone);
}

TEST(FrameRenderer, TrailBreaksLeaveNoLineAcrossTheGap) {
  SceneContent content = SmallScene();
  Trail t;
  t.name = "nwls";
  t.rgba = Eigen::Vector4f(0.84f, 0.15f, 0.16f, 1.f);
  t.t_s = {1.0, 1.1, 1.2, 1.3};
  t.points_W = {{1, 2, 0.68}, {1.5, 2, 0.68}, {3.5, 2, 0.68}, {4, 2, 0.68}};
  auto renderer_joined = MakeFrameRenderer(Options(View::kTop), content);
  Eigen::Vector2d mid;
  ASSERT_TRUE(renderer_joined->ProjectToPixel(View::kTop, Eigen::Vector3d(2.5, 2, 0.68), &mid));
  content.trails.push_back(t);
  auto joined = MakeFrameRenderer(Options(View::kTop), content);
  EXPECT_TRUE(Near(PixelAt(joined->Render(SmallFrame(), FrameText{}), 640, mid), ToRgb(t.rgba), 3));
  content.trails.back().breaks = {2};
  auto broken = MakeFrameRenderer(Options(View::kTop), content);
  const Rgb gap = PixelAt(broken->Render(SmallFrame(), FrameText{}), 640, mid);
  EXPECT_FALSE(Near(gap, ToRgb(t.rgba), 40)) << Str(gap);
}

TEST(FrameRenderer, NlosHardRayBendsAtTheReflectionPoint) {
  auto renderer = MakeFrameRenderer(Options(View::kTop), SmallScene());
  const auto& rgba = renderer->Render(SmallFrame(), FrameText{});
  const Eigen::Vector3d p_WT(4.0, 3.5, 0.68), refl(3.0, 8.0, 1.5), p_WA(0.5, 7.5, 2.0);
  Eigen::Vector2d px;
  ASSERT_TRUE(renderer->ProjectToPixel(View::kTop, p_WT + 0.5 * (refl - p_WT), &px));
  const Rgb on_leg = PixelAt(rgba, 640, px);
  EXPECT_TRUE(Near(on_leg, ToRgb(RayColor(core::Condition::kNlosHard, false)), 3)) << Str(on_leg);
  // The straight tag-anchor line is not drawn for a reflected path.
  ASSERT_TRUE(renderer->ProjectToPixel(View::kTop, p_WT + 0.5 * (p_WA - p_WT), &px));
  const Rgb direct = PixelAt(rgba, 640, px);
  EXPECT_FALSE(Near(direct, ToRgb(RayColor(core::Condition::kNlosHard, false)), 40)) << Str(direct);
}

TEST(FrameRenderer, LostRayIsGreyAndOthersUnchanged) {
  auto renderer = MakeFrameRenderer(Options(View::kTop), SmallScene());
  core::FrameSnapshot frame = SmallFrame();
  frame.rays[0].lost = true;
  frame.rays[0].condition = core::Condition::kUnknown;
  const auto& rgba = renderer->Render(frame, FrameText{});
  // A dashed line: some pixels along the segment have the lost colour.
  const Eigen::Vector3d p_WT(4.0, 3.5, 0.68), p_WA(0.5, 0.5, 2.0);
  int grey = 0;
  for (int i = 20; i < 60; ++i) {
    Eigen::Vector2d px;
    ASSERT_TRUE(renderer->ProjectToPixel(View::kTop, p_WT + (p_WA - p_WT) * (i / 100.0), &px));
    grey += Near(PixelAt(rgba, 640, px), ToRgb(RayColor(core::Condition::kUnknown, true)), 3) ? 1 : 0;
  }
  EXPECT_GT(grey, 5);
}

TEST(FrameRenderer, BothViewsShowTheRayInEachPane) {
  auto renderer = MakeFrameRenderer(Options(View::kBoth, 1280, 480), SmallScene());
  const auto& rgba = renderer->Render(SmallFrame(), FrameText{{{"nwls", 0.42}, {"wls", 0.2}}});
  const std::string dir = uwb::testing::MakeTempDir();
  WritePngAtomically(dir + "/both.png", rgba.data(), 1280, 480);
  std::printf("both view: %s/both.png\n", dir.c_str());
  Eigen::Vector2d top, persp;
  const Eigen::Vector3d p = Eigen::Vector3d(4.0, 3.5, 0.68) + (Eigen::Vector3d(0.5, 0.5, 2.0) - Eigen::Vector3d(4.0, 3.5, 0.68)) / 3.0;
  ASSERT_TRUE(renderer->ProjectToPixel(View::kTop, p, &top));
  ASSERT_TRUE(renderer->ProjectToPixel(View::k3d, p, &persp));
  EXPECT_LT(top.x(), 640);
  EXPECT_GE(persp.x(), 640);
  EXPECT_TRUE(Near(PixelAt(rgba, 1280, top), ToRgb(RayColor(core::Condition::kLos, false)), 3));
  EXPECT_TRUE(Near(PixelAt(rgba, 1280, persp), ToRgb(RayColor(core::Condition::kLos, false)), 3))
      << Str(PixelAt(rgba, 1280, persp));
}

TEST(FrameRenderer, SameInputGivesSameBytes) {
  auto renderer = MakeFrameRenderer(Options(View::k3d), SmallScene());
  const std::vector<std::uint8_t> first = renderer->Render(SmallFrame(), FrameText{});
  const std::vector<std::uint8_t> second = renderer->Render(SmallFrame(), FrameText{});
  EXPECT_EQ(first, second);
}

TEST(FrameRenderer, ProjectsThroughItsFrameLayout) {
  // The pixel checks above locate things with ProjectToPixel; it must be the layout the frame is drawn with.
  // (In `both` the renderer adds a legend band under the panes; the pixel checks of BothPanes cover it.)
  for (View pane : {View::kTop, View::k3d}) {
    auto renderer = MakeFrameRenderer(Options(pane, 1280, 480), SmallScene());
    const internal::FrameLayout layout = internal::MakeFrameLayout(Options(pane, 1280, 480), SmallScene().scene);
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(4.0, 3.5, 0.68), Eigen::Vector3d(9.5, 0.5, 2.0)}) {
      Eigen::Vector2d from_renderer, from_layout;
      ASSERT_TRUE(renderer->ProjectToPixel(pane, p, &from_renderer));
      ASSERT_TRUE(internal::ProjectToPixel(layout, pane, p, &from_layout));
      EXPECT_EQ(from_renderer, from_layout) << ViewName(pane) << " " << p.transpose();
    }
  }
}

TEST(FrameRenderer, BothViewKeepsTheLegendInABandUnderThePanes) {
  // The bottom rows of a `both` frame are the legend band: its light background across both halves,
  // and the panes end above it, so the legend covers neither the top view nor the 3-D pane.
  auto renderer = MakeFrameRenderer(Options(View::kBoth, 1280, 480), SmallScene());
  const auto& rgba = renderer->Render(SmallFrame(), FrameText{});
  const Rgb band{247, 247, 245};
  EXPECT_TRUE(Near(PixelAt(rgba, 1280, {900.0, 478.0}), band, 3)) << Str(PixelAt(rgba, 1280, {900.0, 478.0}));
  EXPECT_TRUE(Near(PixelAt(rgba, 1280, {1270.0, 478.0}), band, 3));
  const internal::FrameLayout no_band = internal::MakeFrameLayout(Options(View::kBoth, 1280, 480), SmallScene().scene);
  Eigen::Vector2d with_band, without;
  ASSERT_TRUE(renderer->ProjectToPixel(View::k3d, Eigen::Vector3d(4.0, 3.5, 0.68), &with_band));
  ASSERT_TRUE(internal::ProjectToPixel(no_band, View::k3d, Eigen::Vector3d(4.0, 3.5, 0.68), &without));
  EXPECT_LT(with_band.y(), without.y());  // the panes moved up to make room
}

TEST(FrameRenderer, RejectsBadOptions) {
  struct Row {
    int w, h;
    std::string font;
    std::string expect;
  };
  const Row rows[] = {
      {0, 720, "", "size"},
      {100000, 720, "", "size"},
      {1280, 100000, "", "size"},
      {1281, 720, "", "even"},
      {640, 480, "/nonexistent/font.ttf", "font"},
  };
  for (const Row& r : rows) {
    RenderOptions o = Options(View::kTop, r.w, r.h);
    if (!r.font.empty()) o.font_path = r.font;
    try {
      MakeFrameRenderer(o, SmallScene());
      ADD_FAILURE() << "accepted " << r.w << "x" << r.h << " " << r.font;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(r.expect), std::string::npos) << e.what();
    }
  }
}

TEST(ParseSize, ParsesAndRejects) {
  int w = 0, h = 0;
  ParseSize("1280x720", "--size", &w, &h);
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(h, 720);
  for (const char* bad : {"", "1280", "x720", "1280x", "12a0x720", "-1x5", "1280x720x3", "99999999999x1"}) {
    EXPECT_THROW(ParseSize(bad, "--size", &w, &h), core::InputError) << bad;
  }
}

}  // namespace
}  // namespace uwb::renders
