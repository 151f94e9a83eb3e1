#include "renders/internal/frame_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "core/error.h"

namespace uwb::renders::internal {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

}  // namespace

Matrix4d Ortho(double l, double r, double b, double t, double n, double f) {
  Matrix4d m = Matrix4d::Zero();
  m(0, 0) = 2 / (r - l);
  m(1, 1) = 2 / (t - b);
  m(2, 2) = -2 / (f - n);
  m(0, 3) = -(r + l) / (r - l);
  m(1, 3) = -(t + b) / (t - b);
  m(2, 3) = -(f + n) / (f - n);
  m(3, 3) = 1;
  return m;
}

Matrix4d Perspective(double fovy_rad, double aspect, double n, double f) {
  const double c = 1.0 / std::tan(fovy_rad / 2);
  Matrix4d m = Matrix4d::Zero();
  m(0, 0) = c / aspect;
  m(1, 1) = c;
  m(2, 2) = (f + n) / (n - f);
  m(2, 3) = 2 * f * n / (n - f);
  m(3, 2) = -1;
  return m;
}

Matrix4d LookAt(const Vector3d& eye_W, const Vector3d& target_W, const Vector3d& up_W) {
  const Vector3d f = (target_W - eye_W).normalized();
  const Vector3d s = f.cross(up_W).normalized();
  const Vector3d u = s.cross(f);
  Matrix4d m = Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye_W);
  m(1, 3) = -u.dot(eye_W);
  m(2, 3) = f.dot(eye_W);
  return m;
}

double NiceStep(double px_per_m, double min_px) {
  for (double step : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) {
    if (step * px_per_m >= min_px) return step;
  }
  return 100.0;
}

Eigen::AlignedBox3d FitBounds(const core::StaticSceneSnapshot& scene) {
  Eigen::AlignedBox3d b = SceneExtent(scene);
  if (b.isEmpty() || !b.min().allFinite() || !b.max().allFinite()) {
    b = Eigen::AlignedBox3d(Vector3d(-5, -5, 0), Vector3d(5, 5, 3));
  }
  // A floor plan without height (anchors only, all at one z) still needs a box the 3D camera can frame.
  if (b.sizes().z() < 0.5) b.extend(Vector3d(b.min().x(), b.min().y(), b.min().z() + 2.5));
  return b;
}

FrameLayout MakeFrameLayout(const RenderOptions& options, const core::StaticSceneSnapshot& scene) {
  return MakeFrameLayout(options, scene, 0);
}

LegendRows LayOutLegendRows(const std::vector<float>& label_w_px, float width_px, double font_px) {
  const float f = static_cast<float>(font_px);
  LegendRows rows;
  rows.row_h_px = 1.35f * f;
  const float pad = 10.f;
  float x = pad, y = 0.3f * rows.row_h_px;
  for (float w : label_w_px) {
    // Swatch (8 px in, 1.8 font long), 6 px, the label, then a gap of 1.5 font before the next entry.
    const float entry_w = 14.f + 1.8f * f + w + 1.5f * f;
    if (x > pad && x + entry_w > width_px - pad) {
      x = pad;
      y += rows.row_h_px;
    }
    rows.offset_px.emplace_back(x, y);
    x += entry_w;
  }
  rows.h_px = y + rows.row_h_px + 0.3f * rows.row_h_px;
  return rows;
}

FrameLayout MakeFrameLayout(const RenderOptions& options, const core::StaticSceneSnapshot& scene,
                            int legend_band_h_px) {
  std::string why;
  UWB_CHECK_MSG(options.IsValid(&why), why);
  FrameLayout layout;
  layout.legend_band_h_px = legend_band_h_px;
  const int W = options.width_px, H = options.height_px;
  layout.width_px = W;
  layout.height_px = H;
  layout.hud_line_px = static_cast<int>(std::ceil(options.font_px * 1.45));
  layout.hud_h_px = 2 * layout.hud_line_px + 8;
  layout.bounds_W = FitBounds(scene);
  const Eigen::AlignedBox3d& b = layout.bounds_W;
  layout.grid_min_W = Vector3d(std::floor(b.min().x()), std::floor(b.min().y()), 0);
  layout.grid_max_W = Vector3d(std::ceil(b.max().x()), std::ceil(b.max().y()), 0);

  UWB_CHECK(legend_band_h_px >= 0);
  const int ph = std::max(8, H - layout.hud_h_px - legend_band_h_px);
  std::vector<std::pair<View, int>> kinds;
  if (options.view == View::kBoth) {
    kinds = {{View::kTop, 0}, {View::k3d, W / 2}};
  } else {
    kinds = {{options.view, 0}};
  }
  const int pw = options.view == View::kBoth ? W / 2 : W;
  const Vector3d c = b.center();
  for (const auto& [kind, x] : kinds) {
    PaneLayout p;
    p.kind = kind;
    p.x = x;
    p.y = legend_band_h_px;
    p.w = pw;
    p.h = ph;
    const double aspect = static_cast<double>(pw) / ph;
    if (kind == View::kTop) {
      // Room around the scene for the metre labels.
      const double margin = 0.08 * std::max(b.sizes().x(), b.sizes().y()) + 0.6;
      const double wx = b.sizes().x() + 2 * margin, wy = b.sizes().y() + 2 * margin;
      const double half_w = std::max(wx, wy * aspect) / 2, half_h = half_w / aspect;
      p.eye_W = Vector3d(c.x(), c.y(), b.max().z() + 10);
      p.view = LookAt(p.eye_W, Vector3d(c.x(), c.y(), 0), Vector3d::UnitY());
      p.projection = Ortho(-half_w, half_w, -half_h, half_h, 0.1, b.max().z() - b.min().z() + 30);
      p.label_step_m = NiceStep(pw / (2 * half_w), 3.2 * options.font_px);
    } else {
      const double fovy = 40 * kPi / 180;
      const double fov = std::min(fovy, 2 * std::atan(std::tan(fovy / 2) * aspect));
      const double radius = 0.5 * Vector3d(b.sizes().x(), b.sizes().y(), 0.5 * b.sizes().z()).norm();
      // Wide panes crop the near corners less than narrow ones, so they can sit closer.
      const double dist = (aspect > 1.3 ? 0.92 : 1.08) * radius / std::sin(fov / 2);
      const double az = -112 * kPi / 180, el = 48 * kPi / 180;
      const Vector3d target(c.x(), c.y(), b.min().z() + 0.15 * b.sizes().z());
      p.eye_W = target + dist * Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      p.view = LookAt(p.eye_W, target, Vector3d::UnitZ());
      p.projection = Perspective(fovy, aspect, 0.05 * dist, 4 * dist);
      const double extent = std::max(b.sizes().x(), b.sizes().y());
      p.label_step_m = extent <= 14 ? 1 : extent <= 30 ? 2 : extent <= 70 ? 5 : 10;
    }
    // The labels are fixed for the renderer's life, so they are projected once here.
    const double step = p.label_step_m;
    const Vector3d& g0 = layout.grid_min_W;
    const Vector3d& g1 = layout.grid_max_W;
    Eigen::Vector2d px;
    for (double gx = std::ceil(g0.x() / step) * step; gx <= g1.x() + 1e-9; gx += step) {
      if (ProjectToPixel(p, H, Vector3d(gx, g0.y(), 0), &px)) p.x_ticks.push_back({gx, px});
    }
    for (double gy = std::ceil(g0.y() / step) * step; gy <= g1.y() + 1e-9; gy += step) {
      if (ProjectToPixel(p, H, Vector3d(g0.x(), gy, 0), &px)) p.y_ticks.push_back({gy, px});
    }
    layout.panes.push_back(std::move(p));
  }
  return layout;
}

const PaneLayout* FindPane(const FrameLayout& layout, View kind) {
  for (const PaneLayout& pane : layout.panes) {
    if (pane.kind == kind) return &pane;
  }
  return nullptr;
}

bool ProjectToPixel(const PaneLayout& pane, int frame_height_px, const Vector3d& p_W, Eigen::Vector2d* px) {
  const Eigen::Vector4d clip = pane.projection * pane.view * p_W.homogeneous();
  if (clip.w() <= 1e-9) return false;
  const double nx = clip.x() / clip.w(), ny = clip.y() / clip.w();
  const double wx = pane.x + (nx + 1) / 2 * pane.w;
  const double wy = pane.y + (ny + 1) / 2 * pane.h;
  *px = Eigen::Vector2d(wx, frame_height_px - wy);
  return true;
}

bool ProjectToPixel(const FrameLayout& layout, View kind, const Vector3d& p_W, Eigen::Vector2d* px) {
  const PaneLayout* pane = FindPane(layout, kind);
  return pane != nullptr && ProjectToPixel(*pane, layout.height_px, p_W, px);
}

double FarToNearKey(const PaneLayout& pane, const core::ShapeSnapshot& shape_W) {
  const Vector3d c = shape_W.X_PS.translation();
  return pane.kind == View::kTop ? -(c.z() + shape_W.size_m.z() / 2) : (c - pane.eye_W).norm();
}

LegendBox MeasureLegend(float max_label_w_px, std::size_t n_entries, double font_px) {
  LegendBox box;
  box.row_h_px = 1.35f * static_cast<float>(font_px);
  box.w_px = max_label_w_px + 3.4f * static_cast<float>(font_px);
  box.h_px = box.row_h_px * n_entries + 0.6f * box.row_h_px;
  return box;
}

Eigen::Vector2f PlaceLegend(const FrameLayout& layout, float box_w_px, float box_h_px) {
  const float m = 10.f;
  std::vector<std::pair<float, float>> corners;
  for (const PaneLayout& pane : layout.panes) {
    // In `both`, the 3-D pane is left whole: its perspective fills its corners with the scene.
    if (layout.panes.size() > 1 && pane.kind != View::kTop) continue;
    const float x0 = static_cast<float>(pane.x) + m, x1 = static_cast<float>(pane.x + pane.w) - m - box_w_px;
    const float y0 = static_cast<float>(layout.hud_h_px) + m;
    const float y1 = static_cast<float>(layout.height_px - layout.legend_band_h_px) - m - box_h_px;
    corners.insert(corners.end(), {{x0, y1}, {x1, y1}, {x0, y0}, {x1, y0}});
  }
  // Sample the floor and the wall tops: what the legend should hide least of.
  std::vector<Eigen::Vector2d> samples;
  const Eigen::AlignedBox3d& b = layout.bounds_W;
  for (const PaneLayout& pane : layout.panes) {
    for (int i = 0; i <= 24; ++i) {
      for (int j = 0; j <= 24; ++j) {
        for (double z : {b.min().z(), b.max().z()}) {
          const Vector3d p(b.min().x() + b.sizes().x() * i / 24.0, b.min().y() + b.sizes().y() * j / 24.0, z);
          Eigen::Vector2d px;
          if (ProjectToPixel(pane, layout.height_px, p, &px)) samples.push_back(px);
        }
      }
    }
  }
  Eigen::Vector2f best_xy(m, m);
  long best = -1;
  for (const auto& [x, y] : corners) {
    long covered = 0;
    for (const auto& px : samples) {
      covered += (px.x() >= x && px.x() <= x + box_w_px && px.y() >= y && px.y() <= y + box_h_px) ? 1 : 0;
    }
    if (best < 0 || covered < best) {
      best = covered;
      best_xy = Eigen::Vector2f(x, y);
    }
  }
  return best_xy;
}

bool EdgeArrowFor(const PaneLayout& pane, int frame_height_px, const Vector3d& p_W, double inset_px,
                  EdgeArrow* arrow) {
  Eigen::Vector2d px;
  if (!ProjectToPixel(pane, frame_height_px, p_W, &px)) return false;
  // The pane in frame pixels (rows down), shrunk by the inset.
  const double x0 = pane.x + inset_px, x1 = pane.x + pane.w - inset_px;
  const double y0 = frame_height_px - (pane.y + pane.h) + inset_px, y1 = frame_height_px - pane.y - inset_px;
  if (px.x() >= x0 && px.x() <= x1 && px.y() >= y0 && px.y() <= y1) return false;
  const Eigen::Vector2d c(0.5 * (x0 + x1), 0.5 * (y0 + y1));
  const Eigen::Vector2d d = (px - c).normalized();
  double t = std::numeric_limits<double>::infinity();
  if (std::abs(d.x()) > 1e-12) t = std::min(t, 0.5 * (x1 - x0) / std::abs(d.x()));
  if (std::abs(d.y()) > 1e-12) t = std::min(t, 0.5 * (y1 - y0) / std::abs(d.y()));
  arrow->tip_px = c + t * d;
  arrow->direction = d;
  return true;
}

double RobotMarkerRadiusM(const FrameLayout& layout) {
  const Eigen::Vector3d size = layout.bounds_W.sizes();
  return std::max(0.35, 0.025 * std::max(size.x(), size.y()));
}

}  // namespace uwb::renders::internal
