#pragma once
// Anchor placement (`uwbsim layout-optimize`): choose `count` of the candidate mounts that optimise an
// objective over the coverage grid, using the same stack as `coverage` (pipeline/coverage.h).
//
// The method. Every reachable cell is simulated once with all the candidates as one layout (each draw a
// still dwell, as `coverage` does), and each row keeps its P(LOS). A layout is then scored by localizing
// every cell's ticks from the rows of its own anchors only, so scoring a layout costs localization, not
// ray casting. The search:
//   1. a geometric start: farthest-point sampling of the mounts in the floor plane (the first is the one
//      farthest from the mounts' centroid), because with fewer than 3 anchors no tick has a fix and the
//      objective cannot rank the first picks;
//   2. greedy growth from 3 anchors to `count`, each step adding the mount with the best objective;
//   3. local search: swaps of one chosen mount for one unchosen, the best improving swap of each pass taken,
//      until no swap improves or the time budget is spent.
// This is the greedy-plus-swap heuristic of facility location (a swap local search), chosen because each
// evaluation is cheap once the cells are simulated and a swap neighbourhood is small (count x (M - count)).
// Ties go to the cheaper layout (the mounts' cost).
//
// The objective, over every tick of every sampled cell (a tick without a fix counts as a miss):
//   p95           the 95th percentile of the 2-D error, a miss counting as miss_penalty_m
//   mean          the mean 2-D error, a miss counting as miss_penalty_m
//   availability  the share of ticks with a fix (maximised; then the lower p95)
// miss_penalty_m is the diagonal of the scene's floor (no fix is as bad as the worst wrong one).
#include <cstdint>
#include <string>
#include <vector>

#include "core/estimate.h"
#include "pipeline/coverage.h"
#include "pipeline/messages.h"
#include "pipeline/shard.h"

namespace uwb::pipeline {

enum class LayoutObjective { kP95, kMean, kAvailability };

struct LayoutOptimizeOptions {
  std::string scene;        // built-in name or scene YAML path
  std::string mounts;       // candidate mounts file (sim::LoadMountsFile)
  int count = 0;            // anchors to place, 3..number of mounts
  LayoutObjective objective = LayoutObjective::kP95;
  std::string model;        // classifier model file (P(LOS) for the weighted methods)
  core::Method method = core::Method::kWls;
  double budget_s = 300.0;  // wall time for the search, seconds (the simulation is not counted)
  // How the floor is sampled: as `coverage` (grid, height, dwell, rate, draws, seed, people, jobs).
  CoverageOptions sampling;
  std::string out = "layout.yaml";  // the chosen layout, in the form `layout-check --anchors-file` reads
  std::string name = "optimized";   // its layout name
  std::string report;               // report folder; empty = <out without .yaml>-report
  // Shards of the simulation (the costly half). With shard K/N (N > 1) only the cells of shard K (the
  // sampled cells in order, round-robin as pipeline/shard.h) are simulated and written to `out` as a cells
  // file (pipeline/internal/cell_samples_file.h); nothing is searched. With `cells` (every shard's file of
  // one simulation with these same inputs) nothing is simulated: the search runs on the files' cells.
  ShardSpec shard;
  std::vector<std::string> cells;
  std::string save_cells;           // also write the whole simulation's cells file here (a later --cells)
  // False with the reason for an empty scene, mounts, out or name, a count < 3, a budget <= 0, invalid
  // sampling options, or both a shard and cells.
  bool IsValid(std::string* why) const;
};

struct LayoutOptimizeStep {
  int evaluation = 0;        // layouts scored so far
  double seconds = 0.0;      // since the search began
  double objective = 0.0;    // best so far (lower is better; availability is given as 1 - share)
  std::string phase;         // "start", "grow", "swap"
};

struct LayoutOptimizeReport {
  std::vector<int> chosen_ids;        // mount ids, ascending
  double objective = 0.0;             // of the chosen layout (as LayoutOptimizeStep::objective)
  CoverageStats chosen;               // its floor statistics (from the search's own samples)
  int evaluations = 0;
  bool budget_hit = false;
  std::vector<LayoutOptimizeStep> progress;
  std::string layout_yaml;            // the written layout file
  std::string report_md;              // the report (comparison, coverage maps side by side, progress curve)
  std::string compared_with;          // the scene's layout of the same size, if any
  std::string table;                  // for the terminal
  std::string cells_written;          // a shard's (or --save-cells') cells file; a shard writes nothing else
  int cells_simulated = 0;            // 0 when the cells came from files
};

// Runs the search and writes the layout and the report. Progress: a note per improvement. Throws
// core::InputError for invalid options, a scene, mounts file or model that does not exist or is malformed
// (a mount inside a solid named with its file and line), a count larger than the number of mounts, a grid
// with no cell where the robot can stand, and an unwritable output.
LayoutOptimizeReport RunLayoutOptimize(const LayoutOptimizeOptions& options, const Messages& messages = {});

}  // namespace uwb::pipeline
