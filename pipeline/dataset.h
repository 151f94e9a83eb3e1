#pragma once
// A labelled training set from a recipe (io/recipe.h): one pipeline::Generate call per run, each run's
// CSV and its run metadata sidecar under a deterministic name, then `manifest.json` (format below and in
// scenes/recipes/README.md). Shardable (`--shard K/N`, pipeline/shard.h) with a merge that writes exactly
// what an unsharded run writes, and resumable after a kill.
//
// Output folder of a whole run:
//   run-0000-office-default-train_los-s1.csv            measurement CSV (generate's schema), or with format
//                                                       mcap a ROS 2 bag run-0000-...-s1.mcap (io/ros2_bag.h)
//   run-0000-office-default-train_los-s1.csv.meta.json  its run metadata (io/run_metadata.h)
//   ...
//   manifest.json                                       written last
// A shard K of N writes only its runs and `partial-K-of-N.json` (the manifest's format with a "shard"
// field and only its runs) instead of manifest.json, so a partial folder is never taken for a dataset.
//
// manifest.json (fixed key order, 2-space JSON, so the same recipe gives the same bytes):
//   {"format": "uwbsim-dataset-manifest", "version": 1, "uwbsim_version": "0.1.0",
//    "fingerprint": "<16 hex digits: FNV-1a 64 of every planned run's parameters and file name>",
//    ["shard": "K/N",]                      (partial manifests only)
//    "runs_planned": 27,                    (runs in the whole recipe)
//    "runs": [{"index": 0, "file": "run-0000-office-default-train_los-s1.csv",
//              "meta": "run-0000-office-default-train_los-s1.csv.meta.json",
//              "scene": "office", "scene_source": "office", "layout": "default", "trajectory": "train_los",
//              "seed": 1,
//              "parameters": {"duration_s": 120.0, "rate_hz": 50.0, "randomize": false,
//                             "sets": [{"key": "nlos_bias_scale", "value": "1.137"}]},
//              "bytes": 3039804, "sha256": "<64 hex: the run file's>", "meta_sha256": "<64 hex: the sidecar's>",
//              "rows": 29997,
//              "rows_by_class": {"los": 28937, "nlos": 1060},
//              "rows_by_condition": {"los": 28937, "nlos_soft": 1060, "nlos_hard": 0}}, ...],
//    "totals": {"runs": 27, "rows": ..., "bytes": ..., "rows_by_class": {...}, "rows_by_condition": {...}}}
// duration_s is the simulated duration (one lap when the recipe says 0); the drawn domain-randomization
// parameters, once they exist, are in each run's sidecar.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/recipe.h"
#include "pipeline/generate.h"
#include "pipeline/messages.h"
#include "pipeline/shard.h"

namespace uwb::pipeline {

// One planned run.
struct DatasetRun {
  int index = 0;             // 0-based, in recipe order (entries, then layouts, trajectories, seeds)
  std::string file;          // output CSV name inside the dataset folder
  std::string scene;         // the scene's name: field
  GenerateOptions generate;  // out is the file name only; Dataset puts it in the folder
  int line = 0;              // recipe line of the entry, for messages
};

struct DatasetPlan {
  std::vector<DatasetRun> runs;
  // FNV-1a 64 (hex) of every run's parameters and file name and the uwbsim version: the identity merge and
  // --resume check, the same on every host.
  std::string fingerprint;
};

// Expands a recipe into runs and checks, before anything is written, that every scene loads, every layout
// and trajectory exists, and every set key and value is accepted (ranges at both ends). Range values are
// drawn here: uniform in [min, max], from a hash of (entry index, layout, trajectory, seed, key), rounded
// to 3 decimals, so a run's parameters do not depend on the shard or on the other runs. Throws
// core::InputError "<recipe>:<line>: runs[i].<key>: ..." otherwise. `format` is the runs' file format (csv or
// mcap: the file names end in it) and `mcap` the bag options of format mcap; both are in the fingerprint
// (the bag options only for mcap), so a resume or merge across formats or bag options is refused.
DatasetPlan PlanDataset(const io::Recipe& recipe, DataFormat format = DataFormat::kCsv,
                        const io::Ros2BagWriterOptions& mcap = {});

// The recipe's `format:` ("csv" or "mcap") as a DataFormat.
DataFormat RecipeDataFormat(const io::Recipe& recipe);

struct DatasetOptions {
  std::string recipe;  // recipe YAML file
  std::string out;     // output folder (created); must be empty unless resume
  ShardSpec shard;     // 1/1 = everything
  bool resume = false; // finish a killed run: keep runs whose file and sidecar are complete and match the plan
  // The runs' file format (csv or mcap); unset = the recipe's `format:` (default csv).
  std::optional<DataFormat> format;
  // Format mcap: compression, NodeFrame2 package, topics, epoch (io/ros2_bag.h), the same for every run.
  io::Ros2BagWriterOptions mcap;
  // Threads casting each run's rays (GenerateOptions::jobs: 0 = one per core); the files do not depend on it.
  int jobs = 1;

  // False with the reason for an empty recipe or out, or jobs outside 0..64.
  bool IsValid(std::string* why) const;
};

struct DatasetReport {
  int runs_planned = 0;    // in the whole recipe
  int runs_in_shard = 0;
  int runs_generated = 0;
  int runs_kept = 0;       // already complete (resume)
  long rows = 0;           // in this shard's runs
  std::string manifest;    // path of manifest.json or partial-K-of-N.json
};

// Generates the runs of options.shard into options.out and writes the manifest (last, atomically). Every
// file is written atomically, so a killed run leaves complete files only (and hidden temporaries, which
// --resume removes). Throws core::InputError for a bad recipe (as ReadRecipe / PlanDataset, before
// anything is written), invalid bag options with format mcap ("dataset options: mcap.<why>", likewise before
// anything is written), a non-empty out without resume, or (resume) a folder made with other settings: a
// manifest of another recipe or shard, a run file of another shard or not of this recipe, or a sidecar
// describing another run. With resume a run is kept only when its file has the size and SHA-256 its
// sidecar records (and the sidecar the SHA-256 the folder's manifest records); the others are generated again.
// One progress note per run.
DatasetReport Dataset(const DatasetOptions& options, const Messages& messages = {});

struct MergeOptions {
  std::vector<std::string> inputs;  // partial output folders (each with one partial-K-of-N.json)
  std::string out;                  // output folder; may be one of the inputs
};

// Combines partial outputs into exactly what an unsharded run writes (the same files, the same
// manifest.json bytes). Throws core::InputError naming the folder for a missing partial manifest, partials
// of different recipes (fingerprints), counts or versions, a shard given twice or missing, a run file or
// sidecar missing or not of the size and SHA-256 its partial manifest records (naming the shard's file; every
// run is checked before anything is written), or a non-empty out that is not an input. An input used as out
// loses its partial manifest once the manifest is written.
DatasetReport MergeDatasets(const MergeOptions& options, const Messages& messages = {});

// Training inputs: every path that is a dataset folder (with manifest.json) or a manifest.json is replaced
// by the dataset's run files (CSVs or bags), in manifest order; other paths are kept. Throws core::InputError for a folder
// without manifest.json (naming a partial manifest when there is one: merge first) or a bad manifest.
std::vector<std::string> ExpandDatasetPaths(const std::vector<std::string>& paths);

// The row counts of a run by class (los label) and condition: a measurement CSV's los and condition columns,
// or any other run (a bag) read whole through io::LoadMeasurementLog, counted from its ground truth.
struct RowCounts {
  long rows = 0;
  long los = 0, nlos = 0;                          // by the los label
  long cond_los = 0, nlos_soft = 0, nlos_hard = 0;  // by the condition column
};
// Throws core::InputError as core::CsvReader / io::LoadMeasurementLog do, or for a CSV without los /
// condition columns.
RowCounts CountRows(const std::string& path);

}  // namespace uwb::pipeline
