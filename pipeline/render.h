#pragma once
// Rendering a run (an evaluation video or one snapshot, off-screen) and plotting the paper's figures:
// the scene and robot from sim/, the data and estimates checked against them, then renders/ draws.
#include <string>
#include <vector>

#include "pipeline/messages.h"
#include "renders/frame_renderer.h"
#include "renders/playback.h"
#include "renders/plots.h"

namespace uwb::pipeline {

struct RenderJobOptions {
  std::string scene;                 // built-in name or scene YAML
  std::string layout;                // empty = the scene's default_layout
  std::string robot_urdf;            // empty = robots/diff_drive.urdf
  std::string tag_link = "uwb_tag";
  std::string data;                  // measurement CSV of the run (optionally with p_los)
  std::string results;               // optional results CSV
  renders::PlaybackOptions playback;  // frame, video, speed, snapshot, out_path
};

renders::PlaybackSummary Render(const RenderJobOptions& options, const Messages& messages = {});

struct PlotJobOptions {
  std::string results;      // results CSV: CDF, trajectory, error over time
  std::string data;         // measurement log of the same run: truth track, anchors, and the Spearman heatmap
  std::string spearman;     // measurement log for the Spearman heatmap (default: data, when it has truth)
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
