// The frame layout is plain math: these tests make no GL context (no OSMesa renderer is created).
#include "renders/internal/frame_layout.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/renders/test_scene.h"

namespace uwb::renders::internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using testing::SmallScene;

constexpr double kPi = 3.14159265358979323846;

RenderOptions Options(View view, int w = 640, int h = 480) {
  RenderOptions o;
  o.width_px = w;
  o.height_px = h;
  o.view = view;
  return o;
}

std::vector<Vector3d> Corners(const Eigen::AlignedBox3d& b) {
  std::vector<Vector3d> corners;
  for (int k = 0; k < 8; ++k) corners.push_back(b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k)));
  return corners;
}

// True when frame pixel px lies inside the pane (pane.y counts up from the bottom of a frame height_px tall).
bool InPane(const PaneLayout& pane, int height_px, const Vector2d& px) {
  return px.x() >= pane.x && px.x() <= pane.x + pane.w && px.y() >= height_px - (pane.y + pane.h) &&
         px.y() <= height_px - pane.y;
}

TEST(FitBounds, FitsTheSolidsAndAnchorsNotTheSnapshotBounds) {
  core::StaticSceneSnapshot scene = SmallScene().scene;
  scene.bounds_W = Eigen::AlignedBox3d(Vector3d(-50, -50, -5), Vector3d(50, 50, 20));  // conservative
  const Eigen::AlignedBox3d b = FitBounds(scene);
  // Anchors at x 0.5 and 9.5, y 0.5 and 7.5; the wall spans y 0..5 and z 0..3.
  EXPECT_TRUE(b.min().isApprox(Vector3d(0.5, 0.0, 0.0))) << b.min().transpose();
  EXPECT_TRUE(b.max().isApprox(Vector3d(9.5, 7.5, 3.0))) << b.max().transpose();
}

TEST(FitBounds, EmptySceneGetsADefaultRoomAndAFlatOneGetsHeight) {
  const Eigen::AlignedBox3d empty = FitBounds(core::StaticSceneSnapshot{});
  EXPECT_TRUE(empty.min().isApprox(Vector3d(-5, -5, 0)));
  EXPECT_TRUE(empty.max().isApprox(Vector3d(5, 5, 3)));
  core::StaticSceneSnapshot anchors_only;
  anchors_only.anchors = {{0, {0, 0, 2}}, {1, {4, 3, 2}}};
  const Eigen::AlignedBox3d flat = FitBounds(anchors_only);
  EXPECT_DOUBLE_EQ(flat.min().z(), 2.0);
  EXPECT_DOUBLE_EQ(flat.max().z(), 4.5);
  EXPECT_DOUBLE_EQ(flat.max().x(), 4.0);
}

TEST(FrameLayout, TopViewMapsTheSceneCentreToThePaneCentreNorthUp) {
  const FrameLayout layout = MakeFrameLayout(Options(View::kTop), SmallScene().scene);
  ASSERT_EQ(layout.panes.size(), 1u);
  const PaneLayout& pane = layout.panes[0];
  // 16 px text: heads-up lines of ceil(16 * 1.45) = 24 px, a band of 2 * 24 + 8 = 56 px; the pane is below.
  EXPECT_EQ(layout.hud_line_px, 24);
  EXPECT_EQ(layout.hud_h_px, 56);
  EXPECT_EQ(pane.kind, View::kTop);
  EXPECT_EQ(pane.x, 0);
  EXPECT_EQ(pane.y, 0);
  EXPECT_EQ(pane.w, 640);
  EXPECT_EQ(pane.h, 480 - 56);
  // The centre of the fitted bounds (5, 3.75) lands in the middle of the pane: column 320, row 56 + 212.
  Vector2d c, east, north, high;
  ASSERT_TRUE(ProjectToPixel(layout, View::kTop, Vector3d(5.0, 3.75, 0.0), &c));
  EXPECT_NEAR(c.x(), 320.0, 1e-6);
  EXPECT_NEAR(c.y(), 268.0, 1e-6);
  // +x is right, +y is up in the image, at the same scale; height does not move a point (orthographic).
  ASSERT_TRUE(ProjectToPixel(layout, View::kTop, Vector3d(6.0, 3.75, 0.0), &east));
  ASSERT_TRUE(ProjectToPixel(layout, View::kTop, Vector3d(5.0, 4.75, 0.0), &north));
  ASSERT_TRUE(ProjectToPixel(layout, View::kTop, Vector3d(5.0, 3.75, 2.5), &high));
  const double px_per_m = east.x() - c.x();
  EXPECT_GT(px_per_m, 30.0);
  EXPECT_NEAR(east.y(), c.y(), 1e-6);
  EXPECT_NEAR(north.x(), c.x(), 1e-6);
  EXPECT_NEAR(c.y() - north.y(), px_per_m, 1e-6);
  EXPECT_NEAR((high - c).norm(), 0.0, 1e-6);
  // The 3D pane is not shown.
  EXPECT_EQ(FindPane(layout, View::k3d), nullptr);
  EXPECT_FALSE(ProjectToPixel(layout, View::k3d, Vector3d(5.0, 3.75, 0.0), &c));
}

TEST(FrameLayout, BothSplitsTheFrameIntoTopLeftAnd3dRight) {
  const FrameLayout layout = MakeFrameLayout(Options(View::kBoth, 1280, 480), SmallScene().scene);
  ASSERT_EQ(layout.panes.size(), 2u);
  const PaneLayout& left = layout.panes[0];
  const PaneLayout& right = layout.panes[1];
  EXPECT_EQ(left.kind, View::kTop);
  EXPECT_EQ(right.kind, View::k3d);
  EXPECT_EQ(left.x, 0);
  EXPECT_EQ(right.x, 640);
  EXPECT_EQ(left.w, 640);
  EXPECT_EQ(right.w, 640);
  EXPECT_EQ(left.h, right.h);
  EXPECT_EQ(left.h, 480 - layout.hud_h_px);
  // Each view of a point lands in its own half.
  Vector2d top, persp;
  ASSERT_TRUE(ProjectToPixel(layout, View::kTop, Vector3d(4.0, 3.5, 0.68), &top));
  ASSERT_TRUE(ProjectToPixel(layout, View::k3d, Vector3d(4.0, 3.5, 0.68), &persp));
  EXPECT_LT(top.x(), 640.0);
  EXPECT_GE(persp.x(), 640.0);
  // The left half is the same camera as a 640 x 480 top view on its own.
  const FrameLayout single = MakeFrameLayout(Options(View::kTop, 640, 480), SmallScene().scene);
  Vector2d alone;
  ASSERT_TRUE(ProjectToPixel(single, View::kTop, Vector3d(4.0, 3.5, 0.68), &alone));
  EXPECT_NEAR(alone.x(), top.x(), 1e-6);
  EXPECT_NEAR(alone.y(), top.y(), 1e-6);
}

TEST(FrameLayout, EveryCameraFitsAllOfTheSceneBounds) {
  for (View view : {View::kTop, View::k3d, View::kBoth}) {
    for (const auto& [w, h] : {std::pair{640, 480}, {1280, 720}, {480, 640}}) {
      const FrameLayout layout = MakeFrameLayout(Options(view, w, h), SmallScene().scene);
      for (const PaneLayout& pane : layout.panes) {
        for (const Vector3d& corner : Corners(layout.bounds_W)) {
          Vector2d px;
          ASSERT_TRUE(ProjectToPixel(pane, h, corner, &px)) << ViewName(view) << " " << corner.transpose();
          EXPECT_TRUE(InPane(pane, h, px)) << ViewName(view) << " " << w << "x" << h << " pane "
                                           << ViewName(pane.kind) << ": " << corner.transpose() << " -> "
                                           << px.transpose();
        }
      }
    }
  }
}

TEST(FrameLayout, ThreeDViewLooksFromTheSouthWestAndDropsPointsBehindIt) {
  const FrameLayout layout = MakeFrameLayout(Options(View::k3d), SmallScene().scene);
  const PaneLayout* pane = FindPane(layout, View::k3d);
  ASSERT_NE(pane, nullptr);
  const Vector3d c = layout.bounds_W.center();
  EXPECT_LT(pane->eye_W.x(), c.x());
  EXPECT_LT(pane->eye_W.y(), c.y());
  EXPECT_GT(pane->eye_W.z(), layout.bounds_W.max().z());
  // Perspective: the near (south-west) floor corner is lower in the image than the far (north-east) one.
  Vector2d near_px, far_px, behind;
  ASSERT_TRUE(ProjectToPixel(*pane, 480, layout.bounds_W.min(), &near_px));
  ASSERT_TRUE(ProjectToPixel(*pane, 480, Vector3d(9.5, 7.5, 0.0), &far_px));
  EXPECT_GT(near_px.y(), far_px.y());
  // A point on the far side of the eye from the scene is behind the camera.
  const Vector3d p_behind = pane->eye_W + (pane->eye_W - c);
  EXPECT_FALSE(ProjectToPixel(*pane, 480, p_behind, &behind));
}

TEST(FrameLayout, GridRoundsOutToWholeMetresAndTicksSitOnItsNearEdges) {
  const FrameLayout layout = MakeFrameLayout(Options(View::kTop), SmallScene().scene);
  EXPECT_TRUE(layout.grid_min_W.isApprox(Vector3d(0, 0, 0)));
  EXPECT_TRUE(layout.grid_max_W.isApprox(Vector3d(10, 8, 0)));
  const PaneLayout& pane = layout.panes[0];
  // ~42 px per metre: labels every metre would be closer than 3.2 x 16 px, so every 2 m.
  EXPECT_DOUBLE_EQ(pane.label_step_m, 2.0);
  ASSERT_EQ(pane.x_ticks.size(), 6u);  // 0, 2, ..., 10
  ASSERT_EQ(pane.y_ticks.size(), 5u);  // 0, 2, ..., 8
  EXPECT_DOUBLE_EQ(pane.x_ticks.back().value_m, 10.0);
  EXPECT_DOUBLE_EQ(pane.y_ticks.back().value_m, 8.0);
  Vector2d origin;
  ASSERT_TRUE(ProjectToPixel(pane, 480, Vector3d::Zero(), &origin));
  EXPECT_NEAR((pane.x_ticks[0].px - origin).norm(), 0.0, 1e-9);
  EXPECT_NEAR(pane.x_ticks[1].px.y(), origin.y(), 1e-9);  // along the south edge
  EXPECT_GT(pane.x_ticks[1].px.x(), origin.x());
  EXPECT_NEAR(pane.y_ticks[1].px.x(), origin.x(), 1e-9);  // along the west edge
  EXPECT_LT(pane.y_ticks[1].px.y(), origin.y());
}

TEST(NiceStep, PicksTheSmallestStepThatSpacesLabelsEnough) {
  struct Row {
    double px_per_m, min_px, step_m;
  };
  for (const Row& r : {Row{100, 50, 1}, Row{41.8, 51.2, 2}, Row{20, 51.2, 5}, Row{10, 51.2, 10},
                       Row{3, 51.2, 20}, Row{1.1, 51.2, 50}, Row{0.1, 51.2, 100}}) {
    EXPECT_DOUBLE_EQ(NiceStep(r.px_per_m, r.min_px), r.step_m) << r.px_per_m << " px/m";
  }
}

TEST(Matrices, OrthoLookAtAndPerspectiveMapKnownPoints) {
  // Looking down -z from z = 10 at the origin, north up: (1, 2, 0) is at camera (1, 2, -10).
  const Eigen::Matrix4d view = LookAt(Vector3d(0, 0, 10), Vector3d::Zero(), Vector3d::UnitY());
  const Eigen::Vector4d p_C = view * Eigen::Vector4d(1, 2, 0, 1);
  EXPECT_TRUE(p_C.isApprox(Eigen::Vector4d(1, 2, -10, 1))) << p_C.transpose();
  // The ortho box's right/top/near corner goes to clip (1, 1, -1).
  const Eigen::Vector4d clip = Ortho(-4, 4, -2, 2, 1, 21) * Eigen::Vector4d(4, 2, -1, 1);
  EXPECT_TRUE(clip.isApprox(Eigen::Vector4d(1, 1, -1, 1))) << clip.transpose();
  // 90 deg vertical field of view: a point at 45 deg up lands on the top edge (y / w = 1).
  const Eigen::Vector4d persp = Perspective(kPi / 2, 2.0, 0.1, 100) * Eigen::Vector4d(0, 3, -3, 1);
  EXPECT_NEAR(persp.y() / persp.w(), 1.0, 1e-12);
  EXPECT_NEAR(persp.w(), 3.0, 1e-12);
}

TEST(FarToNearKey, TopViewDrawsLowSolidsFirstAnd3dViewFarSolidsFirst) {
  const auto scene = SmallScene().scene;
  const core::ShapeSnapshot& wall = scene.walls[0];       // 3 m tall, centre (6, 2.5)
  const core::ShapeSnapshot& crate = scene.obstacles[0];  // 1 m tall, centre (2, 6.5)
  const FrameLayout top = MakeFrameLayout(Options(View::kTop), scene);
  EXPECT_GT(FarToNearKey(top.panes[0], crate), FarToNearKey(top.panes[0], wall));
  // From the south the crate, 4 m further north, is the far one; the key is the eye-to-centre distance.
  const PaneLayout persp = MakeFrameLayout(Options(View::k3d), scene).panes[0];
  EXPECT_GT(FarToNearKey(persp, crate), FarToNearKey(persp, wall));
  EXPECT_DOUBLE_EQ(FarToNearKey(persp, wall), (Vector3d(6.0, 2.5, 1.5) - persp.eye_W).norm());
  // Moved north of the crate, the camera sees the wall as the far one.
  PaneLayout north = persp;
  north.eye_W = Vector3d(4.0, 20.0, 8.0);
  EXPECT_LT(FarToNearKey(north, crate), FarToNearKey(north, wall));
}

TEST(Legend, SizeFollowsTheFontAndTheEntries) {
  const LegendBox box = MeasureLegend(100.f, 4, 16.0);
  EXPECT_FLOAT_EQ(box.row_h_px, 21.6f);
  EXPECT_FLOAT_EQ(box.w_px, 100.f + 54.4f);
  EXPECT_FLOAT_EQ(box.h_px, 21.6f * 4.6f);
}

TEST(Legend, GoesToTheBottomLeftUnlessThatHidesMoreOfTheScene) {
  // Top view: the scene is centred with a margin, so a small legend hides nothing in any corner and
  // takes the first, the bottom left: 10 px in from the pane's left and the frame's bottom.
  const FrameLayout top = MakeFrameLayout(Options(View::kTop), SmallScene().scene);
  const Eigen::Vector2f small = PlaceLegend(top, 60.f, 60.f);
  EXPECT_FLOAT_EQ(small.x(), 10.f);
  EXPECT_FLOAT_EQ(small.y(), 480.f - 10.f - 60.f);
  // 3D view from the south-west: the near corner of the room fills the bottom left, so a wide legend
  // goes to the bottom right (640 - 10 - 250).
  const FrameLayout persp = MakeFrameLayout(Options(View::k3d), SmallScene().scene);
  const Eigen::Vector2f wide = PlaceLegend(persp, 250.f, 60.f);
  EXPECT_FLOAT_EQ(wide.x(), 380.f);
  EXPECT_FLOAT_EQ(wide.y(), 410.f);
  // Both views: the 3D pane's bottom-left corner would cover nothing, but the legend must never cover
  // the 3-D pane, so it stays in a corner of the top view (left of the split at x = 640).
  const FrameLayout both = MakeFrameLayout(Options(View::kBoth, 1280, 480), SmallScene().scene);
  const Eigen::Vector2f split = PlaceLegend(both, 150.f, 100.f);
  EXPECT_LE(split.x() + 150.f, 640.f - 10.f + 1e-3f);
  EXPECT_TRUE(split.x() == 10.f || split.x() == 640.f - 10.f - 150.f) << split.x();
  // Always below the heads-up band.
  for (const Eigen::Vector2f& xy : {small, wide, split}) EXPECT_GE(xy.y(), 56.f + 10.f);
}

TEST(EdgeArrow, PointsFromTheEdgeTowardAnEstimateOutsideThePane) {
  const FrameLayout top = MakeFrameLayout(Options(View::kTop), SmallScene().scene);
  const PaneLayout& pane = top.panes[0];
  EdgeArrow arrow;
  // The room's centre is on screen: no arrow.
  EXPECT_FALSE(EdgeArrowFor(pane, top.height_px, top.bounds_W.center(), 20.0, &arrow));
  // 200 m east of the room at the centre's height: the arrow sits on the right edge, 20 px in, at the
  // centre's row, and points right.
  Eigen::Vector2d centre_px;
  ASSERT_TRUE(ProjectToPixel(pane, top.height_px, top.bounds_W.center(), &centre_px));
  const Eigen::Vector3d far_east = top.bounds_W.center() + Eigen::Vector3d(200, 0, 0);
  ASSERT_TRUE(EdgeArrowFor(pane, top.height_px, far_east, 20.0, &arrow));
  EXPECT_NEAR(arrow.tip_px.x(), pane.x + pane.w - 20.0, 1e-6);
  EXPECT_NEAR(arrow.direction.x(), 1.0, 1e-3);
  EXPECT_NEAR(arrow.direction.y(), 0.0, 1e-3);
  // South-west far away: left or bottom edge, pointing down-left (rows grow downwards).
  ASSERT_TRUE(EdgeArrowFor(pane, top.height_px, top.bounds_W.center() + Eigen::Vector3d(-50, -50, 0), 20.0, &arrow));
  EXPECT_LT(arrow.direction.x(), 0.0);
  EXPECT_GT(arrow.direction.y(), 0.0);
  const bool on_left = std::abs(arrow.tip_px.x() - (pane.x + 20.0)) < 1e-6;
  const bool on_bottom = std::abs(arrow.tip_px.y() - (top.height_px - pane.y - 20.0)) < 1e-6;
  EXPECT_TRUE(on_left || on_bottom) << arrow.tip_px.transpose();
}

TEST(RobotMarker, GrowsWithTheSceneButNeverBelowItsFloor) {
  FrameLayout layout;
  layout.bounds_W = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(5, 4, 3));
  EXPECT_DOUBLE_EQ(RobotMarkerRadiusM(layout), 0.35);
  layout.bounds_W = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(30, 60, 3));
  EXPECT_DOUBLE_EQ(RobotMarkerRadiusM(layout), 1.5);
}

}  // namespace
}  // namespace uwb::renders::internal
