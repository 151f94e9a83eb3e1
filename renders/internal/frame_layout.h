#pragma once
// Internal to renders/: where everything goes in a frame, as plain math with no GL call, so that the
// cameras, the pane split and the label placement can be tested without a GL context. The OSMesa
// backend (gl_frame_renderer.cc) loads these matrices and draws at these pixels.
//
// Frames and units. W is the world frame (REP-103: x forward, y left, z up), metres. Matrices follow
// OpenGL: column vectors; the camera looks along its -z with y up; clip space is -1..1 on each axis.
// Two pixel conventions appear, and each name says which:
//  - GL window pixels: x right, y UP from the frame's bottom row (what glViewport takes);
//  - frame pixels: column x right, row y DOWN from the top row (PNG order, the text overlay, the tests).
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "core/scene_snapshot.h"
#include "renders/frame_renderer.h"

namespace uwb::renders::internal {

// Orthographic projection of the camera-frame box x in [l, r], y in [b, t], z in [-n, -f] onto clip
// space, as glOrtho builds it. Metres; requires l != r, b != t, n != f.
Eigen::Matrix4d Ortho(double l, double r, double b, double t, double n, double f);

// Perspective projection with vertical field of view `fovy_rad` (radians), `aspect` = width / height,
// near and far planes at n and f metres (0 < n < f), as gluPerspective builds it.
Eigen::Matrix4d Perspective(double fovy_rad, double aspect, double n, double f);

// The transform X_CW (world to camera) of a camera at eye_W looking at target_W, with up_W pointing up
// in the image, as gluLookAt builds it. Metres in W; requires eye_W != target_W and up_W not along
// the line of sight.
Eigen::Matrix4d LookAt(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W, const Eigen::Vector3d& up_W);

// Label spacing for an axis drawn at `px_per_m` pixels per metre: the smallest of 1, 2, 5, 10, 20, 50
// and 100 m that puts consecutive labels at least `min_px` pixels apart; 100 m when none does.
double NiceStep(double px_per_m, double min_px);

// The box the cameras are fitted to, metres in W: SceneExtent(scene) (the walls, obstacles and anchors
// themselves, since a snapshot's bounds_W may be conservative); the box (-5, -5, 0)..(5, 5, 3) when
// that is empty or not finite; grown 2.5 m upwards when it is less than 0.5 m tall.
Eigen::AlignedBox3d FitBounds(const core::StaticSceneSnapshot& scene);

// A metre label of the floor grid: its value and the frame pixel of the grid point it names.
struct AxisTick {
  double value_m = 0.0;
  Eigen::Vector2d px = Eigen::Vector2d::Zero();  // frame pixels
};

// One camera and the rectangle of the frame it draws into.
struct PaneLayout {
  View kind = View::kTop;          // kTop or k3d, never kBoth
  int x = 0, y = 0, w = 0, h = 0;  // GL window pixels: left, bottom, width, height
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();  // camera frame to clip space
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();        // X_CW: W to camera frame
  Eigen::Vector3d eye_W = Eigen::Vector3d::Zero();           // camera position, metres in W
  double label_step_m = 1.0;                                 // spacing of the metre labels
  // Metre labels along the grid's near edges: x values on the edge y = grid_min_W.y(), y values on the
  // edge x = grid_min_W.x(), both at z = 0. Points that fall behind the camera are left out.
  std::vector<AxisTick> x_ticks, y_ticks;
};

// The layout of every frame of one renderer.
struct FrameLayout {
  int width_px = 0, height_px = 0;  // the whole frame
  int hud_line_px = 0;              // height of one heads-up text line, pixels
  int hud_h_px = 0;                 // the heads-up band across the top of the frame; panes sit below it
  int legend_band_h_px = 0;         // a band across the bottom for the legend (0: none); panes sit above it
  Eigen::AlignedBox3d bounds_W;     // FitBounds(scene): what the cameras are fitted to
  // Corners of the floor grid (z = 0): bounds_W's footprint rounded out to whole metres.
  Eigen::Vector3d grid_min_W = Eigen::Vector3d::Zero(), grid_max_W = Eigen::Vector3d::Zero();
  // kTop and k3d: one pane, the full width. kBoth: the top view on the left half (x = 0), the 3D view
  // on the right half (x = width_px / 2), each width_px / 2 wide.
  std::vector<PaneLayout> panes;
};

// Lays out frames of options.width_px x options.height_px with options.view and text of options.font_px
// for `scene`. Top view: orthographic from above, north (+y) up, the whole of FitBounds with a margin for
// the labels. 3D view: perspective from the south-west (azimuth -112 deg, 48 deg up), fitted to the
// bounds' horizontal diagonal. Requires options.IsValid() (checked; aborts otherwise).
FrameLayout MakeFrameLayout(const RenderOptions& options, const core::StaticSceneSnapshot& scene);
// The same with a legend band `legend_band_h_px` tall (>= 0, less than the frame below the heads-up band)
// across the bottom of the frame: the panes sit between the heads-up band and it.
FrameLayout MakeFrameLayout(const RenderOptions& options, const core::StaticSceneSnapshot& scene,
                            int legend_band_h_px);

// Legend entries in rows across a band: entry i (a swatch and a label label_w_px[i] wide, text font_px
// high) at offset_px[i] from the band's top-left corner, left to right, wrapping to a new row when the
// next entry would cross width_px - 10 px. h_px: the band's height for all rows, with padding.
struct LegendRows {
  std::vector<Eigen::Vector2f> offset_px;
  float row_h_px = 0.f;
  float h_px = 0.f;
};
LegendRows LayOutLegendRows(const std::vector<float>& label_w_px, float width_px, double font_px);

// The pane showing `kind` (kTop or k3d), or nullptr when the layout has none.
const PaneLayout* FindPane(const FrameLayout& layout, View kind);

// Frame pixel (column, row from the top of a frame `frame_height_px` tall, fractional) where p_W
// (metres in W) lands through `pane`. Returns false, leaving *px alone, when p_W is behind the camera.
bool ProjectToPixel(const PaneLayout& pane, int frame_height_px, const Eigen::Vector3d& p_W, Eigen::Vector2d* px);
// The same through the pane of `kind`; false also when that pane is not shown.
bool ProjectToPixel(const FrameLayout& layout, View kind, const Eigen::Vector3d& p_W, Eigen::Vector2d* px);

// Blending order of translucent solids (shapes in W) for one camera: draw in decreasing key, which is
// far to near. Top view: minus the height of the shape's top, metres; 3D: the distance from the eye to
// the shape's centre, metres.
double FarToNearKey(const PaneLayout& pane, const core::ShapeSnapshot& shape_W);

// Size of the legend panel, pixels: one row of `row_h_px` per entry, a colour swatch and the widest
// label (`max_label_w_px`) of text `font_px` high.
struct LegendBox {
  float row_h_px = 0.f;
  float w_px = 0.f;
  float h_px = 0.f;
};
LegendBox MeasureLegend(float max_label_w_px, std::size_t n_entries, double font_px);

// Top-left frame pixel of a legend panel box_w_px x box_h_px: the pane corner (10 px in, below the
// heads-up band) under which the fewest points of a 25 x 25 grid over the floor and the top of
// bounds_W land, as seen in every pane. Ties go to the first candidate: per pane (left to right)
// bottom left, bottom right, top left, top right. In the `both` view only the top view's corners are
// candidates, so the legend never covers the 3-D pane.
Eigen::Vector2f PlaceLegend(const FrameLayout& layout, float box_w_px, float box_h_px);

// An estimate outside a pane, drawn as an arrow at the pane's edge pointing toward it.
struct EdgeArrow {
  Eigen::Vector2d tip_px = Eigen::Vector2d::Zero();        // frame pixels, `inset_px` inside the pane's edge
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();    // unit, frame pixels (row down), pane centre -> point
};
// Returns true and the arrow when p_W (metres in W) projects outside `pane` shrunk by inset_px on every
// side, or lies behind its camera (then no arrow: false). The tip is where the line from the pane's centre
// to the projected point crosses the shrunk rectangle. Requires inset_px < half the pane's smaller side.
bool EdgeArrowFor(const PaneLayout& pane, int frame_height_px, const Eigen::Vector3d& p_W, double inset_px,
                  EdgeArrow* arrow);

// Radius of the robot's marker on the floor, metres: 2.5 % of the larger horizontal side of bounds_W, at least
// 0.35 m, so the robot stays visible on a 30 m floor as on a 5 m one.
double RobotMarkerRadiusM(const FrameLayout& layout);

}  // namespace uwb::renders::internal
