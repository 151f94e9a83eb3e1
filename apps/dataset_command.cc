// `uwbsim dataset` and `uwbsim merge`: flags into pipeline::DatasetOptions / MergeOptions, then
// pipeline/dataset.h.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/data_flags.h"
#include "core/error.h"
#include "pipeline/dataset.h"
#include "pipeline/jobs.h"
#include "pipeline/merge.h"
#include "pipeline/preflight.h"

namespace uwb::apps {
namespace {

struct DatasetArgs {
  pipeline::DatasetOptions options;
  std::string shard;
  pipeline::DataFormat format = pipeline::DataFormat::kCsv;
  CLI::Option* format_flag = nullptr;  // given: overrides the recipe's format
  bool quiet = false;
};

void RunDataset(DatasetArgs& args) {
  if (!args.shard.empty()) args.options.shard = pipeline::ParseShard(args.shard);
  if (args.format_flag->count() > 0) args.options.format = args.format;
  pipeline::CheckOutputDir(args.options.out, "--out");
  pipeline::CheckOutputsDistinct({{args.options.recipe, "--recipe"}},
                                 pipeline::FolderOutputs(args.options.out, "--out", {"manifest.json"}));
  pipeline::DatasetReport r;
  RunResumable(args.options.out, "runs", [&] { r = pipeline::Dataset(args.options, StderrMessages(args.quiet)); });
  std::printf("wrote %s: %d of %d run(s) (%d generated, %d kept), %ld rows\n", EscapeNonPrintable(r.manifest).c_str(),
              r.runs_in_shard, r.runs_planned, r.runs_generated, r.runs_kept, r.rows);
}

void RunMerge(const pipeline::MergeOptions& options) {
  pipeline::CheckOutputDir(options.out, "--out");
  // --out may be one of the inputs (nothing is copied onto itself), but not inside one: that copy would
  // copy itself.
  std::vector<pipeline::PathUse> inputs;
  for (const std::string& in : options.inputs) inputs.push_back({in, "inputs", /*tree=*/true});
  pipeline::CheckOutputsDistinct(inputs, {{options.out, "--out"}});
  std::printf("%s\n", EscapeNonPrintable(pipeline::Merge(options, StderrMessages())).c_str());
}

}  // namespace

const std::vector<std::pair<std::string, pipeline::DataFormat>>& RunFormatNames() {
  static const std::vector<std::pair<std::string, pipeline::DataFormat>> names = {
      {pipeline::DataFormatName(pipeline::DataFormat::kCsv), pipeline::DataFormat::kCsv},
      {pipeline::DataFormatName(pipeline::DataFormat::kMcap), pipeline::DataFormat::kMcap}};
  return names;
}

void RunResumable(const std::string& out, const char* steps, const std::function<void()>& work) {
  std::error_code ec;
  const bool existed = std::filesystem::exists(out, ec);
  try {
    work();
  } catch (const core::InputError& e) {
    const bool kept = std::filesystem::exists(out, ec) && !std::filesystem::is_empty(out, ec);
    if (!kept || existed) throw;  // nothing written, or a folder that held runs before: as it was said
    throw core::InputError(std::string(e.what()) + "; the " + steps + " completed so far are kept in '" + out +
                           "' (--resume continues)");
  }
}

void AddDatasetCommand(CLI::App& app) {
  auto args = std::make_shared<DatasetArgs>();
  CLI::App* cmd = app.add_subcommand("dataset", "Generate a labelled training set from a recipe (scenes x layouts x "
                                                "trajectories x seeds)");
  cmd->footer(
      "Runs `generate` once per run of the recipe (scenes/recipes/README.md: scenes, layouts, trajectories, seed\n"
      "ranges, durations, rates and --set overrides, each a value or a [min, max] range drawn per run) and writes\n"
      "into --out one CSV and its .meta.json per run, named run-NNNN-<scene>-<layout>-<trajectory>-s<seed>.csv,\n"
      "then manifest.json (rows per class and condition per run, totals, parameters, the uwbsim version).\n"
      "With the recipe's `format: mcap` or --format mcap each run is a ROS 2 bag (.mcap, as generate --format\n"
      "mcap writes, with the --mcap-* / --*-topic / --ros-msg-package / --epoch-ns options); the manifest counts\n"
      "its rows from the bag's labels, and the format and bag options are part of the recipe's fingerprint.\n"
      "The same recipe gives the same bytes. The recipe is checked whole before anything is written.\n"
      "--shard K/N writes only runs K, K+N, K+2N, ... (1-based) and partial-K-of-N.json instead of manifest.json;\n"
      "`uwbsim merge` combines the N folders into exactly what one unsharded run writes. Every file is written\n"
      "atomically; after a kill, --resume keeps the runs that are complete (the size and SHA-256 their sidecar\n"
      "records) and generates the rest; a folder of another recipe or --shard is refused.\n"
      "Progress goes to stderr. `uwbsim train --data DIR` trains on a dataset folder (or its manifest.json).\n"
      "Examples:\n"
      "  uwbsim dataset --recipe scenes/recipes/training.yaml --out data/training\n"
      "  parallel uwbsim dataset --recipe R.yaml --out part{} --shard {}/3 ::: 1 2 3 && \\\n"
      "      uwbsim merge part1 part2 part3 --out data/training");
  cmd->add_option("--recipe", args->options.recipe, "Recipe YAML file (e.g. scenes/recipes/training.yaml)")->required();
  cmd->add_option("--out", args->options.out, "Output folder (created; must be empty unless --resume)")->required();
  cmd->add_option("--shard", args->shard, "Run only shard K of N (K/N, 1 <= K <= N), writing a partial output");
  args->format_flag =
      cmd->add_option("--format", args->format, "Run file format, csv or mcap (default: the recipe's format:, else csv)")
          ->transform(EnumNames(RunFormatNames()));
  AddBagWriterFlags(cmd, &args->options.mcap);
  args->options.jobs = 0;  // every core; the library's default is one thread
  cmd->add_option("--jobs", args->options.jobs, "Threads casting each run's rays (0: one per core); the files do not depend on it")
      ->check(IntegerIn(0, pipeline::kMaxJobs))
      ->capture_default_str()
      ->type_name("N");
  cmd->add_flag("--resume", args->options.resume,
                "Finish a killed run in --out: keep runs whose file and sidecar are complete (size and SHA-256) "
                "and match the recipe");
  cmd->add_flag("--quiet", args->quiet, "No progress lines");
  cmd->callback([args] { RunDataset(*args); });

  auto merge = std::make_shared<pipeline::MergeOptions>();
  CLI::App* m = app.add_subcommand("merge", "Combine the partial outputs of `dataset` or `experiment --shard K/N`");
  m->footer(
      "Reads each folder's partial-K-of-N.json, checks that they come from one recipe or configuration\n"
      "(fingerprint, shard count, uwbsim version) and together hold every shard once, copies the files into --out\n"
      "(atomically; nothing is copied onto itself when --out is one of the inputs) and writes what an unsharded\n"
      "run writes: a dataset's manifest.json, or an experiment's report.md and summary.json (the same bytes),\n"
      "or a layout-check's summary.json (the same bytes) and junit.xml, printing its limit table.\n"
      "Example: uwbsim merge part1 part2 part3 --out data/training");
  m->add_option("inputs", merge->inputs, "Partial output folders")->required();
  m->add_option("--out", merge->out, "Output folder (created)")->required();
  m->callback([merge] { RunMerge(*merge); });
}

}  // namespace uwb::apps
