#pragma once
// Coverage maps (`uwbsim coverage`): where on the floor a layout of anchors gives a fix, and how good, with
// no trajectory needed. The floor is sampled on a grid; at every cell the robot stands still for a short
// dwell (1 s at 50 Hz by default) with the tag at its usual height, simulated with the scene's channel, so
// that every feature the model needs (the 0.5 s range STD too) exists; the cell's rows are classified and
// localized with WLS like any run. Per cell:
//   heard      anchors heard per tick (mean)            los        anchors heard in LOS per tick (mean)
//   heard3     share of ticks with >= 3 anchors heard   los3       share of ticks with >= 3 LOS anchors
//   hdop       horizontal dilution of precision of the anchors heard in at least half the ticks (NaN < 3)
//   p_fix      share of ticks the method solved (status ok)
//   error      mean 2-D error of those fixes, metres    error_p95  their 95th percentile
// over `draws` seeded noise draws, the robot facing another way in each (its body shadows some anchors).
// Cells where the robot cannot stand (within its radius of a solid that is not passable) are not sampled.
// People are left out by default: a coverage map shows the building; `layout-check` on a trajectory
// counts the people too.
//
// Written to `out`: coverage.csv (one row per layout and cell), zones.csv (per layout and zone: the
// pooled ticks of the zone's cells), summary.json, and one PNG per metric with the layouts side by side on
// one colour scale (renders/coverage_plots.h). Same options, same bytes.
#include <cstdint>
#include <string>
#include <vector>

#include "core/estimate.h"
#include "core/measurement.h"
#include "pipeline/messages.h"

namespace uwb::pipeline {

struct CoverageOptions {
  std::string scene;                 // built-in name or scene YAML path
  // Each a layout of the scene or an anchors file (sim::LoadAnchorLayoutFile); >= 1, drawn side by side.
  std::vector<std::string> layouts;
  std::string model;                 // classifier model file (P(LOS) for the weighted methods)
  core::Method method = core::Method::kWls;
  double grid_m = 0.5;               // cell size, metres
  double height_m = core::kNaN;      // tag height, metres; NaN = the robot's (robots/diff_drive.urdf: 0.80 m)
  double dwell_s = 1.0;              // still time per cell, seconds (>= the model's 0.5 s STD window)
  double rate_hz = 50.0;             // tick rate (the paper's LinkTrack, Section IV-A1)
  int draws = 3;                     // seeded noise draws (and robot headings) per cell
  uint64_t seed = 1;                 // draw d uses seed + d
  int people = 0;                    // walking people of the scene kept (0 = none; -1 = all)
  int jobs = 0;                      // threads (0 = one per core); the bytes do not depend on it
  std::string out = "results/coverage";
  // False with the reason for an empty scene, model or out, no layouts, a grid outside 0.05..10 m, a
  // height outside 0.05..10 m, a dwell < 0.5 s or > 60 s, a rate outside 1..1000 Hz, draws outside 1..100,
  // people < -1 or jobs outside 0..64.
  bool IsValid(std::string* why) const;
};

// One layout's pooled statistics over a set of cells (the whole floor, or a zone).
struct CoverageStats {
  std::string layout;
  std::string zone;          // empty for the whole floor
  int cells = 0;             // cells sampled
  long ticks = 0;            // ticks pooled (cells x draws x dwell ticks)
  double heard3 = 0.0;       // share of ticks with >= 3 anchors heard
  double los3 = 0.0;         // share of ticks with >= 3 LOS anchors
  double p_fix = 0.0;        // share of ticks solved
  double error_mean_m = core::kNaN;
  double error_p95_m = core::kNaN;
  double hdop_median = core::kNaN;  // over the cells with a finite HDOP
};

struct CoverageReport {
  int nx = 0, ny = 0;        // grid
  int cells_sampled = 0;     // per layout (cells where the robot can stand)
  std::vector<CoverageStats> floors;  // one per layout, in order
  std::vector<CoverageStats> zones;   // per layout, then per zone of the scene
  std::string csv, zones_csv, summary_json;
  std::vector<std::string> pngs;
  std::string table;         // the floor and zone statistics for the terminal
};

// Runs the coverage map. Progress: a note every 10 % of the cells. Throws core::InputError for invalid
// options, a scene, layout, anchors file or model that does not exist or is malformed (naming it), a grid
// with no cell where the robot can stand, and an unwritable folder.
CoverageReport RunCoverage(const CoverageOptions& options, const Messages& messages = {});

}  // namespace uwb::pipeline
