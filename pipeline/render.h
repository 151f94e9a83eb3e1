#pragma once
// Rendering a run (an evaluation video or one snapshot, off-screen) and plotting the paper's figures:
// the scene and robot from sim/, the data and estimates checked against them, then renders/ draws.
#include <string>
#include <vector>

#include "pipeline/messages.h"
#include "renders/frame_renderer.h"
#include "renders/playback.h"
#include "renders/plots.h"
#include "sim/robot.h"

namespace uwb::pipeline {

struct RenderJobOptions {
  std::string scene;                 // built-in name or scene YAML
  std::string layout;                // empty = the scene's default_layout
  std::string robot_urdf;            // empty = robots/diff_drive.urdf
  std::string tag_link = sim::kDefaultTagLink;
  std::string data;                  // measurement CSV of the run (optionally with p_los)
  std::string results;               // optional results CSV
  // frame, video, speed, snapshot, out_path. The video's size is the frame's; with scale_font, the text
  // height follows the frame: 16 px at 720p, clamped to 10..40 px (readable at 360p, not crowding at 4K).
  renders::PlaybackOptions playback;
  bool scale_font = true;
};

renders::PlaybackSummary Render(const RenderJobOptions& options, const Messages& messages = {});

struct PlotJobOptions {
  std::string results;      // results CSV: CDF, trajectory, error over time
  std::string data;         // measurement log of the same run: truth track, anchors, and the Spearman heatmap
  std::string spearman;     // measurement log for the Spearman heatmap (default: data, when it has truth)
  bool spearman_from_data = true;  // false: no heatmap unless `spearman` is given
  std::string scene;        // optional: check against it and draw its floor plan
  std::string layout;       // layout of `scene`
  std::string title_scene;  // overrides the scene name in titles
  std::string title_layout; // overrides the layout name in titles
  renders::PlotOptions plot;  // size, out_dir

  bool IsValid(std::string* why) const;
};

// Returns the PNG paths written.
std::vector<std::string> Plot(const PlotJobOptions& options);

}  // namespace uwb::pipeline
