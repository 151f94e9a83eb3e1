#include "renders/playback.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>

#include "core/error.h"

namespace uwb::renders {

Eigen::Vector4f MethodColor(std::size_t i) {
  static const Eigen::Vector4f kPalette[] = {
      {0.12f, 0.47f, 0.71f, 1.f}, {0.84f, 0.15f, 0.16f, 1.f}, {0.58f, 0.40f, 0.74f, 1.f},
      {0.55f, 0.34f, 0.29f, 1.f}, {0.09f, 0.75f, 0.81f, 1.f}, {0.74f, 0.74f, 0.13f, 1.f}};
  return kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

Eigen::Vector4f TruthColor() { return {0.05f, 0.05f, 0.05f, 1.f}; }

std::vector<Trail> BuildTrails(const std::vector<double>& truth_t_s, const std::vector<Eigen::Vector3d>& truth_p_W,
                               const std::vector<MethodTrack>& tracks) {
  UWB_CHECK(truth_t_s.size() == truth_p_W.size());
  std::vector<Trail> trails;
  trails.reserve(tracks.size() + 1);
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    Trail trail;
    trail.name = tracks[i].method;
    trail.rgba = MethodColor(i);
    const MethodTrack& track = tracks[i];
    std::vector<bool> valid(track.t_s.size());
    for (std::size_t k = 0; k < track.t_s.size(); ++k) valid[k] = track.p_W[k].head<2>().allFinite();
    // The same breaks as the trajectory plot: no line across failed epochs, a pause or a jump.
    for (const IndexRun& run : SplitAtJumps(ContinuousRuns(track.t_s, valid, MaxJoinStepS(track.t_s)), track.t_s, track.p_W)) {
      if (!trail.t_s.empty()) trail.breaks.push_back(trail.t_s.size());
      for (std::size_t k = run.begin; k < run.end; ++k) {
        trail.t_s.push_back(track.t_s[k]);
        // Estimates are drawn at the tag's height so trails and truth overlay in the 3D view.
        Eigen::Vector3d p = track.p_W[k];
        if (!std::isfinite(p.z())) p.z() = truth_p_W.empty() ? 0.0 : truth_p_W.front().z();
        trail.points_W.push_back(p);
      }
    }
    trails.push_back(std::move(trail));
  }
  Trail truth;
  truth.name = "truth";
  truth.rgba = TruthColor();
  truth.t_s = truth_t_s;
  truth.points_W = truth_p_W;
  trails.push_back(std::move(truth));  // last, so the truth is drawn on top of the estimates
  return trails;
}

MethodErrorCursor::MethodErrorCursor(const std::vector<MethodTrack>& tracks)
    : tracks_(tracks), next_(tracks.size(), 0) {}

void MethodErrorCursor::At(double t_s, std::vector<MethodError>* errors) {
  if (errors->size() != tracks_.size()) {
    errors->clear();
    for (const auto& t : tracks_) errors->push_back({t.method, core::kNaN});
  }
  for (std::size_t m = 0; m < tracks_.size(); ++m) {
    const auto& tt = tracks_[m].t_s;
    std::size_t& next = next_[m];
    // Times only grow during a video, so each method's cursor moves forward.
    if (next > 0 && tt[next - 1] > t_s) next = 0;
    while (next < tt.size() && tt[next] <= t_s) ++next;
    (*errors)[m].method = tracks_[m].method;
    (*errors)[m].error_m = next > 0 ? tracks_[m].error_m[next - 1] : core::kNaN;
  }
}

long PlaybackFrameCount(double t_begin_s, double t_end_s, double fps, double speed) {
  return static_cast<long>(std::floor((t_end_s - t_begin_s) * fps / speed + 1e-9)) + 1;
}

bool PlaybackOptions::IsValid(std::string* why) const {
  if (!frame.IsValid(why) || !video.IsValid(why)) return false;
  if (video.width_px != frame.width_px || video.height_px != frame.height_px) {
    *why = "video: expected the frame size " + std::to_string(frame.width_px) + "x" + std::to_string(frame.height_px) +
           ", got " + std::to_string(video.width_px) + "x" + std::to_string(video.height_px);
    return false;
  }
  if (!(speed > 0.0 && speed <= 1000.0)) {
    *why = "speed: expected a playback speed factor in (0, 1000], got " + std::to_string(speed);
    return false;
  }
  if (out_path.empty()) {
    *why = "out_path: expected FILE.mp4, a directory or FILE.png, got ''";
    return false;
  }
  if (std::isfinite(snapshot_s) && !EndsWithIgnoreCase(out_path, ".png")) {
    *why = "out_path: a snapshot is one PNG: expected FILE.png, got '" + out_path + "'";
    return false;
  }
  return true;
}

PlaybackSummary RenderPlayback(const PlaybackOptions& options, SceneContent content, const RayTimeline& timeline,
                               const std::vector<MethodTrack>& tracks, const FillBodiesFn& fill_bodies,
                               const PlaybackNoteFn& on_note) {
  UWB_CHECK(fill_bodies != nullptr);
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("render playback", why);
  const bool snapshot = std::isfinite(options.snapshot_s);
  PlaybackSummary summary;
  const double t0 = timeline.t_begin_s(), t1 = timeline.t_end_s();
  summary.t_begin_s = t0;
  summary.t_end_s = t1;
  if (snapshot && (options.snapshot_s < t0 - 1e-9 || options.snapshot_s > t1 + 1e-9)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "snapshot_s: expected a time within the data's %.3f .. %.3f s, got %.3f", t0, t1,
                  options.snapshot_s);
    core::ThrowInputError("render playback", buf);
  }

  std::vector<double> truth_t_s;
  std::vector<Eigen::Vector3d> truth_p_W;
  timeline.TruthTrack(&truth_t_s, &truth_p_W);
  for (Trail& trail : BuildTrails(truth_t_s, truth_p_W, tracks)) content.trails.push_back(std::move(trail));

  std::unique_ptr<FrameRenderer> renderer = MakeFrameRenderer(options.frame, std::move(content));
  core::FrameSnapshot frame;
  FrameText text;
  MethodErrorCursor errors(tracks);
  Eigen::Vector3d p_WT;
  double yaw = 0.0;
  auto fill = [&](double t_s) {
    frame.t_s = t_s;
    timeline.At(t_s, &frame.rays, &p_WT, &yaw);
    fill_bodies(t_s, p_WT, yaw, &frame);
    errors.At(t_s, &text.errors);
  };

  const auto start = std::chrono::steady_clock::now();
  auto wall_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  if (snapshot) {
    fill(options.snapshot_s);
    const auto& rgba = renderer->Render(frame, text);
    WritePngAtomically(options.out_path, rgba.data(), renderer->width_px(), renderer->height_px());
    summary.n_frames = 1;
    summary.final_path = options.out_path;
    summary.wall_s = wall_s();
    return summary;
  }
  std::string note;
  std::unique_ptr<FrameSink> sink = OpenFrameSink(options.out_path, options.video, &note);
  if (!note.empty() && on_note) on_note(note);
  const double fps = options.video.fps, speed = options.speed;
  summary.n_frames = PlaybackFrameCount(t0, t1, fps, speed);
  for (long i = 0; i < summary.n_frames; ++i) {
    fill(t0 + static_cast<double>(i) * speed / fps);
    sink->Write(renderer->Render(frame, text).data());
  }
  sink->Commit();
  summary.final_path = sink->final_path();
  summary.wall_s = wall_s();
  return summary;
}

}  // namespace uwb::renders
