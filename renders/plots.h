#pragma once
// The paper's figures as PNGs, drawn by gnuplot (pngcairo) from a generated script. Each figure
// <stem>.png is written beside its data <stem>.csv and its script <stem>.gp (re-runnable from that
// directory: `gnuplot <stem>.gp`). Every file appears under its final name only when complete.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/measurement.h"
#include "core/scene_snapshot.h"
#include "renders/render_inputs.h"

namespace uwb::renders {

struct PlotOptions {
  std::string out_dir;                // must exist and be writable when a figure is written
  std::string scene_name;             // for titles, e.g. "office"
  std::string layout_name;            // anchor layout, e.g. "default"
  std::string gnuplot = "gnuplot";    // name on PATH or a path (Debian: gnuplot-nox)
  int width_px = 1000;                // 200..8000
  int height_px = 700;                // 200..8000
  // Walls and obstacles (boxes, cylinders in W) drawn as filled footprints under the trajectory plot;
  // optional (empty: no floor plan).
  std::vector<core::ShapeSnapshot> footprints_W;
  // Solids above the movers (a suspended ceiling, a lintel): coverage maps draw them as dotted outlines so
  // the cells under them stay visible; optional.
  std::vector<core::ShapeSnapshot> overhead_W;
  bool IsValid(std::string* why) const;
};

// Throws core::InputError when gnuplot cannot be found, naming the Debian package.
void RequireGnuplot(const PlotOptions& options);

// Fig. 7b/8b: empirical CDF of each method's localization error (rows with a finite error_m).
// Writes error_cdf.{csv,gp,png}; returns the PNG path. Throws core::InputError when no method has an
// error value, or when gnuplot fails.
std::string PlotErrorCdf(const std::vector<MethodTrack>& tracks, const PlotOptions& options);

// One run of a comparison (`uwbsim plot --results a.csv,b.csv --labels A,B`): its label and its tracks.
struct LabeledRun {
  std::string label;  // e.g. a layout name; no comma or newline
  std::vector<MethodTrack> tracks;
};

// The error CDFs of several runs on one figure: a curve per run and method, titled "<label>: <method>",
// coloured by method (the same colour in every run) and dashed by run; the x axis ends at 1.1 times the
// largest 99th percentile of any curve when that cuts a tail, with a note giving the largest error. Writes
// error_cdf_compare.{csv,gp,png}; returns the PNG path. Throws core::InputError for a label with a comma
// or newline, a run without a finite error, or when gnuplot fails.
std::string PlotErrorCdfComparison(const std::vector<LabeledRun>& runs, const PlotOptions& options);

// Fig. 7a/8a: top view of the ground truth (may be empty) against each method, with the anchors and the
// floor plan. The axes frame the floor plan's footprints, the anchors and the truth (plus a margin of
// 4 % + 0.5 m); fixes outside that frame are counted and drawn as triangles on its border, with their
// count in the key and in a note. Lines break at failed epochs, at time gaps (ContinuousRuns with
// MaxJoinStepS), at outliers and at jumps (SplitAtJumps): each run is a block of the CSV ended by a
// blank line. The truth is drawn over the
// estimates, the key right of the axes. Writes trajectory.{csv,gp,png}; returns the PNG path.
std::string PlotTrajectory(const std::vector<MethodTrack>& tracks, const std::vector<double>& truth_t_s,
                           const std::vector<Eigen::Vector3d>& truth_p_W, const std::vector<core::Anchor>& anchors,
                           const PlotOptions& options);

// Localization error of each method over time. Lines break at epochs without an error (failed) and at
// time gaps, as in the trajectory; each failed epoch (no x, y) is a tick along the time axis, one row
// of ticks per method, with their count in the key. Writes error_over_time.{csv,gp,png}; returns the PNG path.
std::string PlotErrorOverTime(const std::vector<MethodTrack>& tracks, const PlotOptions& options);

// The three localization figures at once (what `uwbsim plot --results` draws): error CDF, trajectory (truth may be empty) and error over time. Returns the PNG paths. Checks gnuplot
// and the options before writing anything.
std::vector<std::string> PlotLocalization(const std::vector<MethodTrack>& tracks, const std::vector<double>& truth_t_s,
                                          const std::vector<Eigen::Vector3d>& truth_p_W,
                                          const std::vector<core::Anchor>& anchors, const PlotOptions& options);

// A rank-correlation matrix to draw (computed by model::FeatureErrorSpearman; renders only draws it).
struct SpearmanMatrix {
  std::vector<std::string> names;  // column names, e.g. "rx_rssi_dbm", "range_error_m"; labels come from them
  Eigen::MatrixXd rho;             // names.size() square, NaN where undefined
  size_t n_rows = 0;
};

// Fig. 3: heatmap of the matrix. Writes spearman.{csv,gp,png}; returns the PNG path.
std::string PlotSpearmanHeatmap(const SpearmanMatrix& matrix, const PlotOptions& options);

}  // namespace uwb::renders
