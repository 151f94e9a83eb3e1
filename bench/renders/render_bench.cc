// Frames per second of uwb::renders at 1280x720: render only (OSMesa draw + the frame in memory, which
// is the read-back), and end to end (render + read back + pipe to ffmpeg libx264 + MP4 mux).
// The scene is an office-sized room built by hand (16 walls, 10 obstacles, 6 anchors, 2 people, a
// 4-part robot, 3 trails), so the bench needs neither Bullet nor scene files.
//
// Usage: render_bench [--frames N] [--size WxH] [--preset P] [--out DIR]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/error.h"
#include "renders/frame_renderer.h"
#include "renders/video_output.h"

namespace {

using uwb::core::ShapeSnapshot;

ShapeSnapshot Box(const Eigen::Vector3d& c, const Eigen::Vector3d& size, const Eigen::Vector4f& rgba) {
  ShapeSnapshot s;
  s.X_PS.translation() = c;
  s.size_m = size;
  s.rgba = rgba;
  return s;
}

uwb::renders::SceneContent OfficeLike() {
  uwb::renders::SceneContent c;
  auto& s = c.scene;
  s.scene_name = "bench_office";
  s.layout_name = "six";
  const Eigen::Vector4f concrete(0.62f, 0.60f, 0.56f, 0.45f), plaster(0.90f, 0.88f, 0.80f, 0.35f),
      wood(0.60f, 0.42f, 0.22f, 0.55f);
  s.walls = {Box({6, 0, 1.5}, {12.2, 0.2, 3}, concrete), Box({6, 8, 1.5}, {12.2, 0.2, 3}, concrete),
             Box({0, 4, 1.5}, {0.2, 8, 3}, concrete),    Box({12, 4, 1.5}, {0.2, 8, 3}, concrete)};
  for (int i = 0; i < 12; ++i) {
    s.walls.push_back(Box({1.0 + i * 0.9, 5.5 + (i % 2) * 0.5, 1.5}, {0.12, 1.2, 3}, plaster));
  }
  for (int i = 0; i < 10; ++i) {
    ShapeSnapshot o = Box({1.5 + i * 1.0, 1.5 + (i % 3), 0.4}, {0.8, 0.6, 0.8}, wood);
    if (i % 4 == 3) {
      o.kind = ShapeSnapshot::Kind::kCylinder;
      o.size_m = {0.25, 0.25, 3.0};
      o.X_PS.translation().z() = 1.5;
    }
    s.obstacles.push_back(o);
  }
  for (int i = 0; i < 6; ++i) {
    s.anchors.push_back({i, Eigen::Vector3d(0.5 + (i % 3) * 5.5, i < 3 ? 0.5 : 7.5, 2.4)});
  }
  s.bounds_W = Eigen::AlignedBox3d(Eigen::Vector3d(-0.1, -0.1, 0), Eigen::Vector3d(12.1, 8.1, 3));
  ShapeSnapshot base = Box({0, 0, 0.12}, {0.45, 0.38, 0.16}, {0.25f, 0.25f, 0.3f, 1.f});
  ShapeSnapshot wheel;
  wheel.kind = ShapeSnapshot::Kind::kCylinder;
  wheel.size_m = {0.06, 0.06, 0.04};
  wheel.rgba = {0.1f, 0.1f, 0.1f, 1.f};
  wheel.X_PS = Eigen::Translation3d(0, 0.21, 0.06) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  ShapeSnapshot wheel2 = wheel;
  wheel2.X_PS.translation().y() = -0.21;
  ShapeSnapshot tag;
  tag.kind = ShapeSnapshot::Kind::kSphere;
  tag.size_m = Eigen::Vector3d::Constant(0.04);
  tag.X_PS.translation() = Eigen::Vector3d(0, 0, 0.8);
  tag.rgba = {0.9f, 0.1f, 0.1f, 1.f};
  c.robot_shapes_R = {base, wheel, wheel2, tag};
  const char* names[] = {"truth", "nwls", "wls"};
  const Eigen::Vector4f colors[] = {{0, 0, 0, 1}, {0.12f, 0.47f, 0.71f, 1}, {0.84f, 0.15f, 0.16f, 1}};
  for (int k = 0; k < 3; ++k) {
    uwb::renders::Trail t;
    t.name = names[k];
    t.rgba = colors[k];
    for (int i = 0; i < 3000; ++i) {  // 60 s at 50 Hz
      const double ts = 0.02 * i, a = 0.1 * ts;
      t.t_s.push_back(ts);
      t.points_W.push_back({6 + 4 * std::cos(a) + 0.1 * k * std::sin(7 * ts), 4 + 2.5 * std::sin(a), 0.8});
    }
    c.trails.push_back(t);
  }
  return c;
}

uwb::core::FrameSnapshot FrameAt(const uwb::renders::SceneContent& c, double t) {
  uwb::core::FrameSnapshot f;
  f.t_s = t;
  const double a = 0.1 * t;
  const Eigen::Vector3d p(6 + 4 * std::cos(a), 4 + 2.5 * std::sin(a), 0.8);
  f.X_WR = Eigen::Translation3d(p.x(), p.y(), 0) * Eigen::AngleAxisd(a + M_PI / 2, Eigen::Vector3d::UnitZ());
  for (int i = 0; i < 2; ++i) {
    ShapeSnapshot person;
    person.kind = ShapeSnapshot::Kind::kCapsule;
    person.size_m = {0.22, 0.22, 1.31};
    person.rgba = {0.85f, 0.55f, 0.45f, 0.85f};
    person.X_PS.translation() = Eigen::Vector3d(3 + 6 * i + std::sin(0.5 * t + i), 3 + i, 0.875);
    f.people.push_back(person);
  }
  int k = 0;
  for (const auto& anchor : c.scene.anchors) {
    uwb::core::RaySnapshot r;
    r.anchor_id = anchor.id;
    r.p_WA = anchor.p_WA;
    r.p_WT = p;
    r.p_los = 0.5 + 0.4 * std::sin(t + k);
    const int phase = (static_cast<int>(t * 2) + k++) % 4;
    r.condition = phase == 0 ? uwb::core::Condition::kLos : phase == 1 ? uwb::core::Condition::kNlosSoft
                                                                        : uwb::core::Condition::kNlosHard;
    r.lost = phase == 3;
    r.p_WReflection = Eigen::Vector3d(p.x(), 8.0, 1.5);
    f.rays.push_back(r);
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 300;
  std::string size = "1280x720", preset = "veryfast", out_dir = "/tmp";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--frames")) frames = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--size")) size = argv[i + 1];
    else if (!std::strcmp(argv[i], "--preset")) preset = argv[i + 1];
    else if (!std::strcmp(argv[i], "--out")) out_dir = argv[i + 1];
  }
  try {
    const auto content = OfficeLike();
    std::printf("| view | size | frames | render only (fps) | end to end: render + read back + x264 %s (fps) |\n",
                preset.c_str());
    std::printf("|---|---|---|---|---|\n");
    for (auto view : {uwb::renders::View::kTop, uwb::renders::View::k3d, uwb::renders::View::kBoth}) {
      uwb::renders::RenderOptions o;
      uwb::renders::ParseSize(size, "--size", &o.width_px, &o.height_px);
      o.view = view;
      auto renderer = uwb::renders::MakeFrameRenderer(o, content);
      auto t0 = std::chrono::steady_clock::now();
      unsigned checksum = 0;
      for (int i = 0; i < frames; ++i) {
        const auto& px = renderer->Render(FrameAt(content, i / 30.0), {{{"nwls", 0.4}, {"wls", 0.2}}});
        checksum += px[(i * 4099) % px.size()];
      }
      const double render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      uwb::renders::VideoOptions v;
      v.width_px = o.width_px;
      v.height_px = o.height_px;
      v.preset = preset;
      std::string note;
      const std::string mp4 = out_dir + "/render_bench_" + uwb::renders::ViewName(view) + ".mp4";
      t0 = std::chrono::steady_clock::now();
      auto sink = uwb::renders::OpenFrameSink(mp4, v, &note);
      if (!note.empty()) std::fprintf(stderr, "%s\n", note.c_str());
      for (int i = 0; i < frames; ++i) {
        sink->Write(renderer->Render(FrameAt(content, i / 30.0), {{{"nwls", 0.4}, {"wls", 0.2}}}).data());
      }
      sink->Commit();
      const double e2e_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("| %s | %s | %d | %.1f | %.1f |\n", uwb::renders::ViewName(view), size.c_str(), frames,
                  frames / render_s, frames / e2e_s);
      std::fflush(stdout);
      if (checksum == 0xFFFFFFFFu) std::printf("(checksum)\n");
    }
  } catch (const uwb::core::InputError& e) {
    std::fprintf(stderr, "render_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
