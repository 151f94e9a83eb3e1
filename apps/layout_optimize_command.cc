// `uwbsim layout-optimize`: flags into pipeline::LayoutOptimizeOptions, then pipeline/layout_optimize.h.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "core/error.h"
#include "core/text.h"
#include "pipeline/layout_optimize.h"
#include "pipeline/preflight.h"

namespace uwb::apps {
namespace {

struct LayoutOptimizeArgs {
  pipeline::LayoutOptimizeOptions options;
  // Numbers as text, parsed here so that a bad one is named by its flag.
  std::string count, budget, grid, height, dwell, draws, seed, jobs, shard, cells;
  bool quiet = false;
};

void RunLayoutOptimize(LayoutOptimizeArgs& args) {
  pipeline::LayoutOptimizeOptions& o = args.options;
  SetIntegerFlag(args.count, "--count", &o.count);
  SetNumberFlag(args.budget, "--budget", &o.budget_s, 0.0, kMaxDurationS, Lower::kOpen);
  SetNumberFlag(args.grid, "--grid", &o.sampling.grid_m);
  SetNumberFlag(args.height, "--height", &o.sampling.height_m);
  SetNumberFlag(args.dwell, "--dwell", &o.sampling.dwell_s);
  SetIntegerFlag(args.draws, "--draws", &o.sampling.draws);
  SetSeedFlag(args.seed, "--seed", &o.sampling.seed);
  SetIntegerFlag(args.jobs, "--jobs", &o.sampling.jobs);
  if (!args.shard.empty()) o.shard = pipeline::ParseShard(args.shard);
  if (!args.cells.empty()) o.cells = core::SplitList(args.cells);
  std::string why;
  if (!o.IsValid(&why)) {
    static const std::vector<std::pair<std::string, std::string>> kFlags = {
        {"mounts", "--mounts"}, {"count", "--count"}, {"budget", "--budget"}, {"model", "--model"},
        {"grid", "--grid"}, {"height", "--height"}, {"dwell", "--dwell"}, {"draws", "--draws"},
        {"jobs", "--jobs"}, {"method", "--method"}, {"out", "--out"}, {"name", "--name"}, {"shard", "--shard"}};
    core::ThrowInputError("layout-optimize", FieldAsFlag(why, kFlags));
  }
  pipeline::CheckOutputFile(o.out, "--out", pipeline::Parent::kCreated);
  pipeline::CheckOutputDir(o.report, "--report");
  std::vector<pipeline::PathUse> inputs = {{o.scene, "--scene"}, {o.mounts, "--mounts"}, {o.model, "--model"}};
  for (const std::string& cells : o.cells) inputs.push_back({cells, "--cells"});
  // The report folder as pipeline::RunLayoutOptimize names it when --report is not given.
  const std::string report =
      !o.report.empty() ? o.report
                        : (std::filesystem::path(o.out).parent_path() / (std::filesystem::path(o.out).stem().string() + "-report")).string();
  pipeline::CheckOutputsDistinct(
      inputs, pipeline::Uses({{{o.out, "--out"}, {o.save_cells, "--save-cells"}},
                              pipeline::FolderOutputs(report, "--report",
                                                      {"report.md", "coverage/", "search_progress.png",
                                                       "search_progress.csv", "search_progress.gp"})}));
  const auto t0 = std::chrono::steady_clock::now();
  const pipeline::LayoutOptimizeReport r = pipeline::RunLayoutOptimize(o, StderrMessages(args.quiet));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.shard.whole()) {
    std::printf(
        "wrote %s: shard %s, %d cells simulated (%.1f s); search all the shards' files with `uwbsim "
        "layout-optimize ... --cells FILE,FILE,...`\n",
        EscapeNonPrintable(r.cells_written).c_str(), o.shard.ToString().c_str(), r.cells_simulated, s);
    return;
  }
  std::printf("%s", r.table.c_str());
  if (!r.cells_written.empty())
    std::printf("wrote %s: %d cells simulated\n", EscapeNonPrintable(r.cells_written).c_str(), r.cells_simulated);
  std::printf("wrote %s and %s: %d layouts scored%s (%.1f s)\n", EscapeNonPrintable(r.layout_yaml).c_str(),
              EscapeNonPrintable(r.report_md).c_str(), r.evaluations, r.budget_hit ? ", the budget ran out" : "", s);
}

}  // namespace

void AddLayoutOptimizeCommand(CLI::App& app) {
  auto args = std::make_shared<LayoutOptimizeArgs>();
  pipeline::LayoutOptimizeOptions& o = args->options;
  o.sampling.grid_m = 1.0;  // the search scores hundreds of layouts: a coarser grid than `coverage`'s default
  CLI::App* cmd = app.add_subcommand("layout-optimize", "Choose N of the candidate anchor mounts that optimise p95 "
                                                        "error, mean error or availability over the floor");
  cmd->footer(
      "Simulates every floor cell the robot reaches (as `coverage` does) once with all the candidate mounts, then\n"
      "scores layouts by localizing each cell's ticks from their anchors' rows only: a farthest-point start of 3,\n"
      "greedy growth to --count, then swaps of one chosen mount for one unchosen until none improves or --budget\n"
      "seconds are spent (pipeline/layout_optimize.h says why). A tick without a fix counts as an error of the\n"
      "floor's diagonal. Writes --out (the layout, for `layout-check --anchors-file`) and a report folder\n"
      "(--report, default <out>-report/): report.md with the chosen layout against the scene's own layout of the\n"
      "same size, coverage maps side by side and the search's progress curve.\n"
      "Shards: the simulation (the costly half) splits over hosts with --shard K/N, each writing its cells to\n"
      "--out (a cells file, no search); the search then runs on all of them with --cells (the same scene, mounts,\n"
      "model and sampling flags; a file from other inputs is refused, naming what differs). --save-cells F keeps a\n"
      "whole run's cells, so another --count or --objective searches again without simulating.\n"
      "The mounts file (scenes/README.md, \"Candidate mounts\"):\n"
      "  mounts:   [{id: 0, position: [x, y, z], cost: 1}, ...]\n"
      "  segments: [{from: [x, y, z], to: [x, y, z], spacing: 1.0, cost: 1}, ...]   # sampled along a wall\n"
      "Example:\n"
      "  uwbsim layout-optimize --scene corridor --mounts scenes/layouts/corridor_mounts.yaml --count 5 \\\n"
      "      --model m.uwbmodel --out corridor_5.yaml && uwbsim layout-check --scene corridor --anchors-file corridor_5.yaml ...\n"
      "  parallel uwbsim layout-optimize --scene corridor --mounts M.yaml --count 5 --model m.uwbmodel --shard {}/2 \\\n"
      "      --out part{}.uwbcells ::: 1 2 && uwbsim layout-optimize ... --cells part1.uwbcells,part2.uwbcells --out c5.yaml");
  cmd->add_option("--scene", o.scene, SceneFlagHelp())->required();
  cmd->add_option("--mounts", o.mounts, "Candidate mounts YAML (mounts: and/or segments:)")->required();
  cmd->add_option("--count", args->count, "Anchors to place (>= 3)")->required()->type_name("N");
  cmd->add_option("--objective", o.objective, "p95, mean or availability (default: p95)")
      ->transform(EnumNames(std::vector<std::pair<std::string, pipeline::LayoutObjective>>{
          {"p95", pipeline::LayoutObjective::kP95},
          {"mean", pipeline::LayoutObjective::kMean},
          {"availability", pipeline::LayoutObjective::kAvailability}}));
  cmd->add_option("--model", o.model, "Classifier model file (P(LOS) for wls and wls-paper)");
  cmd->add_option("--method", o.method, "Localization method: nwls, wls-paper, wls or robust (default: wls)")
      ->transform(EnumNames(MethodNames()));
  cmd->add_option("--budget", args->budget, "Seconds for the search, (0, 86400] (default: 300)")->type_name("S");
  cmd->add_option("--grid", args->grid, "Cell size, metres (default: 1)")->type_name("M");
  cmd->add_option("--height", args->height, "Tag height, metres (default: the robot's tag, 0.80)")->type_name("M");
  cmd->add_option("--dwell", args->dwell, "Seconds the tag stands still per cell and draw (default: 1)")->type_name("S");
  cmd->add_option("--draws", args->draws, "Noise draws per cell (default: 3)")->type_name("N");
  cmd->add_option("--seed", args->seed, "Seed, a decimal integer in [0, 2^64-1] (default: 1)")->type_name("SEED");
  cmd->add_option("--jobs", args->jobs, "Threads (default 0: one per core); the result does not depend on it")
      ->type_name("N");
  cmd->add_option("--name", o.name, "Name of the chosen layout in --out")->capture_default_str();
  cmd->add_option("--out", o.out, "The chosen layout (YAML)")->capture_default_str();
  cmd->add_option("--report", o.report, "Report folder (default: <out without .yaml>-report)");
  cmd->add_option("--shard", args->shard, "Simulate only shard K of N (K/N) of the cells, writing them to --out")
      ->type_name("K/N");
  cmd->add_option("--cells", args->cells, "Search the cells files of every shard (comma-separated) instead of simulating")
      ->type_name("FILES");
  cmd->add_option("--save-cells", o.save_cells, "Also write the simulated cells here, for a later --cells")
      ->type_name("FILE");
  cmd->add_flag("--quiet", args->quiet, "No progress lines");
  cmd->callback([args] { RunLayoutOptimize(*args); });
}

}  // namespace uwb::apps
