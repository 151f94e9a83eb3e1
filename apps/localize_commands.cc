// `uwbsim localize` and `uwbsim evaluate`: flags into pipeline::LocalizeJobOptions (whose localization
// and solver structs hold every default), then pipeline/localize.h.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/data_flags.h"
#include "core/error.h"
#include "core/measurement_csv.h"
#include "core/text.h"
#include "pipeline/localize.h"
#include "pipeline/preflight.h"

namespace uwb::apps {
namespace {

const std::vector<std::pair<std::string, localization::RobustLoss>> kLosses = {
    {"huber", localization::RobustLoss::kHuber}, {"cauchy", localization::RobustLoss::kCauchy}};

struct LocalizeArgs {
  pipeline::LocalizeJobOptions job;
  std::string start;
  bool quiet = false;
};

// "x,y" (z unknown: NaN) or "x,y,z", metres. Whether the dimensions fit is LocalizeOptions::IsValid's call.
Eigen::Vector3d ParseStart(const std::string& text) {
  const std::vector<std::string> items = core::SplitList(text);
  double v[3] = {0.0, 0.0, core::kNaN};
  bool ok = items.size() == 2 || items.size() == 3;
  for (size_t i = 0; ok && i < items.size(); ++i) {
    ok = core::ParseFiniteDouble(items[i], &v[i]) && v[i] >= core::kCoordinateRange.lo && v[i] <= core::kCoordinateRange.hi;
  }
  if (!ok) {
    core::ThrowInputError("--start", std::string("expected x,y or x,y,z in metres, each in ") + core::kCoordinateRange.text +
                                         ", got '" + text + "'");
  }
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

void RunLocalize(LocalizeArgs& args) {
  pipeline::LocalizeJobOptions& job = args.job;
  if (!args.start.empty()) job.localize.p_WT_start = ParseStart(args.start);
  pipeline::CheckOutputFile(job.out, "--out");
  pipeline::CheckOutputFile(job.summary_json, "--summary");
  pipeline::CheckOutputsDistinct(pipeline::Uses({{{job.data, "--data"}, {job.model, "--model"},
                                                  {job.source.anchors_path, "--anchors"}},
                                                 pipeline::Sidecars(job.data, "--data")}),
                                 {{job.out, "--out"}, {job.summary_json, "--summary"}});
  const pipeline::LocalizeReport r = pipeline::LocalizeAndEvaluate(job, StderrMessages(args.quiet));
  if (args.quiet) return;
  char text[256];
  std::string line = "localize: " + job.data + ": ";
  if (r.ticks) {
    std::snprintf(text, sizeof text, "%ld ranges, %d epochs (one per tick at %g Hz, heard or not), %d-D", r.ranges,
                  r.epochs, r.ticks->rate_hz, job.localize.solver.dims);
  } else {
    std::snprintf(text, sizeof text, "%ld ranges, %d epochs (window %g s), %d-D", r.ranges, r.epochs,
                  job.localize.epoch_window_s, job.localize.solver.dims);
  }
  line += text;
  if (job.localize.solver.dims == 2) {
    std::snprintf(text, sizeof text, ", tag z %.3f m%s", r.tag_z_m,
                  r.tag_z_source == pipeline::TagZSource::kRunMetadata ? " (from the run metadata)" : "");
    line += text;
  }
  if (r.p_los_from_column) line += ", P(LOS) from its p_los column";
  line += "; wrote " + job.out;
  std::fprintf(stderr, "%s\n", EscapeNonPrintable(line).c_str());  // names are a user's: escaped as in errors
  std::fputs(localization::FormatSummaryTable(r.summaries).c_str(), stdout);
}

void RunEvaluate(const pipeline::EvaluateJobOptions& options) {
  pipeline::CheckOutputFile(options.cdf_out, "--cdf-out");
  pipeline::CheckOutputFile(options.summary_json, "--summary");
  pipeline::CheckOutputsDistinct({{options.results, "--results"}},
                                 {{options.cdf_out, "--cdf-out"}, {options.summary_json, "--summary"}});
  std::fputs(localization::FormatSummaryTable(pipeline::EvaluateResults(options).summaries).c_str(), stdout);
}

}  // namespace

const std::vector<std::pair<std::string, core::Method>>& MethodNames() {
  static const std::vector<std::pair<std::string, core::Method>> names = {{"nwls", core::Method::kNwls},
                                                                          {"wls-paper", core::Method::kWlsPaper},
                                                                          {"wls", core::Method::kWls},
                                                                          {"robust", core::Method::kRobust},
                                                                          {"oracle", core::Method::kOracle}};
  return names;
}

void AddLocalizeCommand(CLI::App& app) {
  auto args = std::make_shared<LocalizeArgs>();
  pipeline::LocalizeJobOptions& job = args->job;
  localization::SolverOptions& solver = job.localize.solver;
  CLI::App* cmd = app.add_subcommand("localize", "Locate the tag per epoch (NWLS, WLS, robust, oracle) and print the error table");
  cmd->footer("Estimate the tag position per epoch by trust-region least squares (Ceres) and print the paper's error\n"
      "table (mean, median, SD, RMSE, p90, p95, improvement of the mean vs NWLS) when the log has ground truth.\n"
      "P(LOS) for wls-paper and wls comes from --model, or else from the log's p_los column (`uwbsim classify`).\n"
      "2-D needs the tag height: --tag-z, or the run metadata <data>.meta.json that `generate` writes.\n"
      "See localization/README.md.");
  cmd->add_option("--data", job.data, "Measurement log (measurement CSV: uwbsim's, Hanyang's; LinkTrack .bin; ROS 2 bag .mcap)")->required();
  cmd->add_option("--model", job.model, "Classifier model file giving P(LOS) for wls-paper and wls (wins over a p_los column)");
  cmd->add_option("--methods", job.methods,
                  "Comma-separated: nwls, wls-paper (the paper's sum (b*d - |x - X|)^2), wls (sum b (d - |x - X|)^2),\n"
                  "robust (Huber/Cauchy, no model), oracle (true labels). Default: nwls,robust, plus wls-paper,wls\n"
                  "with P(LOS)")
      ->delimiter(',')
      ->transform(EnumNames(MethodNames()));
  cmd->add_option("--dims", solver.dims, "2: (x, y) with the tag height known; 3: (x, y, z)")
      ->check(IntegerIn(2, 3))->capture_default_str();
  cmd->add_option("--start", args->start,
                  "Known start position x,y (2-D) or x,y,z, metres; default: linearized multilateration of the\n"
                  "first solvable epoch");
  cmd->add_option("--epoch-window", job.localize.epoch_window_s,
                  "0: rows with identical t_s form an epoch; S > 0: an epoch takes the rows within S seconds of\n"
                  "its first row, at most one per anchor (for logs that are not tick-synchronised)")
      ->check(NumberIn(0.0, 3600.0))
      ->capture_default_str();
  cmd->add_option("--tag-z", job.localize.tag_z_m,
                  "2-D: known tag height in metres (default: tag_z_m of the run metadata <data>.meta.json; a log\n"
                  "without one needs this flag)")
      ->check(NumberIn(-1000.0, 1000.0));  // NaN is the options' "not given": refused here
  cmd->add_option("--weight-floor", solver.weight_floor, "wls/oracle: lower bound on each weight")
      ->check(NumberIn(0.0, 1.0, Lower::kOpen))
      ->capture_default_str();
  cmd->add_option("--robust-loss", solver.robust_loss, "robust: huber or cauchy")
      ->transform(EnumNames(kLosses))
      ->default_str(NameOf(kLosses, solver.robust_loss));
  cmd->add_option("--robust-scale", solver.robust_scale_m, "robust: loss scale in metres")
      ->check(NumberIn(0.0, 1000.0, Lower::kOpen))
      ->capture_default_str();
  cmd->add_option("--max-cond", solver.max_condition_number,
                  "Condition number of the range Jacobian above which a fix is 'degenerate'")
      ->check(FiniteNumber())  // SolverOptions::IsValid: > 1
      ->capture_default_str();
  cmd->add_option("--max-iterations", solver.max_iterations, "Trust-region iterations per epoch before 'not_converged'")
      ->check(IntegerIn(1, 100000))
      ->capture_default_str();
  cmd->add_option("--out", job.out, "Results CSV: t_s,method,x,y,z,status,n_anchors,error_m")->required();
  cmd->add_option("--summary", job.summary_json, "Also write the table's statistics as JSON");
  cmd->add_flag("--cond-column", job.condition_column,
                "Append a condition_number column (of the range Jacobian at each fix) to the results CSV");
  cmd->add_flag("--quiet", args->quiet, "Print nothing on success");
  AddInvalidRowFlags(cmd, &job.invalid_rows);
  AddBagReadFlags(cmd, &job.source);
  cmd->callback([args] { RunLocalize(*args); });
}

void AddEvaluateCommand(CLI::App& app) {
  auto options = std::make_shared<pipeline::EvaluateJobOptions>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate", "Recompute the error table from a `uwbsim localize` results CSV, and write per-method error CDFs.");
  cmd->add_option("--results", options->results, "Results CSV written by `uwbsim localize --out`")->required();
  cmd->add_option("--cdf-out", options->cdf_out, "Error CDF per method as CSV: method,error_m,cdf");
  cmd->add_option("--summary", options->summary_json, "Also write the statistics as JSON");
  cmd->callback([options] { RunEvaluate(*options); });
}

}  // namespace uwb::apps
