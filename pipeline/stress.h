#pragma once
// Stress sweeps (`uwbsim stress`): the whole stack (generate, then localize with a model and evaluate)
// over a grid of one or two generation parameters, each point with N seeds, and the table and figures
// of how each method's error and availability move with them.
//
// A parameter (a --vary KEY) is any generate --set key (the channel keys of sim/README.md,
// material.<name>.<field>, diffraction), or one of the stress knobs:
//   people                   walking people: the first N of the scene's (GenerateOptions::people)
//   anchor_position_error_m  survey error of the anchor positions the localizer is told, metres
//                            (GenerateOptions::anchor_position_error_m)
//   packet_loss              probability a range is dropped: the channel key packet_loss_probability
// Each sweep point x seed is one job (pipeline/jobs.h), so a sweep shards (--shard K/N), resumes and merges
// (`uwbsim merge`) to the same bytes. Seeds are seed, seed + 1, ... at every point (the same draws at
// every point, so a curve shows the parameter's effect, not the noise's).
//
// Output folder:
//   jobs/<id>.json          each job's result (id p<point>-s<seed index>, e.g. p03-s1)
//   table.csv, table.md     one row per point and method (format below), summary.json (the same, plus the
//                           configuration); written last, byte-identical for the same configuration and seed
//   plots/sweep-<key>.png   per varied key: mean and p95 error (bars: the seeds' min..max) and
//                           availability against it; with two keys the other key is held at its first value
//   plots/heatmap-<method>.png  two keys: each method's mean error over the grid
//   runs/, results/         (keep_runs) each job's measurement CSV and per-epoch results
// table.csv columns: <key>[,<key2>],method,seeds,mean_m,mean_sd_m,mean_min_m,mean_max_m,p95_m,p95_sd_m,
//   p95_min_m,p95_max_m,availability,availability_min. mean_m (p95_m) is the mean over seeds of each run's
//   mean (p95) error over its solved epochs; _sd is the SD over seeds (n - 1; 0 for one seed), _min/_max
//   the smallest and largest run; availability the mean over seeds of the share of epochs solved (a run
//   in which no range was heard at all, e.g. packet_loss 1, counts with availability 0 and no error).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/estimate.h"
#include "pipeline/jobs.h"
#include "pipeline/messages.h"
#include "pipeline/shard.h"

namespace uwb::pipeline {

// The stress knobs beside the --set keys (see above).
inline constexpr const char* kStressPeople = "people";
inline constexpr const char* kStressAnchorError = "anchor_position_error_m";
inline constexpr const char* kStressPacketLoss = "packet_loss";

inline constexpr int kMaxVarySteps = 1000;   // STEPS per key
inline constexpr int kMaxStressJobs = 10000; // points x seeds

// One --vary KEY=START:STOP:STEPS.
struct StressVary {
  std::string key;
  double start = 0.0;
  double stop = 0.0;
  int steps = 1;

  // The STEPS values, linear from start to stop inclusive (one step: start), each rounded to 12
  // significant digits so 0:0.3:4 gives 0, 0.1, 0.2, 0.3 exactly as typed.
  std::vector<double> Values() const;
};

// Parses "KEY=START:STOP:STEPS". Throws core::InputError "vary <text>: expected KEY=START:STOP:STEPS ..."
// for a missing part, a key with characters other than [A-Za-z0-9_.], START or STOP not a finite number,
// STEPS not an integer in 1..1000, or STEPS = 1 with START != STOP. Whether the key exists is checked
// against the scene by RunStress.
StressVary ParseVary(const std::string& text);

// A parameter value as it is passed to --set and shown in tables: %.12g ("0.1", "3", "-2.5").
std::string FormatStressValue(double value);

struct StressOptions {
  std::string scene;       // built-in name or scene YAML path
  std::string layout;      // anchor layout; empty = the scene's default
  std::string trajectory;  // empty = the scene's default
  std::string model;       // classifier model file (for the weighted methods)
  std::vector<StressVary> vary;  // one or two keys, distinct
  int seeds = 3;                 // runs per point, 1..10000
  uint64_t seed = 1;             // first seed
  double duration_s = 30.0;      // per run; 0 = one lap of the trajectory
  double rate_hz = 50.0;
  std::vector<std::pair<std::string, std::string>> sets;  // fixed --set overrides, applied before the varied key
  std::vector<core::Method> methods = {core::Method::kNwls, core::Method::kWls, core::Method::kRobust,
                                       core::Method::kOracle};
  std::string out = "results/stress";
  ShardSpec shard;         // 1/1 = the whole sweep
  bool resume = false;     // keep the jobs that are complete (jobs/<id>.json with this plan)
  bool keep_runs = false;  // keep each job's measurement CSV (runs/) and per-epoch results (results/)
  bool plots = true;       // draw the figures (needs gnuplot)

  // False with the reason: empty scene, model or out; no --vary or more than two; a key varied twice;
  // seeds outside 1..10000; a negative or non-finite duration; no method; more than kMaxStressJobs jobs.
  bool IsValid(std::string* why) const;
};

// One table row: a point (its values, in the order of `vary`) and a method, over the point's seeds.
struct StressRow {
  std::vector<double> values;
  std::string method;
  int seeds = 0;  // runs with an error value for this method
  double mean_m = 0, mean_sd_m = 0, mean_min_m = 0, mean_max_m = 0;  // NaN when no run had an error
  double p95_m = 0, p95_sd_m = 0, p95_min_m = 0, p95_max_m = 0;
  double availability = 0, availability_min = 0;
};

struct StressReport {
  int points = 0;
  int jobs_planned = 0;
  int jobs_run = 0;
  int jobs_kept = 0;
  std::string partial;  // shards: the partial manifest written; else empty
  std::string table_csv, table_md, summary_json;  // whole runs (and merges)
  std::vector<std::string> plots;                 // PNGs written
  std::vector<StressRow> rows;
};

// Runs the sweep (or its shard). Checks everything first: the scene, layout and trajectory exist, the
// model loads, every varied key and value and every fixed set is one generate accepts (a key generate does
// not know, a value out of its range, people more than the scene has, all naming "vary <key>" or "set
// <key>"). Throws core::InputError for those and for an unwritable folder. Progress: one note per job.
StressReport RunStress(const StressOptions& options, const Messages& messages = {});

// Builds table.csv, table.md, summary.json and the plots in `out` from merged job results (uwbsim merge of
// stress partials): the same table and summary bytes as the unsharded run. Throws core::InputError when the
// partials' configuration does not plan the same jobs in this uwbsim version.
StressReport FinishMergedStress(const MergedJobs& merged, const std::string& out, const Messages& messages = {});

}  // namespace uwb::pipeline
