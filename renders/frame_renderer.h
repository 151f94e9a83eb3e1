#pragma once
// Off-screen frames of a UWB run: the static scene, the robot, people, one ray per anchor, trails,
// a legend and a heads-up line. Drawn from core's plain snapshot structs only; the GL backend (OSMesa)
// is hidden behind MakeFrameRenderer, so no GL type appears here.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/scene_snapshot.h"

namespace uwb::renders {

// Which camera(s) a frame shows. kBoth puts the top view on the left half and the 3D view on the right.
enum class View { kTop, k3d, kBoth };

// "top", "3d", "both".
const char* ViewName(View view);

// Parses "WIDTHxHEIGHT" (e.g. "1280x720"). Throws core::InputError naming `flag` when malformed.
// Range checks are RenderOptions::IsValid's job.
void ParseSize(const std::string& text, const std::string& flag, int* width_px, int* height_px);

struct RenderOptions {
  int width_px = 1280;    // frame width, pixels; 16..8192
  int height_px = 720;    // frame height, pixels; 16..8192
  View view = View::kTop;
  // TrueType font for all text (stb_truetype). Debian: fonts-dejavu-core.
  std::string font_path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  double font_px = 16.0;  // text height, pixels
  // Trails show the last trail_s seconds; 0 = the whole history (which tangles on long runs).
  double trail_s = 10.0;
  // Returns false and says why when a value is out of range.
  bool IsValid(std::string* why) const;
};

// A path drawn up to the frame's time: the ground truth or one localization method.
struct Trail {
  std::string name;  // legend label, e.g. "truth", "nwls"
  Eigen::Vector4f rgba = Eigen::Vector4f(0.f, 0.f, 0.f, 1.f);
  std::vector<double> t_s;                 // sorted ascending, seconds
  std::vector<Eigen::Vector3d> points_W;   // same size as t_s, metres in W
  // Indices k (ascending, 0 < k < size) where no line joins point k-1 to point k: a gap in time or failed
  // epochs between them.
  std::vector<std::size_t> breaks;
};

// Everything a renderer needs that does not change from frame to frame.
struct SceneContent {
  core::StaticSceneSnapshot scene;
  std::vector<core::ShapeSnapshot> robot_shapes_R;  // robot visual geometry in the robot base frame R
  std::vector<Trail> trails;                        // drawn up to FrameSnapshot::t_s
};

// One method's current localization error for the heads-up line.
struct MethodError {
  std::string method;
  double error_m = core::kNaN;  // NaN when the method has no estimate yet
};

// Per-frame text that is not in the snapshot.
struct FrameText {
  std::vector<MethodError> errors;
};

// The colour a ray of `condition` is drawn in (lost = true overrides condition). RGBA 0..1.
Eigen::Vector4f RayColor(core::Condition condition, bool lost);
// Tight axis-aligned extent of the walls, obstacles and anchors (from every shape's corners), metres in W.
// Empty when the scene has none of them.
Eigen::AlignedBox3d SceneExtent(const core::StaticSceneSnapshot& scene);

// The colour of pixels where nothing is drawn. RGBA 0..1.
Eigen::Vector4f BackgroundColor();

class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;

  // Draws one frame. Returns width*height RGBA8 pixels, top row first; valid until the next call.
  virtual const std::vector<std::uint8_t>& Render(const core::FrameSnapshot& frame, const FrameText& text) = 0;

  // Pixel (column, row from the top, fractional) where p_W lands in `pane` (kTop or k3d) of the
  // current view. Returns false when that pane is not shown or the point is behind the camera.
  virtual bool ProjectToPixel(View pane, const Eigen::Vector3d& p_W, Eigen::Vector2d* px) const = 0;

  virtual int width_px() const = 0;
  virtual int height_px() const = 0;
};

// Creates the OSMesa renderer. Throws core::InputError when the options are invalid, the font cannot be
// read, or no off-screen GL context can be made. One renderer per thread at a time.
std::unique_ptr<FrameRenderer> MakeFrameRenderer(const RenderOptions& options, SceneContent content);

}  // namespace uwb::renders
