// `uwbsim layout-check`: flags into pipeline::LayoutCheckOptions, then pipeline/layout_check.h. Exit 0 when
// every limit holds, 1 when one fails (CommandExit), 2 on bad input.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "core/error.h"
#include "core/text.h"
#include "pipeline/layout_check.h"
#include "pipeline/preflight.h"

namespace uwb::apps {
namespace {

struct LayoutCheckArgs {
  pipeline::LayoutCheckOptions options;
  // Numbers as text, parsed here so that a bad one is named by its flag.
  std::string seeds, first_seed, duration, rate, max_mean, max_p95, min_coverage, min_availability, max_regression;
  std::string shard;
  std::vector<std::string> zone_limits;
  bool quiet = false;
};

void RunLayoutCheck(LayoutCheckArgs& args) {
  pipeline::LayoutCheckOptions& o = args.options;
  if (!args.shard.empty()) o.shard = pipeline::ParseShard(args.shard);
  SetIntegerFlag(args.seeds, "--seeds", &o.seeds, 1, 100000);
  SetSeedFlag(args.first_seed, "--first-seed", &o.first_seed);
  SetNumberFlag(args.duration, "--duration", &o.duration_s, 0.0, kMaxDurationS);
  SetNumberFlag(args.rate, "--rate", &o.rate_hz, 0.0, kMaxRateHz, Lower::kOpen);
  SetNumberFlag(args.max_mean, "--max-mean-m", &o.limits.max_mean_m);
  SetNumberFlag(args.max_p95, "--max-p95-m", &o.limits.max_p95_m);
  SetNumberFlag(args.min_coverage, "--min-coverage", &o.limits.min_coverage);
  SetNumberFlag(args.min_availability, "--min-availability", &o.limits.min_availability);
  SetNumberFlag(args.max_regression, "--max-regression-pct", &o.limits.max_regression_pct);
  for (const std::string& z : args.zone_limits) o.zone_limits.push_back(pipeline::ParseZoneLimits(z, "--zone-limit"));
  std::string why;
  if (!o.IsValid(&why)) {
    // The options' fields by their flags.
    static const std::vector<std::pair<std::string, std::string>> kFlags = {
        {"anchors", "--anchors"}, {"methods", "--method"}, {"model", "--model"}, {"seeds", "--seeds"},
        {"max_mean_m", "--max-mean-m"}, {"max_p95_m", "--max-p95-m"}, {"min_coverage", "--min-coverage"},
        {"min_availability", "--min-availability"}, {"max_regression_pct", "--max-regression-pct"},
        {"zone_limits", "--zone-limit"}};
    for (const auto& [field, flag] : kFlags) {
      if (why.rfind(field + ":", 0) == 0) why = flag + why.substr(field.size());
    }
    core::ThrowInputError("layout-check", why);
  }
  pipeline::CheckOutputDir(o.out, "--out");
  pipeline::CheckOutputFile(o.junit, "--junit");
  pipeline::CheckOutputFile(o.json, "--json");
  pipeline::CheckOutputsDistinct(
      {{o.scene, "--scene"}, {o.anchors_file, "--anchors-file"}, {o.model, "--model"}, {o.baseline, "--baseline"}},
      pipeline::Uses({pipeline::FolderOutputs(o.out, "--out", {"summary.json", "junit.xml", "runs/", "results/", "jobs/"}),
                      {{o.junit, "--junit"}, {o.json, "--json"}}}));
  const auto t0 = std::chrono::steady_clock::now();
  pipeline::LayoutCheckReport r;
  RunResumable(o.out, "seeds", [&] { r = pipeline::RunLayoutCheck(o, StderrMessages(args.quiet)); });
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.partial.empty()) {
    std::printf(
        "wrote %s: shard %s, %d seed(s) run, %d kept, of %d planned (%.1f s); merge the shards with "
        "`uwbsim merge`\n",
        EscapeNonPrintable(r.partial).c_str(), o.shard.ToString().c_str(), r.jobs_run, r.jobs_kept, r.jobs_planned, s);
    return;
  }
  std::printf("%s", r.table.c_str());
  std::printf("wrote %s and %s: %d seed(s), %d run, %d kept (%.1f s)\n", EscapeNonPrintable(r.summary_json).c_str(),
              EscapeNonPrintable(r.junit_xml).c_str(), r.jobs_planned, r.jobs_run, r.jobs_kept, s);
  std::fflush(stdout);
  if (!r.pass) throw CommandExit{1};
}

}  // namespace

void AddLayoutCheckCommand(CLI::App& app) {
  auto args = std::make_shared<LayoutCheckArgs>();
  pipeline::LayoutCheckOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand("layout-check", "Regression-test an anchor layout: N seeded runs, error and "
                                                     "coverage limits, a baseline, JUnit XML; exit 1 on a failed limit");
  cmd->footer(
      "Generates --seeds runs of the trajectory with the layout (--anchors: one of the scene's; --anchors-file: a\n"
      "planned one, in the scene's YAML form, e.g. scenes/layouts/office_ceiling_6.yaml), localizes each with the\n"
      "model, evaluates it against the truth, and checks the pooled statistics: the mean and p95 2-D error over\n"
      "the solved epochs of every seed, coverage (share of ticks with >= 3 anchors heard) and availability (share\n"
      "of ticks solved). --baseline compares the mean and p95 with an earlier run's --json: regression is their\n"
      "increase in percent. Prints a table (limit, value, threshold, margin, pass/FAIL) and writes --out/summary.json\n"
      "(pipeline/README.md) and --out/junit.xml, with the runs and per-epoch results. Exit 0 when every limit\n"
      "holds, 1 when any fails, 2 on bad input (a layout file with an anchor inside a wall or outside the building\n"
      "is refused, naming the anchor). The same options give the same summary.json bytes. One job per seed:\n"
      "--shard K/N writes a partial folder and `uwbsim merge` finishes it; --resume keeps the seeds that are done.\n"
      "Examples:\n"
      "  uwbsim layout-check --scene office --anchors-file scenes/layouts/office_ceiling_6.yaml --model m.uwbmodel \\\n"
      "      --max-mean-m 0.5 --max-p95-m 1.2 --min-coverage 0.98 --junit layout.xml\n"
      "  uwbsim layout-check --scene office --anchors default --model m.uwbmodel --json baseline.json\n"
      "  uwbsim layout-check --scene office --anchors-file plan.yaml --model m.uwbmodel \\\n"
      "      --baseline baseline.json --max-regression-pct 10\n"
      "  parallel uwbsim layout-check --scene office --anchors default --model m.uwbmodel --seeds 6 --out part{} \\\n"
      "      --shard {}/3 ::: 1 2 3 && uwbsim merge part1 part2 part3 --out results/layout-check");
  cmd->add_option("--scene", o.scene, SceneFlagHelp())->required();
  cmd->add_option("--anchors", o.layout, "A layout of the scene (e.g. default; the corridor's 5, 8, 9)");
  cmd->add_option("--anchors-file", o.anchors_file,
                  "A planned layout: YAML with anchor_layouts: {name: [{id, position}, ...]} (scenes/README.md)");
  cmd->add_option("--trajectory", o.trajectory, "Trajectory of the scene (default: the scene's default_trajectory)");
  cmd->add_option("--model", o.model, "Classifier model file (P(LOS) for wls and wls-paper)");
  cmd->add_option("--method,--methods", o.methods,
                  "Method(s) checked, comma-separated: nwls, wls-paper, wls, robust, oracle (default: wls); every\n"
                  "error and availability limit applies to each")
      ->delimiter(',')
      ->transform(EnumNames(MethodNames()));
  cmd->add_option("--seeds", args->seeds, "Number of seeded runs, [1, 100000] (default: " + std::to_string(o.seeds) + ")")
      ->type_name("N");
  cmd->add_option("--first-seed", args->first_seed, "Seed of the first run, a decimal integer in [0, 2^64-1]; the others follow (default: 1)")
      ->type_name("SEED");
  cmd->add_option("--duration", args->duration, "Seconds per run, [0, 86400] (default: one lap of the trajectory)")
      ->type_name("S");
  cmd->add_option("--rate", args->rate, "Tick rate, Hz, (0, 10000] (default: 50)")->type_name("HZ");
  cmd->add_option("--max-mean-m", args->max_mean, "Limit: mean 2-D error, metres")->type_name("M");
  cmd->add_option("--max-p95-m", args->max_p95, "Limit: 95th percentile of the 2-D error, metres")->type_name("M");
  cmd->add_option("--min-coverage", args->min_coverage, "Limit: share of ticks with >= 3 anchors heard, 0..1")
      ->type_name("F");
  cmd->add_option("--min-availability", args->min_availability, "Limit: share of ticks solved with status ok, 0..1")
      ->type_name("F");
  cmd->add_option("--zone-limit", args->zone_limits,
                  "Limits while the robot is in a zone of the scene (repeatable): ZONE:key=value,... with keys\n"
                  "max_mean_m, max_p95_m, min_availability, e.g. south_aisle:min_availability=0.9,max_p95_m=1.5")
      ->type_name("ZONE:LIMITS");
  cmd->add_option("--baseline", o.baseline, "An earlier layout-check's --json (or summary.json) to compare with");
  cmd->add_option("--max-regression-pct", args->max_regression,
                  "Limit: increase of the mean and of the p95 over the baseline's, percent")->type_name("P");
  cmd->add_option("--junit", o.junit, "Also write the JUnit XML here (one testcase per limit)");
  cmd->add_option("--json", o.json, "Also write the summary JSON here (usable as --baseline)");
  cmd->add_option("--out", o.out, "Output folder (created)")->capture_default_str();
  cmd->add_option("--shard", args->shard, "Run only shard K of N (K/N) of the seeds, writing a partial folder");
  cmd->add_flag("--resume", o.resume, "Keep the seeds a killed run completed in --out and run the rest");
  cmd->add_flag("--quiet", args->quiet, "No progress lines");
  cmd->callback([args] { RunLayoutCheck(*args); });
}

}  // namespace uwb::apps
