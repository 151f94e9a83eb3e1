// `uwbsim stress`: flags into pipeline::StressOptions, then pipeline/stress.h.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "core/error.h"
#include "core/text.h"
#include "pipeline/generate.h"
#include "pipeline/preflight.h"
#include "pipeline/stress.h"

namespace uwb::apps {
namespace {

struct StressArgs {
  pipeline::StressOptions options;
  std::vector<std::string> vary;
  std::vector<std::string> sets;
  std::string shard;
  bool no_plots = false;
  bool quiet = false;
};

void RunStress(StressArgs& args) {
  args.options.vary.clear();
  for (const std::string& v : args.vary) args.options.vary.push_back(pipeline::ParseVary(v));
  args.options.sets.clear();
  for (const std::string& kv : args.sets) args.options.sets.push_back(pipeline::ParseSet(kv));
  if (!args.shard.empty()) args.options.shard = pipeline::ParseShard(args.shard);
  args.options.plots = !args.no_plots;
  pipeline::CheckOutputDir(args.options.out, "--out");
  pipeline::CheckOutputsDistinct({{args.options.scene, "--scene"}, {args.options.model, "--model"}},
                                 pipeline::FolderOutputs(args.options.out, "--out",
                                                         {"table.csv", "table.md", "summary.json", "runs/", "results/",
                                                          "plots/", "jobs/"}));
  const auto t0 = std::chrono::steady_clock::now();
  pipeline::StressReport r;
  RunResumable(args.options.out, "jobs", [&] { r = pipeline::RunStress(args.options, StderrMessages(args.quiet)); });
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.partial.empty()) {
    PrintPartialWritten(r.partial, args.options.shard.ToString(), r.jobs_run, r.jobs_kept, r.jobs_planned, s);
    return;
  }
  std::printf("wrote %s, %s and %s: %d point(s), %d job(s), %d run, %d kept (%.1f s)\n",
              EscapeNonPrintable(r.table_csv).c_str(), EscapeNonPrintable(r.table_md).c_str(),
              EscapeNonPrintable(r.summary_json).c_str(), r.points, r.jobs_planned, r.jobs_run, r.jobs_kept, s);
  for (const std::string& png : r.plots) std::printf("  %s\n", EscapeNonPrintable(png).c_str());
}

}  // namespace

void AddStressCommand(CLI::App& app) {
  auto args = std::make_shared<StressArgs>();
  pipeline::StressOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand("stress", "Sweep generation parameters and plot how each method's error moves");
  cmd->footer(
      "Each sweep point x seed is one job: generate a run (the scene, layout and trajectory, with the point's\n"
      "values), localize it with --methods (P(LOS) from --model) and evaluate it against the truth. Writes\n"
      "--out/table.csv and table.md (per point and method: the mean over seeds of each run's mean and p95 error\n"
      "with their SD, min and max over seeds, and the availability), summary.json, and plots/: per varied key\n"
      "the mean, p95 and availability against it with the seeds' spread as bars; with two keys a heatmap of\n"
      "each method's mean error over the grid (and the per-key plots hold the other key at its first value).\n"
      "KEY is any --set key of `uwbsim generate` (sim/README.md: channel keys, material.<name>.<field>,\n"
      "diffraction) or people (the first N of the scene's walking people), anchor_position_error_m (the\n"
      "anchors the localizer is told are moved horizontally by this many metres, each in its own seeded\n"
      "direction; the simulation uses the true ones) or packet_loss (probability a range is dropped: the\n"
      "channel's packet_loss_probability). STEPS values run linearly from START to STOP inclusive (1..1000\n"
      "per key, at most 10000 jobs). Seeds --seed, --seed + 1, ... are the same at every point.\n"
      "--shard K/N runs every N-th job into a partial folder; `uwbsim merge` combines the shards into the same\n"
      "table.csv and summary.json bytes as one run. After a kill, --resume keeps the jobs that are complete.\n"
      "Examples:\n"
      "  uwbsim stress --scene lobby --model office.uwbmodel --vary people=0:3:4 --seeds 3 --out stress/people\n"
      "  uwbsim stress --scene corridor --anchors 5 --model office.uwbmodel \\\n"
      "      --vary anchor_position_error_m=0:0.5:6 --vary packet_loss=0:0.6:4 --duration 20 --out stress/grid\n"
      "  uwbsim stress --scene office --model m.uwbmodel --vary nlos_bias_scale=0.5:2:4 --set sigma_los_m=0.05 --out s\n"
      "  parallel uwbsim stress --scene lobby --model m.uwbmodel --vary people=0:3:4 --out part{} --shard {}/3 \\\n"
      "      ::: 1 2 3 && uwbsim merge part1 part2 part3 --out stress/people");
  cmd->add_option("--scene", o.scene, SceneFlagHelp())->required();
  cmd->add_option("--anchors", o.layout, "Anchor layout name (default: the scene's default_layout)");
  cmd->add_option("--trajectory", o.trajectory, "Trajectory name (default: the scene's default_trajectory)");
  cmd->add_option("--model", o.model, "Classifier model file (P(LOS) for wls and wls-paper; not needed with --methods "
                                      "nwls,robust,oracle)");
  cmd->add_option("--vary", args->vary, "KEY=START:STOP:STEPS; once or twice (a grid)")->required();
  cmd->add_option("--seeds", o.seeds, "Runs per sweep point")
      ->check(IntegerIn(1, pipeline::kMaxStressJobs))
      ->capture_default_str();
  cmd->add_option("--seed", o.seed, "First seed")->check(Seed())->capture_default_str();
  AddDurationAndRateFlags(cmd, &o.duration_s, &o.rate_hz, "Seconds per run; 0 = one lap of the trajectory",
                          "Tick rate in Hz");
  cmd->add_option("--set", args->sets, "A fixed override for every run, key=value (as generate --set)");
  const std::vector<std::pair<std::string, core::Method>> methods = {{"nwls", core::Method::kNwls},
                                                                     {"wls-paper", core::Method::kWlsPaper},
                                                                     {"wls", core::Method::kWls},
                                                                     {"robust", core::Method::kRobust},
                                                                     {"oracle", core::Method::kOracle}};
  cmd->add_option("--methods", o.methods, "Comma-separated: nwls, wls-paper, wls, robust, oracle (default: nwls,wls,robust,oracle)")
      ->delimiter(',')
      ->transform(EnumNames(methods));
  cmd->add_option("--out", o.out, "Output folder (created)")->capture_default_str();
  cmd->add_option("--shard", args->shard, "Run only shard K of N (K/N), writing a partial folder for `uwbsim merge`");
  cmd->add_flag("--resume", o.resume, "Keep the jobs a killed run completed in --out and run the rest");
  cmd->add_flag("--keep-runs", o.keep_runs, "Keep each job's measurement CSV (runs/) and per-epoch results (results/)");
  cmd->add_flag("--no-plots", args->no_plots, "Write the tables only (no gnuplot needed)");
  cmd->add_flag("--quiet", args->quiet, "No progress lines");
  cmd->callback([args] { RunStress(*args); });
}

}  // namespace uwb::apps
