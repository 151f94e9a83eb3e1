// The OSMesa backend of FrameRenderer: legacy fixed-function GL, which llvmpipe runs fast enough for
// 1280x720 at well over video rate. Static geometry lives in display lists built once; per frame only
// the robot, people, rays, trails and text are issued. Where things go (cameras, panes, labels, legend)
// is internal/frame_layout's pure math; this file only draws.
#include <GL/gl.h>
#include <GL/osmesa.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "renders/frame_renderer.h"
#include "renders/internal/frame_layout.h"
#include "renders/internal/gl_text.h"

namespace uwb::renders {
namespace {

using core::ShapeSnapshot;
using internal::PaneLayout;
using Eigen::Matrix4d;
using Eigen::Vector3d;
using Eigen::Vector4f;

constexpr double kPi = 3.14159265358979323846;
constexpr int kSlices = 24;  // around cylinders and spheres: smooth at 720p, cheap on llvmpipe
constexpr int kStacks = 12;

// Transform of a unit mesh (box of side 1, cylinder of radius 1 and length 1, sphere of radius 1)
// into the shape's extents.
Matrix4d ScaledPose(const Eigen::Isometry3d& X, const Vector3d& scale) {
  Matrix4d m = X.matrix();
  m.block<3, 3>(0, 0) = m.block<3, 3>(0, 0) * scale.asDiagonal();
  return m;
}

void Color(const Vector4f& c) { glColor4f(c[0], c[1], c[2], c[3]); }

// A quad (-u-v, +u-v, +u+v, -u+v) around n/2; counter-clockwise seen from outside when u x v = n.
void BoxFace(const Vector3d& n, const Vector3d& u, const Vector3d& v) {
  glNormal3d(n.x(), n.y(), n.z());
  const Vector3d c = 0.5 * n;
  for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    const Vector3d p = c + 0.5 * (a * u + b * v);
    glVertex3d(p.x(), p.y(), p.z());
  }
}

void EmitUnitBox() {
  const Vector3d X = Vector3d::UnitX(), Y = Vector3d::UnitY(), Z = Vector3d::UnitZ();
  glBegin(GL_QUADS);
  BoxFace(X, Y, Z);
  BoxFace(-X, Z, Y);
  BoxFace(Y, Z, X);
  BoxFace(-Y, X, Z);
  BoxFace(Z, X, Y);
  BoxFace(-Z, Y, X);
  glEnd();
}

void EmitUnitBoxEdges() {
  glBegin(GL_LINES);
  for (int axis = 0; axis < 3; ++axis) {
    for (int a : {-1, 1}) {
      for (int b : {-1, 1}) {
        Vector3d p0, p1;
        p0[axis] = -0.5;
        p1[axis] = 0.5;
        p0[(axis + 1) % 3] = p1[(axis + 1) % 3] = 0.5 * a;
        p0[(axis + 2) % 3] = p1[(axis + 2) % 3] = 0.5 * b;
        glVertex3d(p0.x(), p0.y(), p0.z());
        glVertex3d(p1.x(), p1.y(), p1.z());
      }
    }
  }
  glEnd();
}

void EmitUnitCylinder() {
  glBegin(GL_QUADS);
  for (int i = 0; i < kSlices; ++i) {
    const double a0 = 2 * kPi * i / kSlices, a1 = 2 * kPi * (i + 1) / kSlices;
    const double c0 = std::cos(a0), s0 = std::sin(a0), c1 = std::cos(a1), s1 = std::sin(a1);
    glNormal3d(c0, s0, 0); glVertex3d(c0, s0, -0.5);
    glNormal3d(c1, s1, 0); glVertex3d(c1, s1, -0.5);
    glNormal3d(c1, s1, 0); glVertex3d(c1, s1, 0.5);
    glNormal3d(c0, s0, 0); glVertex3d(c0, s0, 0.5);
  }
  glEnd();
  for (int side : {1, -1}) {
    glBegin(GL_TRIANGLE_FAN);
    glNormal3d(0, 0, side);
    glVertex3d(0, 0, 0.5 * side);
    for (int i = 0; i <= kSlices; ++i) {
      const double a = side * 2 * kPi * i / kSlices;
      glVertex3d(std::cos(a), std::sin(a), 0.5 * side);
    }
    glEnd();
  }
}

void EmitUnitCircles() {
  for (double z : {-0.5, 0.5}) {
    glBegin(GL_LINE_LOOP);
    for (int i = 0; i < kSlices; ++i) {
      const double a = 2 * kPi * i / kSlices;
      glVertex3d(std::cos(a), std::sin(a), z);
    }
    glEnd();
  }
}

void EmitUnitSphere() {
  glBegin(GL_QUADS);
  for (int j = 0; j < kStacks; ++j) {
    const double l0 = -kPi / 2 + kPi * j / kStacks, l1 = -kPi / 2 + kPi * (j + 1) / kStacks;
    for (int i = 0; i < kSlices; ++i) {
      const double a0 = 2 * kPi * i / kSlices, a1 = 2 * kPi * (i + 1) / kSlices;
      for (const auto& [lat, lon] : {std::pair{l0, a0}, {l0, a1}, {l1, a1}, {l1, a0}}) {
        const double x = std::cos(lat) * std::cos(lon), y = std::cos(lat) * std::sin(lon), z = std::sin(lat);
        glNormal3d(x, y, z);
        glVertex3d(x, y, z);
      }
    }
  }
  glEnd();
}

class GlFrameRenderer final : public FrameRenderer {
 public:
  GlFrameRenderer(const RenderOptions& options, SceneContent content)
      : options_(options), content_(std::move(content)) {
    std::string why;
    if (!options_.IsValid(&why)) core::ThrowInputError("render options", why);
    const int w = options_.width_px, h = options_.height_px;
    pixels_.assign(static_cast<size_t>(w) * h * 4, 0);
    context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (context_ == nullptr) core::ThrowInputError("render", "OSMesa: cannot create an off-screen GL context");
    if (!OSMesaMakeCurrent(context_, pixels_.data(), GL_UNSIGNED_BYTE, w, h)) {
      OSMesaDestroyContext(context_);
      context_ = nullptr;
      core::ThrowInputError("render", "OSMesa: cannot bind a " + std::to_string(w) + "x" + std::to_string(h) +
                                          " buffer (too large for this GL?)");
    }
    // Top row first in memory, as PNG and ffmpeg's rawvideo expect: no flip on read-back.
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    try {
      font_ = std::make_unique<internal::GlFont>(options_.font_path, static_cast<float>(options_.font_px));
    } catch (...) {
      OSMesaDestroyContext(context_);
      context_ = nullptr;
      throw;
    }
    BuildLegendEntries();
    // In `both`, the legend gets a band of its own under the two panes, so it covers neither.
    int band_h = 0;
    if (options_.view == View::kBoth) {
      std::vector<float> widths;
      for (const auto& e : legend_) widths.push_back(font_->Width(e.name));
      legend_rows_ = internal::LayOutLegendRows(widths, static_cast<float>(options_.width_px), options_.font_px);
      band_h = std::min(static_cast<int>(std::ceil(legend_rows_.h_px)), options_.height_px / 3);
    }
    layout_ = internal::MakeFrameLayout(options_, content_.scene, band_h);
    BuildUnitMeshes();
    BuildStaticLists();
    for (const PaneLayout& pane : layout_.panes) walls_lists_.push_back(BuildWallsList(pane));
    PlaceLegendPanel();
    hud_.reserve(512);
  }

  ~GlFrameRenderer() override {
    if (context_ != nullptr) {
      OSMesaMakeCurrent(context_, pixels_.data(), GL_UNSIGNED_BYTE, options_.width_px, options_.height_px);
      font_.reset();
      OSMesaDestroyContext(context_);
    }
  }

  int width_px() const override { return options_.width_px; }
  int height_px() const override { return options_.height_px; }

  bool ProjectToPixel(View pane_kind, const Vector3d& p_W, Eigen::Vector2d* px) const override {
    return internal::ProjectToPixel(layout_, pane_kind, p_W, px);
  }

  const std::vector<std::uint8_t>& Render(const core::FrameSnapshot& frame, const FrameText& text) override {
    OSMesaMakeCurrent(context_, pixels_.data(), GL_UNSIGNED_BYTE, options_.width_px, options_.height_px);
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    const Vector4f bg = BackgroundColor();
    glViewport(0, 0, options_.width_px, options_.height_px);
    glDisable(GL_SCISSOR_TEST);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glClearColor(bg[0], bg[1], bg[2], 1.f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    // Keep destination alpha at 1 so blended pixels stay opaque in PNGs.
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);
    for (size_t i = 0; i < layout_.panes.size(); ++i) DrawPane(layout_.panes[i], walls_lists_[i], frame);
    DrawOverlay(frame, text);
    glFinish();
    return pixels_;
  }

 private:
  void BuildUnitMeshes() {
    box_ = glGenLists(5);
    box_edges_ = box_ + 1;
    cylinder_ = box_ + 2;
    circles_ = box_ + 3;
    sphere_ = box_ + 4;
    glNewList(box_, GL_COMPILE); EmitUnitBox(); glEndList();
    glNewList(box_edges_, GL_COMPILE); EmitUnitBoxEdges(); glEndList();
    glNewList(cylinder_, GL_COMPILE); EmitUnitCylinder(); glEndList();
    glNewList(circles_, GL_COMPILE); EmitUnitCircles(); glEndList();
    glNewList(sphere_, GL_COMPILE); EmitUnitSphere(); glEndList();
  }

  void DrawShape(const ShapeSnapshot& s, const Eigen::Isometry3d& X_WP) const {
    const Eigen::Isometry3d X = X_WP * s.X_PS;
    const Vector3d& e = s.size_m;
    glPushMatrix();
    switch (s.kind) {
      case ShapeSnapshot::Kind::kBox:
        glMultMatrixd(ScaledPose(X, e).data());
        glCallList(box_);
        break;
      case ShapeSnapshot::Kind::kCylinder:
        glMultMatrixd(ScaledPose(X, Vector3d(e.x(), e.x(), e.z())).data());
        glCallList(cylinder_);
        break;
      case ShapeSnapshot::Kind::kSphere:
        glMultMatrixd(ScaledPose(X, Vector3d::Constant(e.x())).data());
        glCallList(sphere_);
        break;
      case ShapeSnapshot::Kind::kCapsule: {
        const double r = e.x(), half = e.z() / 2;
        glMultMatrixd(X.matrix().data());
        glPushMatrix();
        glScaled(r, r, e.z());
        glCallList(cylinder_);
        glPopMatrix();
        for (double z : {-half, half}) {
          glPushMatrix();
          glTranslated(0, 0, z);
          glScaled(r, r, r);
          glCallList(sphere_);
          glPopMatrix();
        }
        break;
      }
    }
    glPopMatrix();
  }

  void DrawShapeEdges(const ShapeSnapshot& s) const {
    const Vector3d& e = s.size_m;
    glPushMatrix();
    if (s.kind == ShapeSnapshot::Kind::kBox) {
      glMultMatrixd(ScaledPose(s.X_PS, e).data());
      glCallList(box_edges_);
    } else if (s.kind == ShapeSnapshot::Kind::kCylinder) {
      glMultMatrixd(ScaledPose(s.X_PS, Vector3d(e.x(), e.x(), e.z())).data());
      glCallList(circles_);
    }
    glPopMatrix();
  }

  void BuildStaticLists() {
    const auto& sc = content_.scene;
    const double x0 = layout_.grid_min_W.x(), x1 = layout_.grid_max_W.x();
    const double y0 = layout_.grid_min_W.y(), y1 = layout_.grid_max_W.y();
    floor_ = glGenLists(1);
    glNewList(floor_, GL_COMPILE);
    glDisable(GL_LIGHTING);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.f, 1.f);
    glColor4f(0.96f, 0.96f, 0.94f, 1.f);
    glBegin(GL_QUADS);
    glVertex3d(x0, y0, 0); glVertex3d(x1, y0, 0); glVertex3d(x1, y1, 0); glVertex3d(x0, y1, 0);
    glEnd();
    glDisable(GL_POLYGON_OFFSET_FILL);
    // One line per metre, darker every five metres.
    for (int pass = 0; pass < 2; ++pass) {
      glLineWidth(pass == 0 ? 1.f : 2.f);
      if (pass == 0) glColor4f(0.78f, 0.79f, 0.80f, 1.f);
      else glColor4f(0.55f, 0.56f, 0.58f, 1.f);
      glBegin(GL_LINES);
      for (double x = x0; x <= x1 + 1e-9; x += 1) {
        if ((std::fmod(std::fabs(x), 5.0) < 1e-9) != (pass == 1)) continue;
        glVertex3d(x, y0, 0); glVertex3d(x, y1, 0);
      }
      for (double y = y0; y <= y1 + 1e-9; y += 1) {
        if ((std::fmod(std::fabs(y), 5.0) < 1e-9) != (pass == 1)) continue;
        glVertex3d(x0, y, 0); glVertex3d(x1, y, 0);
      }
      glEnd();
    }
    glLineWidth(1.f);
    glEndList();

    anchors_ = glGenLists(1);
    glNewList(anchors_, GL_COMPILE);
    glEnable(GL_LIGHTING);
    for (const auto& a : sc.anchors) {
      ShapeSnapshot s;
      s.kind = ShapeSnapshot::Kind::kBox;
      s.X_PS.translation() = a.p_WA;
      s.size_m = Vector3d(0.16, 0.16, 0.22);
      Color(Vector4f(0.08f, 0.15f, 0.45f, 1.f));
      DrawShape(s, Eigen::Isometry3d::Identity());
    }
    glDisable(GL_LIGHTING);
    glEndList();

    robot_ = glGenLists(1);
    glNewList(robot_, GL_COMPILE);
    for (const auto& s : content_.robot_shapes_R) {
      Color(s.rgba);
      DrawShape(s, Eigen::Isometry3d::Identity());
    }
    glEndList();
  }

  // Translucent solids for one camera, sorted far to near so blending composes correctly.
  GLuint BuildWallsList(const PaneLayout& pane) {
    struct Item { const ShapeSnapshot* s; double key; float max_alpha; };
    std::vector<Item> items;
    const auto& sc = content_.scene;
    // Walls at most 55 % opaque and obstacles 70 %, so rays stay visible through them.
    for (const auto& s : sc.walls) items.push_back({&s, 0.0, 0.55f});
    for (const auto& s : sc.obstacles) items.push_back({&s, 0.0, 0.70f});
    for (auto& it : items) it.key = internal::FarToNearKey(pane, *it.s);
    std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.key > b.key; });
    const GLuint list = glGenLists(1);
    glNewList(list, GL_COMPILE);
    glEnable(GL_LIGHTING);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glDepthMask(GL_FALSE);
    for (const auto& it : items) {
      Vector4f c = it.s->rgba;
      c[3] = std::min(c[3], it.max_alpha);
      Color(c);
      DrawShape(*it.s, Eigen::Isometry3d::Identity());
    }
    glDisable(GL_CULL_FACE);
    glDisable(GL_LIGHTING);
    glLineWidth(1.f);
    for (const auto& it : items) {
      const Vector4f& c = it.s->rgba;
      glColor4f(0.55f * c[0], 0.55f * c[1], 0.55f * c[2], 0.9f);
      DrawShapeEdges(*it.s);
    }
    glDepthMask(GL_TRUE);
    glEndList();
    return list;
  }

  void BuildLegendEntries() {
    legend_ = {
        {"LOS", RayColor(core::Condition::kLos, false), false},
        {"NLOS through wall", RayColor(core::Condition::kNlosSoft, false), false},
        {"NLOS via reflection", RayColor(core::Condition::kNlosHard, false), false},
        {"lost", RayColor(core::Condition::kUnknown, true), true},
    };
    for (const auto& t : content_.trails) legend_.push_back({t.name + " trail", t.rgba, false});
  }

  void PlaceLegendPanel() {
    float lw = 0.f;
    for (const auto& e : legend_) lw = std::max(lw, font_->Width(e.name));
    legend_box_ = internal::MeasureLegend(lw, legend_.size(), options_.font_px);
    // In the frame corner that hides the least of the scene.
    legend_xy_ = internal::PlaceLegend(layout_, legend_box_.w_px, legend_box_.h_px);
  }

  void SetupLights() const {
    glEnable(GL_NORMALIZE);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    const float ambient[4] = {0.45f, 0.45f, 0.45f, 1.f};
    const float diffuse[4] = {0.62f, 0.62f, 0.62f, 1.f};
    const float zero[4] = {0.f, 0.f, 0.f, 1.f};
    // Directional light from above, slightly in front-left: vertical faces get distinct shades.
    const float dir[4] = {-0.35f, -0.55f, 0.76f, 0.f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, zero);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
    glLightfv(GL_LIGHT0, GL_SPECULAR, zero);
    glLightfv(GL_LIGHT0, GL_POSITION, dir);
    glEnable(GL_LIGHT0);
  }

  void DrawPane(const PaneLayout& pane, GLuint walls_list, const core::FrameSnapshot& frame) {
    glViewport(pane.x, pane.y, pane.w, pane.h);
    glScissor(pane.x, pane.y, pane.w, pane.h);
    glEnable(GL_SCISSOR_TEST);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(pane.projection.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(pane.view.data());
    SetupLights();
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glShadeModel(GL_SMOOTH);

    glCallList(floor_);
    glCallList(anchors_);

    glEnable(GL_LIGHTING);
    glPushMatrix();
    glMultMatrixd(frame.X_WR.matrix().data());
    glCallList(robot_);
    glPopMatrix();
    for (const auto& person : frame.people) {
      Color(person.rgba);
      DrawShape(person, Eigen::Isometry3d::Identity());
    }
    glDisable(GL_LIGHTING);

    // Trails, drawn up to the frame's time.
    glEnableClientState(GL_VERTEX_ARRAY);
    glLineWidth(2.5f);
    for (const auto& trail : content_.trails) {
      const auto end = std::upper_bound(trail.t_s.begin(), trail.t_s.end(), frame.t_s);
      const auto begin = options_.trail_s > 0
                             ? std::lower_bound(trail.t_s.begin(), end, frame.t_s - options_.trail_s)
                             : trail.t_s.begin();
      const int first = static_cast<int>(begin - trail.t_s.begin());
      const int n = static_cast<int>(end - begin);
      if (n < 2) continue;
      Color(trail.rgba);
      glVertexPointer(3, GL_DOUBLE, sizeof(Vector3d), trail.points_W.data());
      // One strip per run between the trail's breaks: no line across failed epochs or a pause.
      int from = first;
      const int last = first + n;
      for (auto it = std::upper_bound(trail.breaks.begin(), trail.breaks.end(), static_cast<size_t>(first));
           it != trail.breaks.end() && static_cast<int>(*it) < last; ++it) {
        if (static_cast<int>(*it) - from >= 2) glDrawArrays(GL_LINE_STRIP, from, static_cast<int>(*it) - from);
        from = static_cast<int>(*it);
      }
      if (last - from >= 2) glDrawArrays(GL_LINE_STRIP, from, last - from);
    }
    glDisableClientState(GL_VERTEX_ARRAY);

    // Rays, one per anchor.
    glLineWidth(3.f);
    for (const auto& ray : frame.rays) {
      Color(RayColor(ray.condition, ray.lost));
      if (ray.lost) {
        glEnable(GL_LINE_STIPPLE);
        glLineStipple(3, 0x0F0F);
      }
      glBegin(GL_LINE_STRIP);
      glVertex3d(ray.p_WT.x(), ray.p_WT.y(), ray.p_WT.z());
      if (!ray.lost && ray.condition == core::Condition::kNlosHard && ray.p_WReflection.allFinite()) {
        glVertex3d(ray.p_WReflection.x(), ray.p_WReflection.y(), ray.p_WReflection.z());
      }
      glVertex3d(ray.p_WA.x(), ray.p_WA.y(), ray.p_WA.z());
      glEnd();
      if (ray.lost) glDisable(GL_LINE_STIPPLE);
    }
    glLineWidth(1.f);
    DrawRobotMarker(frame.X_WR);

    glCallList(walls_list);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_SCISSOR_TEST);
  }

  // A disc on the floor around the robot, sized to the scene (the robot itself is a few pixels on a large
  // floor), with a line along its heading.
  void DrawRobotMarker(const Eigen::Isometry3d& X_WR) const {
    const double r = internal::RobotMarkerRadiusM(layout_);
    const Vector3d c(X_WR.translation().x(), X_WR.translation().y(), 0.03);
    Vector3d heading = X_WR.linear().col(0);
    heading.z() = 0;
    heading = heading.norm() > 1e-9 ? heading.normalized() : Vector3d::UnitX();
    glDisable(GL_LIGHTING);
    // On top of the trails and rays that pass over it (they run at the tag's height), so it is never lost.
    glDisable(GL_DEPTH_TEST);
    glColor4f(1.f, 0.84f, 0.f, 0.35f);
    glBegin(GL_TRIANGLE_FAN);
    glVertex3d(c.x(), c.y(), c.z());
    for (int i = 0; i <= kSlices; ++i) {
      const double a = 2 * kPi * i / kSlices;
      glVertex3d(c.x() + r * std::cos(a), c.y() + r * std::sin(a), c.z());
    }
    glEnd();
    glLineWidth(2.5f);
    glColor4f(0.15f, 0.12f, 0.02f, 1.f);
    glBegin(GL_LINE_LOOP);
    for (int i = 0; i < kSlices; ++i) {
      const double a = 2 * kPi * i / kSlices;
      glVertex3d(c.x() + r * std::cos(a), c.y() + r * std::sin(a), c.z());
    }
    glEnd();
    glBegin(GL_LINES);
    glVertex3d(c.x(), c.y(), c.z());
    glVertex3d(c.x() + 1.5 * r * heading.x(), c.y() + 1.5 * r * heading.y(), c.z());
    glEnd();
    glLineWidth(1.f);
    glEnable(GL_DEPTH_TEST);
  }

  // Each trail's latest point when it lies outside the pane: an arrow at the pane's edge pointing toward
  // it, in the trail's colour, with the trail's name.
  void DrawOffscreenArrows(const PaneLayout& pane, double t_s) const {
    const float f = static_cast<float>(options_.font_px);
    const float dark[4] = {0.10f, 0.10f, 0.12f, 1.f};
    const float halo[4] = {1.f, 1.f, 1.f, 0.80f};
    placed_tips_.clear();
    for (const Trail& trail : content_.trails) {
      const auto end = std::upper_bound(trail.t_s.begin(), trail.t_s.end(), t_s);
      if (end == trail.t_s.begin()) continue;
      const size_t k = static_cast<size_t>(end - trail.t_s.begin()) - 1;
      // An estimate older than the trail is no longer shown, so it gets no arrow either.
      if (options_.trail_s > 0 && t_s - trail.t_s[k] > options_.trail_s) continue;
      internal::EdgeArrow arrow;
      if (!internal::EdgeArrowFor(pane, layout_.height_px, trail.points_W[k], 1.2 * f, &arrow)) continue;
      Eigen::Vector2f tip = arrow.tip_px.cast<float>();
      const Eigen::Vector2f d = arrow.direction.cast<float>();
      const Eigen::Vector2f n(-d.y(), d.x());
      // Estimates off in the same direction would stack their arrows: move later ones along the edge.
      for (int tries = 0; tries < 8; ++tries) {
        const bool clash = std::any_of(placed_tips_.begin(), placed_tips_.end(),
                                       [&](const Eigen::Vector2f& q) { return (q - tip).norm() < 2.2f * f; });
        if (!clash) break;
        tip += 2.2f * f * n;
      }
      placed_tips_.push_back(tip);
      const float len = 1.7f * f, half = 0.65f * f;
      const Eigen::Vector2f b0 = tip - len * d + half * n, b1 = tip - len * d - half * n;
      glColor4f(trail.rgba[0], trail.rgba[1], trail.rgba[2], 1.f);
      glBegin(GL_TRIANGLES);
      glVertex2f(tip.x(), tip.y()); glVertex2f(b0.x(), b0.y()); glVertex2f(b1.x(), b1.y());
      glEnd();
      glLineWidth(1.5f);
      glColor4fv(dark);
      glBegin(GL_LINE_LOOP);
      glVertex2f(tip.x(), tip.y()); glVertex2f(b0.x(), b0.y()); glVertex2f(b1.x(), b1.y());
      glEnd();
      glLineWidth(1.f);
      const float w = font_->Width(trail.name);
      const Eigen::Vector2f a = tip - (len + 0.5f * f) * d;
      const float lx = a.x() - (d.x() > 0.3f ? w : d.x() < -0.3f ? 0.f : 0.5f * w);
      const float ly = a.y() + (d.y() > 0.3f ? 0.f : d.y() < -0.3f ? f : 0.35f * f);
      Label(lx, ly, trail.name.c_str(), dark, halo);
    }
  }

  // Switches to a pixel projection over the whole frame: x right, y down, origin at the top left.
  void PixelProjection() const {
    glViewport(0, 0, options_.width_px, options_.height_px);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, options_.width_px, options_.height_px, 0, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_LIGHTING);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
  }

  static void Rect(float x0, float y0, float x1, float y1, const float rgba[4]) {
    glColor4fv(rgba);
    glBegin(GL_QUADS);
    glVertex2f(x0, y0); glVertex2f(x1, y0); glVertex2f(x1, y1); glVertex2f(x0, y1);
    glEnd();
  }

  void Label(float x, float y, const char* s, const float fg[4], const float bg[4]) const {
    const float w = font_->Width(s), h = font_->pixel_height();
    Rect(x - 2, y - 0.8f * h, x + w + 2, y + 0.28f * h, bg);
    font_->Draw(x, y, s, fg);
  }

  void DrawOverlay(const core::FrameSnapshot& frame, const FrameText& text) {
    PixelProjection();
    const float dark[4] = {0.10f, 0.10f, 0.12f, 1.f};
    const float halo[4] = {1.f, 1.f, 1.f, 0.72f};
    const float none[4] = {0.f, 0.f, 0.f, 0.f};
    char buf[160];
    const auto& sc = content_.scene;
    const Vector3d& grid_min = layout_.grid_min_W;
    const Vector3d& grid_max = layout_.grid_max_W;
    const int H = layout_.height_px;
    for (const PaneLayout& pane : layout_.panes) {
      glEnable(GL_SCISSOR_TEST);
      glScissor(pane.x, pane.y, pane.w, pane.h);
      Eigen::Vector2d px;
      // Metre labels along the grid's near edges.
      for (const internal::AxisTick& tick : pane.x_ticks) {
        std::snprintf(buf, sizeof buf, "%g", tick.value_m + 0.0);  // + 0.0 turns -0 into 0
        font_->Draw(static_cast<float>(tick.px.x() - font_->Width(buf) / 2),
                    static_cast<float>(tick.px.y() + 1.1 * options_.font_px), buf, dark);
      }
      for (const internal::AxisTick& tick : pane.y_ticks) {
        std::snprintf(buf, sizeof buf, "%g", tick.value_m + 0.0);
        font_->Draw(static_cast<float>(tick.px.x() - font_->Width(buf) - 0.5 * options_.font_px),
                    static_cast<float>(tick.px.y() + 0.35 * options_.font_px), buf, dark);
      }
      if (internal::ProjectToPixel(pane, H, Vector3d(grid_max.x(), grid_min.y(), 0), &px)) {
        std::snprintf(buf, sizeof buf, "%g", grid_max.x());
        float lx = static_cast<float>(px.x() + font_->Width(buf) / 2 + 0.7 * options_.font_px);
        float ly = static_cast<float>(px.y() + 1.1 * options_.font_px);
        const float lw = font_->Width("x [m]");
        if (lx + lw > pane.x + pane.w - 4) {
          // No room right of the last number: go below the numbers, inside the pane.
          lx = static_cast<float>(pane.x + pane.w - 4) - lw;
          ly += 1.25f * static_cast<float>(options_.font_px);
        }
        font_->Draw(lx, ly, "x [m]", dark);
      }
      if (internal::ProjectToPixel(pane, H, Vector3d(grid_min.x(), grid_max.y(), 0), &px)) {
        font_->Draw(static_cast<float>(px.x() - 1.2 * options_.font_px),
                    static_cast<float>(px.y() - 0.6 * options_.font_px), "y [m]", dark);
      }
      for (const auto& a : sc.anchors) {
        if (!internal::ProjectToPixel(pane, H, a.p_WA, &px)) continue;
        std::snprintf(buf, sizeof buf, "A%d", a.id);
        Label(static_cast<float>(px.x() + 0.6 * options_.font_px), static_cast<float>(px.y() - 0.4 * options_.font_px),
              buf, dark, halo);
      }
      DrawOffscreenArrows(pane, frame.t_s);
      glDisable(GL_SCISSOR_TEST);
    }
    if (layout_.panes.size() == 2) {
      const float line[4] = {0.35f, 0.36f, 0.40f, 1.f};
      const float x = static_cast<float>(layout_.panes[1].x);
      Rect(x - 1, static_cast<float>(layout_.hud_h_px), x + 1,
           static_cast<float>(options_.height_px - layout_.legend_band_h_px), line);
    }
    (void)none;

    // Heads-up lines: time and each method's error; P(LOS) per anchor.
    const float band[4] = {0.12f, 0.13f, 0.16f, 0.92f};
    const float white[4] = {0.97f, 0.97f, 0.97f, 1.f};
    const float grey[4] = {0.70f, 0.72f, 0.76f, 1.f};
    Rect(0, 0, static_cast<float>(options_.width_px), static_cast<float>(layout_.hud_h_px), band);
    const float pad = 0.6f * static_cast<float>(options_.font_px);
    const float y1 = 4.f + 0.95f * layout_.hud_line_px, y2 = y1 + layout_.hud_line_px;
    hud_.clear();
    std::snprintf(buf, sizeof buf, "t = %7.2f s", frame.t_s);
    hud_ += buf;
    for (const auto& e : text.errors) {
      if (std::isfinite(e.error_m)) std::snprintf(buf, sizeof buf, "    %s error %.2f m", e.method.c_str(), e.error_m);
      else std::snprintf(buf, sizeof buf, "    %s error -", e.method.c_str());
      hud_ += buf;
    }
    font_->Draw(pad, y1, hud_, white);
    std::snprintf(buf, sizeof buf, "%s  |  anchors: %s", sc.scene_name.c_str(), sc.layout_name.c_str());
    font_->Draw(options_.width_px - pad - font_->Width(buf), y1, buf, grey);
    hud_.clear();
    hud_ += "P(LOS)";
    bool any_p = false;
    for (const auto& ray : frame.rays) {
      if (ray.lost) {
        std::snprintf(buf, sizeof buf, "   A%d lost", ray.anchor_id);
      } else if (std::isfinite(ray.p_los)) {
        std::snprintf(buf, sizeof buf, "   A%d %.2f", ray.anchor_id, ray.p_los);
        any_p = true;
      } else {
        std::snprintf(buf, sizeof buf, "   A%d -", ray.anchor_id);
      }
      hud_ += buf;
    }
    if (!any_p) hud_ += "   (no classifier output in the data)";
    font_->Draw(pad, y2, hud_, white);

    // Legend: in its band (`both`), else in the corner PlaceLegendPanel chose.
    const float lh = legend_box_.row_h_px, box_w = legend_box_.w_px, box_h = legend_box_.h_px;
    const float panel[4] = {1.f, 1.f, 1.f, 0.82f};
    const bool in_band = layout_.legend_band_h_px > 0;
    const float band_y0 = static_cast<float>(options_.height_px - layout_.legend_band_h_px);
    if (in_band) {
      const float band_bg[4] = {0.97f, 0.97f, 0.96f, 1.f};
      Rect(0, band_y0, static_cast<float>(options_.width_px), static_cast<float>(options_.height_px), band_bg);
    } else {
      Rect(legend_xy_.x(), legend_xy_.y(), legend_xy_.x() + box_w, legend_xy_.y() + box_h, panel);
    }
    for (size_t i = 0; i < legend_.size(); ++i) {
      const LegendEntry& e = legend_[i];
      float x0 = legend_xy_.x(), y = legend_xy_.y() + 0.3f * lh + 0.5f * lh + lh * static_cast<float>(i);
      if (in_band) {
        x0 = legend_rows_.offset_px[i].x();
        y = band_y0 + legend_rows_.offset_px[i].y() + 0.5f * legend_rows_.row_h_px;
      }
      glLineWidth(3.f);
      if (e.dashed) {
        glEnable(GL_LINE_STIPPLE);
        glLineStipple(3, 0x0F0F);
      }
      glColor4f(e.rgba[0], e.rgba[1], e.rgba[2], 1.f);
      glBegin(GL_LINES);
      glVertex2f(x0 + 8, y);
      glVertex2f(x0 + 8 + 1.8f * static_cast<float>(options_.font_px), y);
      glEnd();
      if (e.dashed) glDisable(GL_LINE_STIPPLE);
      font_->Draw(x0 + 14 + 1.8f * static_cast<float>(options_.font_px), y + 0.35f * static_cast<float>(options_.font_px),
                  e.name, dark);
    }
    glLineWidth(1.f);
  }

  struct LegendEntry {
    std::string name;
    Vector4f rgba;
    bool dashed;
  };

  RenderOptions options_;
  SceneContent content_;
  std::vector<std::uint8_t> pixels_;
  OSMesaContext context_ = nullptr;
  std::unique_ptr<internal::GlFont> font_;
  GLuint box_ = 0, box_edges_ = 0, cylinder_ = 0, circles_ = 0, sphere_ = 0;
  GLuint floor_ = 0, anchors_ = 0, robot_ = 0;
  internal::FrameLayout layout_;
  std::vector<GLuint> walls_lists_;  // per layout_.panes entry: its translucent solids, sorted for its camera
  std::vector<LegendEntry> legend_;
  internal::LegendBox legend_box_;
  mutable std::vector<Eigen::Vector2f> placed_tips_;  // per pane and frame: the off-screen arrows drawn so far
  internal::LegendRows legend_rows_;  // `both`: the entries in the band under the panes
  Eigen::Vector2f legend_xy_ = Eigen::Vector2f(10.f, 10.f);  // top-left frame pixel of the legend
  std::string hud_;
};

}  // namespace

std::unique_ptr<FrameRenderer> MakeFrameRenderer(const RenderOptions& options, SceneContent content) {
  return std::make_unique<GlFrameRenderer>(options, std::move(content));
}

}  // namespace uwb::renders
