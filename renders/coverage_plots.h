#pragma once
// Coverage heatmaps (`uwbsim coverage`): one figure per metric, the floor plan sampled on a grid, one
// panel per anchor layout side by side on one colour scale, with the walls, the zones and the anchors
// drawn over the cells. Written like every gnuplot figure (renders/plots.h): <stem>.csv, <stem>.gp and
// <stem>.png, each under its final name only when complete.
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "core/measurement.h"
#include "core/scene_snapshot.h"
#include "renders/plots.h"

namespace uwb::renders {

// A regular grid on the floor: cell (ix, iy) is centred at (x0_m + ix * step_m, y0_m + iy * step_m) in W.
struct CoverageGrid {
  double x0_m = 0.0;
  double y0_m = 0.0;
  double step_m = 0.5;
  int nx = 0;
  int ny = 0;
  bool IsValid(std::string* why) const;
};

// One layout's values of one metric, index iy * nx + ix; NaN for a cell not sampled (a solid is there).
struct CoveragePanel {
  std::string label;  // the layout's name
  std::vector<double> values;
  std::vector<core::Anchor> anchors;  // drawn as numbered markers
};

// A named floor region drawn as a dashed outline with its name (x, y in W, metres; >= 3 vertices).
struct ZoneOutline {
  std::string name;
  std::vector<Eigen::Vector2d> polygon_W;
};

struct CoverageMetric {
  std::string stem;    // file stem, e.g. "coverage_p_fix"
  std::string title;   // e.g. "Probability of a fix (WLS)"
  std::string label;   // colour-bar label with its unit, e.g. "P(fix)"
  double lo = 0.0;     // colour scale, shared by every panel; values outside are drawn at the ends
  double hi = 1.0;
  bool higher_is_better = true;  // picks the palette's direction (good is always green)
};

// Draws the panels side by side. Throws core::InputError for invalid options or grid, panels whose
// value count is not nx * ny, no panel, lo >= hi, or gnuplot failing. Returns the PNG path.
std::string PlotCoverageMaps(const CoverageGrid& grid, const std::vector<CoveragePanel>& panels,
                             const CoverageMetric& metric, const std::vector<ZoneOutline>& zones,
                             const PlotOptions& options);

// A search's progress: the best objective (y) after each number of layouts scored (x), as steps. Writes
// <stem> "search_progress". Throws core::InputError for no points or gnuplot failing. Returns the PNG path.
std::string PlotSearchProgress(const std::vector<std::pair<double, double>>& points, const std::string& title,
                               const std::string& y_label, const PlotOptions& options);

}  // namespace uwb::renders
