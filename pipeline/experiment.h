#pragma once
// The paper's experiment end to end (`uwbsim experiment`): training recordings, the models of Tables II-VII
// (and the Table I grid under the paper profile), the test runs, localization with every method, and the
// report. The configuration is io::ExperimentConfig (built in: scenes/experiments/paper.yaml).
//
// The work is a fixed list of independent jobs (pipeline/jobs.h), so it shards, resumes and merges:
//   baseline-<test>             the test run, localized with nwls, robust and oracle
//   model-<training>-<set>      the training recordings, the model, and every test a table pairs it with,
//                               localized with wls-paper and wls, plus the classifier's metrics there
//   sweep-<L>x<N>x<E>           one Table I row (hyperparameters on)
//   video                       (--video) the corridor 9-anchor test with the WLS estimate drawn
// Output folder (default results/experiment/):
//   data/<training>-los.csv, data/<training>-nlos.csv (+ .meta.json)   training recordings
//   runs/<test>.csv (+ .meta.json)                                       test runs (runs/<test>.mcap, a ROS 2
//                                                                        bag, with runs_format mcap)
//   models/<training>-<set>.uwbmodel
//   results/<test>--baseline.csv, results/<test>--<training>-<set>.csv   per-epoch results
//   jobs/<id>.json                                                       each job's result
//   plots/<table>-<test>/*.png, report.md, summary.json                  written last (format: experiment.cc,
//                                                                        documented in scenes/experiments/README.md)
#include <cstdint>
#include <optional>
#include <string>

#include "io/experiment_config.h"
#include "pipeline/generate.h"
#include "pipeline/jobs.h"
#include "pipeline/messages.h"
#include "pipeline/shard.h"

namespace uwb::pipeline {

struct ExperimentOptions {
  std::string config;               // YAML file; empty = the built-in scenes/experiments/paper.yaml
  std::string profile = "quick";    // a profile of the config
  std::optional<uint64_t> seed;     // overrides the config's seed
  // The test runs' file format under runs/ (csv or mcap); unset = the config's runs_format (default csv).
  // The training recordings under data/ stay CSV.
  std::optional<DataFormat> runs_format;
  std::string out = "results/experiment";
  bool video = false;               // add the corridor 9-anchor video job (renders/)
  bool resume = false;              // keep the jobs that are complete (jobs/<id>.json with this plan)
  ShardSpec shard;                  // 1/1 = the whole experiment
  // Jobs run at once, each training on one core (0 = one per core). The outputs are the same bytes for any
  // count: a model's bytes depend on its slices (TrainOptions::threads), not on the cores that ran them.
  int jobs = 0;

  // False with the reason for an empty out or profile, or jobs outside 0..64.
  bool IsValid(std::string* why) const;
};

struct ExperimentReport {
  int jobs_planned = 0;
  int jobs_run = 0;
  int jobs_kept = 0;
  std::string partial;       // shards: the partial manifest written; else empty
  std::string report_md;     // whole runs: the report written
  std::string summary_json;  // whole runs
  std::string headline;      // a few lines for the terminal: each table's NWLS and WLS (all inputs) means
};

// The built-in configuration's path (scenes/experiments/paper.yaml under the data folder).
std::string BuiltInExperimentConfig();

// Runs the experiment (or its shard). Progress: one note per job with the time elapsed, and the steps of
// each job. Throws core::InputError for a bad config (file:line: key), a scene, layout or trajectory that
// does not exist (naming the config key), an unknown profile, and an unwritable folder.
ExperimentReport RunExperiment(const ExperimentOptions& options, const Messages& messages = {});

// Builds report.md, summary.json and the plots in `out` from merged job results (uwbsim merge of
// experiment partials): the same summary.json bytes as the unsharded run.
ExperimentReport FinishMergedExperiment(const MergedJobs& merged, const std::string& out,
                                        const Messages& messages = {});

}  // namespace uwb::pipeline
