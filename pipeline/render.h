#pragma once
// Rendering a run (an evaluation video or one snapshot, off-screen) and plotting the paper's figures:
// the scene and robot from sim/, the data and estimates checked against them, then renders/ draws.
#include <string>
#include <vector>

#include "core/csv.h"
#include "core/estimate.h"
#include "io/ros2_bag.h"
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
  core::InvalidRowOptions invalid_rows;  // for `data` (a CSV): refuse (default) or skip rows with bad fields
  io::BagReadOptions source;         // a ROS 2 bag's topic and anchors (io/ros2_bag.h); --anchors also a stream's
  // frame, video, speed, snapshot, out_path. The video's size is the frame's; with scale_font, the text
  // height follows the frame: 16 px at 720p, clamped to 10..40 px (readable at 360p, not crowding at 4K).
  renders::PlaybackOptions playback;
  bool scale_font = true;
};

// Reads and checks everything, then renders. When `layout` is empty, the anchors come from the data: the
// layout its run metadata names, or for a log without one the scene's layout that matches the data's
// anchor positions (within 1 cm), else the data's own anchor positions. Throws core::InputError for bad
// options or inputs (data or results of another scene, layout or run), with nothing written.
renders::PlaybackSummary Render(const RenderJobOptions& options, const Messages& messages = {});

struct PlotJobOptions {
  std::string results;      // results CSV: CDF, trajectory, error over time
  // A comparison of runs or layouts (`plot --results a.csv,b.csv --labels A,B`): instead of `results`'
  // figures, their error CDFs on one figure (error_cdf_compare.png) and a table of every run and method
  // (summary.md and summary.csv: epochs, ok, availability, mean, median and p95 error in metres). One label
  // per results CSV, none empty or with a comma; `results`, `data`, `spearman` and `scene` stay empty
  // (each run has its own data).
  std::vector<std::string> compare_results;
  std::vector<std::string> compare_labels;
  std::string data;         // measurement log of the same run: truth track, anchors, and the Spearman heatmap
  std::string spearman;     // measurement log for the Spearman heatmap (default: data, when it has truth)
  bool spearman_from_data = true;  // false: no heatmap unless `spearman` is given
  core::InvalidRowOptions invalid_rows;  // for `data` and `spearman` (CSVs): refuse (default) or skip bad rows
  std::string scene;        // optional: check against it and draw its floor plan
  std::string layout;       // layout of `scene`
  std::string title_scene;  // overrides the scene name in titles
  std::string title_layout; // overrides the layout name in titles
  renders::PlotOptions plot;  // size, out_dir

  bool IsValid(std::string* why) const;
};

// Returns the PNG paths written (for a comparison, the CDF figure; the table is written beside it). Throws
// core::InputError for invalid options or inputs (a malformed results CSV: file, line and column), before
// anything is written. When --anchors (layout) is absent, the scene is drawn with the data's own anchors
// (see Render).
// The count of rows invalid_rows dropped goes to messages.warning.
std::vector<std::string> Plot(const PlotJobOptions& options, const Messages& messages = {});

// The comparison table of several runs: one row per run and method, in the given order. Markdown
// ("| run | method | epochs | ok | availability | mean [m] | median [m] | p95 [m] |", "-" for no value) and
// CSV ("run,method,epochs,ok,availability,mean_m,median_m,p95_m", empty for no value); availability is the
// share of epochs solved ok, errors are over the ok epochs with a ground truth.
struct ComparisonTables {
  std::string markdown;
  std::string csv;
};
ComparisonTables FormatComparison(const std::vector<std::string>& labels,
                                  const std::vector<std::vector<core::EpochEstimate>>& runs);

}  // namespace uwb::pipeline
