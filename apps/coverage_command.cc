// `uwbsim coverage`: flags into pipeline::CoverageOptions, then pipeline/coverage.h.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "core/error.h"
#include "core/text.h"
#include "pipeline/coverage.h"
#include "pipeline/preflight.h"

namespace uwb::apps {
namespace {

struct CoverageArgs {
  pipeline::CoverageOptions options;
  std::string anchors;
  // Numbers as text, parsed here so that a bad one is named by its flag.
  std::string grid, height, dwell, rate, draws, seed, people, jobs;
  bool quiet = false;
};

void RunCoverage(CoverageArgs& args) {
  pipeline::CoverageOptions& o = args.options;
  o.layouts = core::SplitList(args.anchors);
  SetNumberFlag(args.grid, "--grid", &o.grid_m);
  SetNumberFlag(args.height, "--height", &o.height_m);
  SetNumberFlag(args.dwell, "--dwell", &o.dwell_s);
  SetNumberFlag(args.rate, "--rate", &o.rate_hz);
  SetIntegerFlag(args.draws, "--draws", &o.draws);
  SetSeedFlag(args.seed, "--seed", &o.seed);
  SetIntegerFlag(args.people, "--people", &o.people);
  SetIntegerFlag(args.jobs, "--jobs", &o.jobs);
  std::string why;
  if (!o.IsValid(&why)) {
    static const std::vector<std::pair<std::string, std::string>> kFlags = {
        {"anchors", "--anchors"}, {"model", "--model"}, {"grid", "--grid"}, {"height", "--height"},
        {"dwell", "--dwell"}, {"rate", "--rate"}, {"draws", "--draws"}, {"people", "--people"},
        {"jobs", "--jobs"}, {"method", "--method"}, {"out", "--out"}, {"scene", "--scene"}};
    core::ThrowInputError("coverage", FieldAsFlag(why, kFlags));
  }
  pipeline::CheckOutputDir(o.out, "--out");
  std::vector<std::string> files = {"coverage.csv", "zones.csv", "summary.json"};
  for (const char* stem : {"coverage_p_fix", "coverage_error", "coverage_heard", "coverage_los", "coverage_hdop"}) {
    for (const char* ext : {".png", ".csv", ".gp"}) files.push_back(std::string(stem) + ext);
  }
  std::vector<pipeline::PathUse> inputs = {{o.scene, "--scene"}, {o.model, "--model"}};
  for (const std::string& layout : o.layouts) inputs.push_back({layout, "--anchors"});
  pipeline::CheckOutputsDistinct(inputs, pipeline::FolderOutputs(o.out, "--out", files));
  const auto t0 = std::chrono::steady_clock::now();
  const pipeline::CoverageReport r = pipeline::RunCoverage(o, StderrMessages(args.quiet));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s", r.table.c_str());
  std::printf("wrote %s, %s, %s and %zu map(s) in %s: %d x %d grid, %d cells sampled (%.1f s)\n",
              EscapeNonPrintable(r.csv).c_str(), EscapeNonPrintable(r.zones_csv).c_str(),
              EscapeNonPrintable(r.summary_json).c_str(), r.pngs.size(), EscapeNonPrintable(o.out).c_str(), r.nx, r.ny,
              r.cells_sampled, s);
}

}  // namespace

void AddCoverageCommand(CLI::App& app) {
  auto args = std::make_shared<CoverageArgs>();
  pipeline::CoverageOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand("coverage", "Map where a layout of anchors gives a fix, with no trajectory: "
                                                 "anchors heard and in LOS, HDOP, P(fix) and WLS error per floor cell");
  cmd->footer(
      "Samples the floor on a --grid; at every cell where the robot can stand, it stands still for --dwell seconds\n"
      "(tag at --height), --draws times with other noise and facing another way, simulated with the scene's\n"
      "channel. Each cell's rows are classified with --model and localized (--method, default wls). Per cell:\n"
      "anchors heard and in LOS per tick, the shares of ticks with >= 3 of each, HDOP of the anchors heard in at\n"
      "least half the ticks, P(fix) (share of ticks solved) and the mean and p95 error of the fixes. Writes\n"
      "--out/coverage.csv, zones.csv (the scene's zones: pooled per zone), summary.json and one heatmap PNG per\n"
      "metric with every layout of --anchors side by side on one colour scale. People are left out by default\n"
      "(--people N keeps N of the scene's walkers). The same options give the same bytes.\n"
      "Examples:\n"
      "  uwbsim coverage --scene office --anchors default --model m.uwbmodel --out results/coverage\n"
      "  uwbsim coverage --scene corridor --anchors 5,9 --model m.uwbmodel --grid 0.25\n"
      "  uwbsim coverage --scene office --anchors default,scenes/layouts/office_ceiling_6.yaml --model m.uwbmodel");
  cmd->add_option("--scene", o.scene, SceneFlagHelp())->required();
  cmd->add_option("--anchors", args->anchors,
                  "Layout(s), comma-separated: layouts of the scene or anchors files (scenes/README.md), drawn side by side")
      ->required();
  cmd->add_option("--model", o.model, "Classifier model file (P(LOS) for wls and wls-paper)");
  cmd->add_option("--method", o.method, "Localization method: nwls, wls-paper, wls or robust (default: wls)")
      ->transform(EnumNames(MethodNames()));
  cmd->add_option("--grid", args->grid, "Cell size, metres, [0.05, 10] (default: 0.5)")->type_name("M");
  cmd->add_option("--height", args->height, "Tag height, metres, [0.05, 10] (default: the robot's tag, 0.80)")->type_name("M");
  cmd->add_option("--dwell", args->dwell, "Seconds the tag stands still per cell and draw, [0.5, 60] (default: 1)")->type_name("S");
  cmd->add_option("--rate", args->rate, "Tick rate, Hz, [1, 1000] (default: 50)")->type_name("HZ");
  cmd->add_option("--draws", args->draws, "Noise draws per cell, each facing another way, [1, 100] (default: 3)")->type_name("N");
  cmd->add_option("--seed", args->seed, "Seed, a decimal integer in [0, 2^64-1] (default: 1)")->type_name("SEED");
  cmd->add_option("--people", args->people, "Walking people of the scene kept (default 0; -1 = all)")->type_name("N");
  cmd->add_option("--jobs", args->jobs, "Threads, [0, 64] (default 0: one per core); the outputs do not depend on it")
      ->type_name("N");
  cmd->add_option("--out", o.out, "Output folder (created)")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No progress lines");
  cmd->callback([args] { RunCoverage(*args); });
}

}  // namespace uwb::apps
