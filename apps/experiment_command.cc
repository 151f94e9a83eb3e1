// `uwbsim experiment`: flags into pipeline::ExperimentOptions, then pipeline/experiment.h.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "core/error.h"
#include "core/text.h"
#include "pipeline/experiment.h"
#include "pipeline/preflight.h"

namespace uwb::apps {
namespace {

struct ExperimentArgs {
  pipeline::ExperimentOptions options;
  std::string shard;
  std::string seed;
  pipeline::DataFormat runs_format = pipeline::DataFormat::kCsv;
  CLI::Option* format_flag = nullptr;  // given: overrides the config's runs_format
  bool quiet = false;
};

void RunExperiment(ExperimentArgs& args) {
  if (!args.shard.empty()) args.options.shard = pipeline::ParseShard(args.shard);
  pipeline::CheckOutputDir(args.options.out, "--out");
  // pipeline/experiment.h's layout of --out.
  pipeline::CheckOutputsDistinct({{args.options.config, "--config"}},
                                 pipeline::FolderOutputs(args.options.out, "--out",
                                                         {"report.md", "summary.json", "data/", "models/", "runs/",
                                                          "results/", "plots/", "video/", "jobs/"}));
  if (args.format_flag->count() > 0) args.options.runs_format = args.runs_format;
  if (!args.seed.empty()) {
    uint64_t seed = 0;
    SetSeedFlag(args.seed, "--seed", &seed);
    args.options.seed = seed;
  }
  const auto t0 = std::chrono::steady_clock::now();
  pipeline::ExperimentReport r;
  RunResumable(args.options.out, "jobs",
               [&] { r = pipeline::RunExperiment(args.options, StderrMessages(args.quiet)); });
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.partial.empty()) {
    PrintPartialWritten(r.partial, args.options.shard.ToString(), r.jobs_run, r.jobs_kept, r.jobs_planned, s);
    return;
  }
  std::printf("%s", r.headline.c_str());
  std::printf("wrote %s and %s: %d job(s), %d run, %d kept (%.1f s)\n", EscapeNonPrintable(r.report_md).c_str(),
              EscapeNonPrintable(r.summary_json).c_str(), r.jobs_planned, r.jobs_run, r.jobs_kept, s);
}

}  // namespace

void AddExperimentCommand(CLI::App& app) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* cmd = app.add_subcommand("experiment", "Run the paper's experiment end to end (Tables I-VII) and write a report");
  cmd->footer(
      "Generates the training recordings (each labelled as a whole, as in the paper), trains one model per\n"
      "feature set of Tables II-V and the lobby model of Tables VI-VII, generates the test runs, localizes them\n"
      "with nwls, wls-paper, wls, robust and oracle, and writes --out/report.md (every table beside the paper's\n"
      "own figures, classifier metrics, CDF and trajectory plots) and --out/summary.json (schema in\n"
      "scenes/experiments/README.md), with the per-epoch result CSVs and the models.\n"
      "The built-in configuration is scenes/experiments/paper.yaml: copy it and pass --config to change it.\n"
      "--profile quick (default) is fast; --profile paper uses the paper's 10x300 network for 300 epochs and adds\n"
      "Table I. --format mcap (or the config's runs_format: mcap) writes the test runs as ROS 2 bags\n"
      "(runs/<test>.mcap) and localizes, classifies and draws from them; the training recordings stay CSV.\n"
      "The same seed gives the same summary.json bytes. The work is split into jobs: --shard K/N runs\n"
      "every N-th job into a partial folder and `uwbsim merge` combines them into what one run writes; after a\n"
      "kill, --resume keeps the jobs that are complete; --jobs runs jobs at once on the cores.\n"
      "Examples:\n"
      "  uwbsim experiment\n"
      "  uwbsim experiment --profile paper --out results/paper\n"
      "  parallel uwbsim experiment --out part{} --shard {}/3 ::: 1 2 3 && uwbsim merge part1 part2 part3 --out results/experiment");
  cmd->add_option("--config", args->options.config, "Experiment YAML (default: the built-in scenes/experiments/paper.yaml)");
  cmd->add_option("--profile", args->options.profile, "Profile of the config: quick or paper")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Base seed, a decimal integer in [0, 2^64-1] (default: the config's); training runs use it, test runs\n"
                  "seed + 1")
      ->type_name("SEED");
  cmd->add_option("--out", args->options.out, "Output folder (created)")->capture_default_str();
  args->format_flag = cmd->add_option("--format", args->runs_format,
                                      "Test run file format under runs/, csv or mcap (default: the config's runs_format, else csv)")
                          ->transform(EnumNames(RunFormatNames()));
  cmd->add_flag("--video", args->options.video, "Also render the corridor 9-anchor test with the WLS estimate (MP4)");
  cmd->add_flag("--resume", args->options.resume, "Keep the jobs a killed run completed in --out and run the rest");
  cmd->add_option("--jobs", args->options.jobs,
                  "Jobs at once, each training on one core (default 0: one per core); the outputs are the same bytes")
      ->check(IntegerIn(0, 64))
      ->capture_default_str();
  cmd->add_option("--shard", args->shard, "Run only shard K of N (K/N), writing a partial folder for `uwbsim merge`");
  cmd->add_flag("--quiet", args->quiet, "No progress lines");
  cmd->callback([args] { RunExperiment(*args); });
}

}  // namespace uwb::apps
