#pragma once
// Playing a run back: the trails of the ground truth and of each localization method, each method's
// current error for the heads-up line, and the loop that turns data time into video frames (or one
// snapshot) for a FrameSink. The robot's pose and the people come from the caller (pipeline/render.cc
// fills them from sim/), so renders/ still sees no simulator type.
#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/measurement.h"
#include "core/scene_snapshot.h"
#include "renders/frame_renderer.h"
#include "renders/render_inputs.h"
#include "renders/video_output.h"

namespace uwb::renders {

// Trail colour of the i-th method, RGBA 0..1: six colours, repeating, distinct from the ray colours
// (green, orange, magenta, grey) and from the near-black truth.
Eigen::Vector4f MethodColor(std::size_t i);
// Trail colour of the ground truth, RGBA 0..1.
Eigen::Vector4f TruthColor();

// The trails of a run: one per method in `tracks` order (named after the method, MethodColor(i)), then
// the truth ("truth", TruthColor()) last, so that it is drawn on top. truth_t_s and truth_p_W are the
// ground-truth track (same size, times ascending, metres in W). Estimates whose x or y is not finite
// are left out, and a method's trail breaks (Trail::breaks) where ContinuousRuns with MaxJoinStepS splits
// its track (at failed epochs and at time gaps) and SplitAtJumps splits it further. One whose z is not
// finite is drawn at the truth's first height (0 without a truth track), so that estimates and truth overlay in the 3D view.
std::vector<Trail> BuildTrails(const std::vector<double>& truth_t_s, const std::vector<Eigen::Vector3d>& truth_p_W,
                               const std::vector<MethodTrack>& tracks);

// Each method's error at its latest estimate at or before a time, for the heads-up line. One cursor per
// method moves forward, so increasing times (a video) cost O(1) each; an earlier time starts over.
class MethodErrorCursor {
 public:
  // `tracks` (each with t_s ascending) must outlive the cursor.
  explicit MethodErrorCursor(const std::vector<MethodTrack>& tracks);
  // Sets *errors to one entry per track, in order: the method's name and the error_m of its latest
  // estimate at or before t_s (seconds); NaN before its first estimate.
  void At(double t_s, std::vector<MethodError>* errors);

 private:
  const std::vector<MethodTrack>& tracks_;
  std::vector<std::size_t> next_;  // per track: index of the first estimate after the last time asked
};

// Frames of a video of the data from t_begin_s to t_end_s (seconds) at `fps` frames per second of
// video and `speed` seconds of data per second of video: frame i shows t_begin_s + i * speed / fps, up
// to and including t_end_s (1e-9 slack). Requires t_end_s >= t_begin_s, fps > 0, speed > 0.
long PlaybackFrameCount(double t_begin_s, double t_end_s, double fps, double speed);

struct PlaybackOptions {
  RenderOptions frame;             // frame size, view, font, trail length
  VideoOptions video;              // fps and encoder; width_px and height_px must equal frame's
  double speed = 1.0;              // seconds of data per second of video; (0, 1000]
  double snapshot_s = core::kNaN;  // finite: write only the frame at this data time (s) as one PNG
  std::string out_path;            // FILE.mp4 or a PNG directory (see OpenFrameSink); FILE.png for a snapshot
  // Returns false and says why when a value is out of range (frame and video options included).
  bool IsValid(std::string* why) const;
};

// Sets frame->X_WR (robot base pose in W) and frame->people (capsules in W) at data time t_s, given the
// tag position p_WT (metres in W) and tag yaw (radians about z) of the data's latest row at or before t_s.
using FillBodiesFn =
    std::function<void(double t_s, const Eigen::Vector3d& p_WT, double tag_yaw_rad, core::FrameSnapshot* frame)>;
// Receives a note about the output, e.g. that PNG frames are written because ffmpeg is missing.
using PlaybackNoteFn = std::function<void(const std::string& note)>;

struct PlaybackSummary {
  long n_frames = 0;             // frames written: 1 for a snapshot
  double t_begin_s = 0.0;        // the data's time span, seconds
  double t_end_s = 0.0;
  std::string final_path;        // the file or directory written
  double wall_s = 0.0;           // wall-clock seconds from the first frame to the committed output
};

// Plays the run back into options.out_path: the trails of BuildTrails (from the timeline's truth track
// and `tracks`) are appended to content.trails, then either the one frame at options.snapshot_s is
// written with WritePngAtomically, or every frame of PlaybackFrameCount(timeline span, video.fps, speed)
// goes to OpenFrameSink(out_path, video) (its note, if any, to on_note before the first frame), which is
// committed at the end. Each frame has the timeline's rays at its time, the bodies from fill_bodies and
// each method's MethodErrorCursor error. `timeline` must have been built over content.scene.anchors.
// Throws core::InputError for invalid options, a snapshot time outside the data, or when the renderer
// or the output fails; nothing is left under out_path then.
PlaybackSummary RenderPlayback(const PlaybackOptions& options, SceneContent content, const RayTimeline& timeline,
                               const std::vector<MethodTrack>& tracks, const FillBodiesFn& fill_bodies,
                               const PlaybackNoteFn& on_note = nullptr);

}  // namespace uwb::renders
