#include "renders/frame_renderer.h"

#include <cstdlib>
#include <string>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/text.h"

namespace uwb::renders {

const char* ViewName(View view) {
  switch (view) {
    case View::kTop: return "top";
    case View::k3d: return "3d";
    case View::kBoth: return "both";
  }
  return "top";
}

void ParseSize(const std::string& text, const std::string& flag, int* width_px, int* height_px) {
  const std::vector<std::string> parts = core::SplitList(text, 'x');
  long w = 0, h = 0;
  const bool digits = parts.size() == 2 && !parts[0].empty() && !parts[1].empty() &&
                      parts[0].find_first_not_of("0123456789") == std::string::npos &&
                      parts[1].find_first_not_of("0123456789") == std::string::npos;
  if (!digits || parts[0].size() > 9 || parts[1].size() > 9 || !core::ParseInteger(parts[0], &w) ||
      !core::ParseInteger(parts[1], &h)) {
    core::ThrowInputError(flag, "expected WIDTHxHEIGHT in pixels (e.g. 1280x720), got '" + text + "'");
  }
  *width_px = static_cast<int>(w);
  *height_px = static_cast<int>(h);
}

bool RenderOptions::IsValid(std::string* why) const {
  // 8192 is far above any video we make and keeps one frame under 256 MB; 16 leaves room for a pane.
  if (width_px < 16 || width_px > 8192 || height_px < 16 || height_px > 8192) {
    *why = "size: expected 16..8192 x 16..8192 pixels, got " + std::to_string(width_px) + "x" +
           std::to_string(height_px);
    return false;
  }
  if (width_px % 2 != 0 || height_px % 2 != 0) {
    // H.264 with yuv420p needs even dimensions.
    *why = "size: expected even width and height (H.264 yuv420p), got " + std::to_string(width_px) + "x" +
           std::to_string(height_px);
    return false;
  }
  if (!(font_px >= 6.0 && font_px <= 200.0)) {
    *why = "font_px: expected 6..200, got " + std::to_string(font_px);
    return false;
  }
  if (!(trail_s >= 0.0)) {
    *why = "trail: expected seconds >= 0 (0 = the whole history), got " + std::to_string(trail_s);
    return false;
  }
  if (font_path.empty()) {
    *why = "font_path: expected a TrueType file, got ''";
    return false;
  }
  return true;
}

Eigen::Vector4f RayColor(core::Condition condition, bool lost) {
  if (lost) return {0.50f, 0.50f, 0.53f, 1.f};
  switch (condition) {
    case core::Condition::kLos: return {0.10f, 0.72f, 0.22f, 1.f};
    case core::Condition::kNlosSoft: return {1.00f, 0.55f, 0.00f, 1.f};
    case core::Condition::kNlosHard: return {0.85f, 0.05f, 0.60f, 1.f};
    case core::Condition::kUnknown: break;
  }
  return {0.30f, 0.45f, 0.95f, 1.f};
}

Eigen::AlignedBox3d SceneExtent(const core::StaticSceneSnapshot& scene) {
  Eigen::AlignedBox3d box;
  for (const auto* shapes : {&scene.walls, &scene.obstacles}) {
    for (const auto& s : *shapes) {
      Eigen::Vector3d half = 0.5 * s.size_m;
      if (s.kind != core::ShapeSnapshot::Kind::kBox) half = Eigen::Vector3d(s.size_m.x(), s.size_m.x(), 0.5 * s.size_m.z());
      if (s.kind == core::ShapeSnapshot::Kind::kSphere) half = Eigen::Vector3d::Constant(s.size_m.x());
      if (s.kind == core::ShapeSnapshot::Kind::kCapsule) half.z() += s.size_m.x();
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d corner((k & 1) ? half.x() : -half.x(), (k & 2) ? half.y() : -half.y(),
                                     (k & 4) ? half.z() : -half.z());
        box.extend(s.X_PS * corner);
      }
    }
  }
  for (const auto& a : scene.anchors) box.extend(a.p_WA);
  return box;
}

Eigen::Vector4f BackgroundColor() { return {0.80f, 0.83f, 0.87f, 1.f}; }

}  // namespace uwb::renders
