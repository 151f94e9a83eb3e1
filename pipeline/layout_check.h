#pragma once
// Regression-testing an anchor layout (`uwbsim layout-check`): N seeded runs of a trajectory with the
// layout (one of the scene's, or a planned one from an anchors file), each generated, localized with the
// model and evaluated against truth, then the pooled statistics checked against limits and a baseline.
//
// The work is one job per seed (pipeline/jobs.h), so it shards, resumes and merges:
//   seed-<n>    runs/seed-<n>.csv (+ .meta.json), results/seed-<n>.csv, jobs/seed-<n>.json
// and, from every job, written last in the output folder:
//   summary.json   the result (format uwbsim-layout-check, documented in pipeline/README.md); --json writes
//                  the same bytes elsewhere, and either is a valid --baseline
//   junit.xml      one testcase per limit, in the JUnit schema Jenkins and GitLab read; --junit copies it
// Statistics pool the solved epochs of every seed; the same options give the same summary.json bytes,
// sharded and merged or not.
#include <cstdint>
#include <string>
#include <vector>

#include "core/estimate.h"
#include "core/measurement.h"
#include "pipeline/jobs.h"
#include "pipeline/messages.h"
#include "pipeline/shard.h"

namespace uwb::pipeline {

// The limits; NaN = not checked. Each error and availability limit applies to every method.
struct LayoutLimits {
  double max_mean_m = core::kNaN;          // mean 2-D error over the pooled solved epochs, metres
  double max_p95_m = core::kNaN;           // its 95th percentile (linear interpolation), metres
  double min_coverage = core::kNaN;        // share of ticks with enough anchors heard (>= 3 in 2-D), [0, 1]
  double min_availability = core::kNaN;    // share of ticks solved with status ok, [0, 1]
  // Increase of the mean and of the p95 over the baseline's, percent ((value - base) / base * 100).
  // Needs a baseline.
  double max_regression_pct = core::kNaN;
};

// Limits on the ticks when the robot is inside one of the scene's zones (YAML `zones:`), by the robot base's
// true position on the trajectory; NaN = not checked. Each applies to every method.
struct ZoneLimits {
  std::string zone;                     // a zone of the scene
  double max_mean_m = core::kNaN;       // mean 2-D error over the solved epochs in the zone, metres
  double max_p95_m = core::kNaN;        // their 95th percentile, metres
  double min_availability = core::kNaN; // share of the zone's ticks solved with status ok, [0, 1]
};

// Parses "ZONE:key=value,key=value" with keys max_mean_m, max_p95_m, min_availability (the form of
// `layout-check --zone-limit`). Throws core::InputError naming `flag` for a malformed text or an unknown key.
ZoneLimits ParseZoneLimits(const std::string& text, const std::string& flag);

struct LayoutCheckOptions {
  std::string scene;         // built-in name or scene YAML path
  std::string layout;        // one of the scene's layouts; or
  std::string anchors_file;  // a planned layout (sim::LoadAnchorLayoutFile); exactly one of the two
  std::string trajectory;    // empty = the scene's default_trajectory
  std::string model;         // classifier model file (for the weighted methods)
  std::vector<core::Method> methods = {core::Method::kWls};
  int seeds = 3;             // runs with seeds first_seed .. first_seed + seeds - 1
  uint64_t first_seed = 1;
  double duration_s = 0.0;   // per run; 0 = one lap of the trajectory
  double rate_hz = 50.0;     // tick rate
  LayoutLimits limits;
  std::vector<ZoneLimits> zone_limits;  // per zone of the scene (each zone at most once)
  std::string baseline;      // optional: the summary.json / --json of an earlier layout-check
  std::string json;          // optional: also write summary.json's bytes here
  std::string junit;         // optional: also write junit.xml's bytes here
  std::string out = "results/layout-check";
  ShardSpec shard;           // 1/1 = every seed
  bool resume = false;       // keep the seeds whose jobs/<id>.json is complete for this plan

  // False with the reason for an empty scene, model or out, neither or both of layout and anchors_file,
  // no methods, seeds < 1, a duration < 0 or a rate <= 0, a limit that is not finite or out of range
  // (shares in [0, 1], metres and percent >= 0), or max_regression_pct without a baseline, a zone limit
  // without a zone name or a limit, or a zone given twice.
  bool IsValid(std::string* why) const;
};

// One limit as checked.
struct LayoutLimitResult {
  std::string name;        // "wls.mean_m", "coverage", "wls.availability", "wls.mean_regression_pct", ...
  std::string comparison;  // "<=" or ">="
  double value = core::kNaN;      // NaN when there is nothing to measure (no solved epoch): fails
  double threshold = core::kNaN;
  double margin = core::kNaN;     // threshold - value for "<=", value - threshold for ">="; < 0 fails
  std::string unit;        // "m", "share", "%"
  bool pass = false;
};

struct LayoutCheckReport {
  int jobs_planned = 0;
  int jobs_run = 0;
  int jobs_kept = 0;
  std::string partial;       // shards: the partial manifest written; else empty (no summary then)
  std::string summary_json;  // whole runs and merges
  std::string junit_xml;
  std::vector<LayoutLimitResult> limits;
  bool pass = false;         // every limit holds
  std::string table;         // the limit table for the terminal (limit, value, threshold, margin, result)
};

// Runs the check (or its shard). Progress: one note per seed. Throws core::InputError for invalid options,
// a scene, layout, trajectory or model that does not exist (naming it), an anchors file that is malformed
// or invalid for the scene (file:line: field, naming the anchor), a baseline that is not a layout-check
// JSON or lacks a checked method, and an unwritable folder. A failed limit is not an error: see `pass`.
LayoutCheckReport RunLayoutCheck(const LayoutCheckOptions& options, const Messages& messages = {});

// Builds summary.json and junit.xml in `out` from merged job results (uwbsim merge of layout-check
// partials): the same summary.json bytes as the unsharded run.
LayoutCheckReport FinishMergedLayoutCheck(const MergedJobs& merged, const std::string& out,
                                          const Messages& messages = {});

// The JUnit XML of a check: <testsuites> with one <testsuite name tests failures errors time> holding one
// <testcase classname name time> per limit (name = the limit's name), a failed one with <failure message
// type="LimitFailed"> and a text. Attribute and text characters are escaped (XML 1.0; characters XML cannot
// carry become '?'). `time_s` is the suite's run time, seconds.
std::string FormatLayoutJunit(const std::string& suite_name, const std::string& classname,
                              const std::vector<LayoutLimitResult>& limits, double time_s);

}  // namespace uwb::pipeline
