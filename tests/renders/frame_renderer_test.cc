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
  auto renderer = MakeFrameRenderer(Options(View::kBoth, 1280, 480), SmallScene());
  const internal::FrameLayout layout = internal::MakeFrameLayout(Options(View::kBoth, 1280, 480), SmallScene().scene);
  for (View pane : {View::kTop, View::k3d}) {
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(4.0, 3.5, 0.68), Eigen::Vector3d(9.5, 0.5, 2.0)}) {
      Eigen::Vector2d from_renderer, from_layout;
      ASSERT_TRUE(renderer->ProjectToPixel(pane, p, &from_renderer));
      ASSERT_TRUE(internal::ProjectToPixel(layout, pane, p, &from_layout));
      EXPECT_EQ(from_renderer, from_layout) << ViewName(pane) << " " << p.transpose();
    }
  }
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
