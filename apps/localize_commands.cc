// `uwbsim localize` and `uwbsim evaluate`: position fixes per epoch (NWLS, the paper's WLS, WLS, robust,
// oracle) and the paper's error table. The classifier (model/) and the localizer (localization/) meet only
// here: P(LOS) goes from one to the other as a plain vector.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/data_input.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "localization/error_statistics.h"
#include "localization/localizer.h"
#include "localization/results_csv.h"
#include "model/classifier.h"

namespace uwb::apps {
namespace {

struct LocalizeArgs {
  std::string data;
  std::string model;
  std::string methods;
  int dims = 2;
  std::string start;
  double epoch_window_s = 0.0;
  double tag_z_m = core::kNaN;
  double weight_floor = 0.05;
  std::string robust_loss = "huber";
  double robust_scale_m = 0.3;
  double max_condition_number = 1e4;
  int max_iterations = 200;
  std::string out;
  std::string summary;
  bool condition_column = false;
  bool quiet = false;
};

struct EvaluateArgs {
  std::string results;
  std::string cdf_out;
  std::string summary;
};

// "x,y" or "x,y,z" (metres) into *p; throws InputError otherwise.
Eigen::Vector3d ParseStart(const std::string& text, int dims) {
  std::vector<double> values;
  size_t begin = 0;
  while (true) {
    const size_t end = text.find(',', begin);
    const std::string token = text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    char* stop = nullptr;
    const double v = std::strtod(token.c_str(), &stop);
    if (token.empty() || stop != token.c_str() + token.size() || !std::isfinite(v)) {
      core::ThrowInputError("--start", "expected x,y or x,y,z in metres, got '" + text + "'");
    }
    values.push_back(v);
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  if (values.size() != 2 && values.size() != 3) {
    core::ThrowInputError("--start", "expected x,y or x,y,z in metres, got '" + text + "'");
  }
  if (dims == 3 && values.size() != 3) core::ThrowInputError("--start", "--dims 3 needs x,y,z, got '" + text + "'");
  return Eigen::Vector3d(values[0], values[1], values.size() == 3 ? values[2] : 0.0);
}

nlohmann::json NumberOrNull(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

nlohmann::json SummaryJson(const std::vector<localization::MethodSummary>& summaries) {
  nlohmann::json methods = nlohmann::json::array();
  for (const localization::MethodSummary& s : summaries) {
    nlohmann::json statuses;
    for (int k = 0; k < 4; ++k) {
      statuses[localization::SolveStatusName(static_cast<localization::SolveStatus>(k))] = s.status_counts[k];
    }
    methods.push_back({{"method", localization::MethodName(s.method)},
                       {"epochs", s.n_epochs},
                       {"status_counts", statuses},
                       {"errors", s.error.n},
                       {"mean_m", NumberOrNull(s.error.mean_m)},
                       {"median_m", NumberOrNull(s.error.median_m)},
                       {"sd_m", NumberOrNull(s.error.sd_m)},
                       {"rmse_m", NumberOrNull(s.error.rmse_m)},
                       {"p90_m", NumberOrNull(s.error.p90_m)},
                       {"p95_m", NumberOrNull(s.error.p95_m)},
                       {"improvement_vs_nwls_pct", NumberOrNull(s.improvement_pct)},
                       {"condition_number_median", NumberOrNull(s.condition_median)},
                       {"condition_number_p95", NumberOrNull(s.condition_p95)}});
  }
  return methods;
}

void RunLocalize(const LocalizeArgs& args) {
  // Everything that can be refused is refused before the log is read or a model is run.
  const std::vector<localization::Method> methods = localization::ParseMethodList(
      args.methods.empty() ? (args.model.empty() ? "nwls,robust" : "nwls,wls-paper,wls,robust") : args.methods);
  if (args.model.empty()) {
    for (localization::Method m : methods) {
      if (localization::MethodNeedsModel(m)) {
        core::ThrowInputError("--methods " + std::string(localization::MethodName(m)),
                              "needs P(LOS) from a classifier: pass --model MODEL (nwls, robust and oracle run without one)");
      }
    }
  }
  localization::LocalizeOptions options;
  options.solver.dims = args.dims;
  options.solver.weight_floor = args.weight_floor;
  options.solver.robust_scale_m = args.robust_scale_m;
  options.solver.max_condition_number = args.max_condition_number;
  options.solver.max_iterations = args.max_iterations;
  if (args.robust_loss == "huber") {
    options.solver.robust_loss = localization::RobustLoss::kHuber;
  } else if (args.robust_loss == "cauchy") {
    options.solver.robust_loss = localization::RobustLoss::kCauchy;
  } else {
    core::ThrowInputError("--robust-loss", "expected huber or cauchy, got '" + args.robust_loss + "'");
  }
  options.epoch_window_s = args.epoch_window_s;
  options.tag_z_m = args.tag_z_m;
  if (!args.start.empty()) {
    options.has_start = true;
    options.p_WT_start = ParseStart(args.start, args.dims);
  }
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("localize", why);

  const core::MeasurementLog log = LoadMeasurementLog(args.data);
  std::vector<double> p_los;
  const bool any_model_method = std::any_of(methods.begin(), methods.end(), localization::MethodNeedsModel);
  if (!args.model.empty()) {
    const model::Classifier classifier = model::Classifier::Load(args.model);
    classifier.CheckCompatible(log);
    if (any_model_method) p_los = classifier.PredictLos(log);
  }
  const localization::LocalizeRun run = localization::Localize(log, methods, p_los, options);
  if (args.epoch_window_s == 0.0 && run.n_epochs == static_cast<int>(log.measurements.size()) && run.n_epochs > 1) {
    std::fprintf(stderr,
                 "localize: warning: every range has its own t_s, so every epoch has one anchor; this log is not "
                 "tick-synchronised: pass --epoch-window S (e.g. 0.05 for 10 Hz ranging)\n");
  }

  int degenerate = 0;
  for (const localization::EpochResult& r : run.results) degenerate += r.status == localization::SolveStatus::kDegenerate;
  if (args.dims == 3 && 2 * degenerate > static_cast<int>(run.results.size())) {
    std::fprintf(stderr,
                 "localize: warning: most epochs are degenerate in 3-D; anchors in one plane cannot fix z (its mirror "
                 "image fits as well): use --dims 2 with the tag height known (--tag-z)\n");
  }
  localization::WriteResultsCsv(args.out, run.results, args.condition_column);
  const std::vector<localization::MethodSummary> summaries = localization::Summarize(run.results);
  if (!args.summary.empty()) {
    nlohmann::json j = {{"data", args.data},
                        {"model", args.model},
                        {"dims", args.dims},
                        {"epoch_window_s", args.epoch_window_s},
                        {"tag_z_m", args.dims == 2 ? NumberOrNull(run.tag_z_m) : nlohmann::json()},
                        {"epochs", run.n_epochs},
                        {"methods", SummaryJson(summaries)}};
    core::WriteFileAtomically(args.summary, j.dump(2) + "\n");
  }
  if (!args.quiet) {
    std::fprintf(stderr, "localize: %s: %zu ranges, %d epochs (window %g s), %d-D", args.data.c_str(),
                 log.measurements.size(), run.n_epochs, args.epoch_window_s, args.dims);
    if (args.dims == 2) std::fprintf(stderr, ", tag z %.3f m", run.tag_z_m);
    std::fprintf(stderr, "; wrote %s\n", args.out.c_str());
    std::fputs(localization::FormatSummaryTable(summaries).c_str(), stdout);
  }
}

void RunEvaluate(const EvaluateArgs& args) {
  const std::vector<localization::EpochResult> results = localization::ReadResultsCsv(args.results);
  const std::vector<localization::MethodSummary> summaries = localization::Summarize(results);
  if (!args.cdf_out.empty()) core::WriteFileAtomically(args.cdf_out, localization::FormatErrorCdfCsv(results));
  if (!args.summary.empty()) {
    nlohmann::json j = {{"results", args.results}, {"methods", SummaryJson(summaries)}};
    core::WriteFileAtomically(args.summary, j.dump(2) + "\n");
  }
  std::fputs(localization::FormatSummaryTable(summaries).c_str(), stdout);
}

}  // namespace

void AddLocalizeCommand(CLI::App& app) {
  auto args = std::make_shared<LocalizeArgs>();
  CLI::App* cmd = app.add_subcommand("localize", "Locate the tag per epoch (NWLS, WLS, robust, oracle) and print the error table");
  cmd->footer("Estimate the tag position per epoch by trust-region least squares (Ceres) and print the paper's error\n"
      "table (mean, median, SD, RMSE, p90, p95, improvement of the mean vs NWLS). See localization/README.md.");
  cmd->add_option("--data", args->data, "Measurement log (measurement CSV: uwbsim's, Hanyang's; LinkTrack)")->required();
  cmd->add_option("--model", args->model, "Classifier model file giving P(LOS) for wls-paper and wls");
  cmd->add_option("--methods", args->methods,
                  "Comma-separated: nwls, wls-paper (the paper's sum (b*d - |x - X|)^2), wls (sum b (d - |x - X|)^2),\n"
                  "robust (Huber/Cauchy, no model), oracle (true labels). Default: nwls,robust, plus wls-paper,wls\n"
                  "with --model");
  cmd->add_option("--dims", args->dims, "2: (x, y) with the tag height known; 3: (x, y, z)")
      ->check(CLI::IsMember({2, 3}))->capture_default_str();
  cmd->add_option("--start", args->start,
                  "Known start position x,y (2-D) or x,y,z, metres; default: linearized multilateration of the\n"
                  "first solvable epoch");
  cmd->add_option("--epoch-window", args->epoch_window_s,
                  "0: rows with identical t_s form an epoch; S > 0: an epoch takes the rows within S seconds of\n"
                  "its first row, at most one per anchor (for logs that are not tick-synchronised)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--tag-z", args->tag_z_m,
                  "2-D: known tag height in metres (default: median ground-truth tag z of the log, else 0)");
  cmd->add_option("--weight-floor", args->weight_floor, "wls/oracle: lower bound on each weight, in (0, 1]")
      ->capture_default_str();
  cmd->add_option("--robust-loss", args->robust_loss, "robust: huber or cauchy")->capture_default_str();
  cmd->add_option("--robust-scale", args->robust_scale_m, "robust: loss scale in metres")->capture_default_str();
  cmd->add_option("--max-cond", args->max_condition_number,
                  "Condition number of the range Jacobian above which a fix is 'degenerate'")->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations, "Trust-region iterations per epoch before 'not_converged'")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--out", args->out, "Results CSV: t_s,method,x,y,z,status,n_anchors,error_m")->required();
  cmd->add_option("--summary", args->summary, "Also write the table's statistics as JSON");
  cmd->add_flag("--cond-column", args->condition_column,
                "Append a condition_number column (of the range Jacobian at each fix) to the results CSV");
  cmd->add_flag("--quiet", args->quiet, "Print nothing on success");
  cmd->callback([args] { RunLocalize(*args); });
}

void AddEvaluateCommand(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate", "Recompute the error table from a `uwbsim localize` results CSV, and write per-method error CDFs.");
  cmd->add_option("--results", args->results, "Results CSV written by `uwbsim localize --out`")->required();
  cmd->add_option("--cdf-out", args->cdf_out, "Error CDF per method as CSV: method,error_m,cdf");
  cmd->add_option("--summary", args->summary, "Also write the statistics as JSON");
  cmd->callback([args] { RunEvaluate(*args); });
}

}  // namespace uwb::apps
