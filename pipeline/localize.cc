#include "pipeline/localize.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/estimate_csv.h"
#include "io/run_metadata.h"
#include "localization/evaluation.h"
#include "pipeline/internal/json_numbers.h"
#include "model/classifier.h"
#include "pipeline/models.h"

namespace uwb::pipeline {
namespace {

nlohmann::json NumberOrNull(double value) { return internal::NumberOrNull<nlohmann::json>(value); }

nlohmann::json SummaryJson(const std::vector<localization::MethodSummary>& summaries) {
  nlohmann::json methods = nlohmann::json::array();
  for (const localization::MethodSummary& s : summaries) {
    nlohmann::json statuses;
    for (int k = 0; k < core::kNumSolveStatuses; ++k) {
      statuses[core::SolveStatusName(static_cast<core::SolveStatus>(k))] = s.status_counts[k];
    }
    methods.push_back({{"method", core::MethodName(s.method)},
                       {"epochs", s.n_epochs},
                       {"status_counts", statuses},
                       {"availability", NumberOrNull(s.availability)},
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

std::vector<core::Method> DefaultMethods(bool have_p_los) {
  if (have_p_los) return {core::Method::kNwls, core::Method::kWlsPaper, core::Method::kWls, core::Method::kRobust};
  return {core::Method::kNwls, core::Method::kRobust};
}

}  // namespace

bool LocalizeJobOptions::IsValid(std::string* why) const {
  if (data.empty() || out.empty()) {
    *why = "data, out: expected a measurement log to read and a results file to write";
    return false;
  }
  // The tag height may still come from the run metadata, so it is not checked here.
  localization::LocalizeOptions check = localize;
  if (!methods.empty()) check.methods = methods;
  if (check.solver.dims == 2 && std::isnan(check.tag_z_m)) check.tag_z_m = 0.0;
  return check.IsValid(why) && invalid_rows.IsValid(why);
}

namespace {

// A fix needs every anchor's position. A real bag or stream carries none: the message says where they go.
void RequireAnchorPositions(const core::MeasurementLog& log, const std::string& data) {
  if (log.columns.anchor_position) return;
  std::set<int> missing;
  for (const core::Measurement& m : log.measurements) {
    if (!m.p_WA.allFinite()) missing.insert(m.anchor_id);
  }
  if (missing.empty()) return;
  std::string ids;
  for (int id : missing) ids += (ids.empty() ? "" : " ") + std::to_string(id);
  core::ThrowInputError(data, "no position for anchor" + std::string(missing.size() == 1 ? " " : "s ") + ids +
                                  ": a real bag or LinkTrack stream carries none; give them with --anchors FILE.yaml "
                                  "(the LinkTrack sidecar form: format: uwbsim-linktrack-anchors, anchors: [{id, p_WA}])");
}

}  // namespace

namespace {

// Where a log and its metadata came from, for messages: a file and its sidecar, or a table in memory.
struct LogNames {
  std::string data;           // the file, or the log's source
  std::string metadata_path;  // the sidecar's path; empty for a table's metadata record
};

// LocalizeAndEvaluate once the log and its metadata are at hand; writes nothing. `classifier` gives the
// model (nullptr: none), called once the tag height is settled, where the CLI has always loaded it.
LocalizeReport LocalizeLoaded(const core::MeasurementLog& log, const std::optional<io::RunMetadata>& meta,
                              bool have_model, const std::function<const model::Classifier*()>& load_classifier,
                              const LocalizeJobOptions& options, const LogNames& names, const Messages& messages) {
  const bool column = log.columns.p_los;
  localization::LocalizeOptions localize = options.localize;
  localize.methods = options.methods.empty() ? DefaultMethods(have_model || column) : options.methods;
  const bool needs_p_los = std::any_of(localize.methods.begin(), localize.methods.end(), localization::MethodNeedsModel);
  LocalizeReport report;
  report.source = log.source;
  report.ranges = static_cast<long>(log.measurements.size());
  // Every tick of a simulated run is an epoch, heard or not; a schedule given by the caller wins. A window
  // regroups the rows by time instead, so the schedule does not apply then.
  if (!localize.ticks && meta && meta->tick_count && localize.epoch_window_s == 0.0) {
    localize.ticks = localization::TickSchedule{meta->t0_s, meta->rate_hz, *meta->tick_count};
  }
  report.ticks = localize.ticks;
  if (localize.solver.dims == 2) {
    if (std::isfinite(localize.tag_z_m)) {
      report.tag_z_source = TagZSource::kOption;
    } else if (meta) {
      localize.tag_z_m = meta->tag_z_m;
      report.tag_z_source = TagZSource::kRunMetadata;
    } else {
      const std::string where = names.metadata_path.empty() ? "" : " (" + names.metadata_path + ")";
      core::ThrowInputError("tag_z_m", "2-D localization needs the known tag height: " + names.data +
                                           " has no run metadata" + where + " to take it from");
    }
    report.tag_z_m = localize.tag_z_m;
  }

  localization::RangeWeights weights;
  if (have_model) {
    const model::Classifier* classifier = load_classifier();
    classifier->CheckCompatible(log);
    const std::string& model = classifier->source();
    if (column) messages.Warn("localize: the data's p_los column is ignored: P(LOS) comes from " + model);
    if (needs_p_los) {
      model::RangeCheck range;
      weights.p_los = classifier->PredictLos(log, &range);
      WarnOutsideTrainingRanges("localize", *classifier, model, range, names.data, messages);
    }
  } else if (column && needs_p_los) {
    weights.p_los = log.p_los;
    report.p_los_from_column = true;
  }
  if (std::any_of(localize.methods.begin(), localize.methods.end(), localization::MethodNeedsTruthLabels)) {
    weights.oracle = localization::OracleWeights(log.source, log.truth);
  }

  const localization::LocalizeRun run = localization::Localize(log.source, log.measurements, weights, localize);
  report.epochs = static_cast<int>(run.epochs.size());
  if (!report.ticks) {
    const std::string why = meta && meta->tick_count ? "the epoch window regroups the rows, so the tick schedule in " +
                                                           (names.metadata_path.empty() ? std::string("the run metadata")
                                                                                        : names.metadata_path) +
                                                           " is not used"
                                                     : "no tick schedule in " + names.data;
    messages.Note("localize: " + why + ": availability counts the " + std::to_string(report.epochs) +
                  " epochs present, not ticks with no anchor heard");
  }
  if (localize.epoch_window_s == 0.0 && report.epochs == static_cast<int>(log.measurements.size()) &&
      report.epochs > 1) {
    messages.Warn("localize: warning: every range has its own t_s, so every epoch has one anchor; this log is not "
                  "tick-synchronised: set epoch_window_s (e.g. 0.05 s for 10 Hz ranging)");
  }
  int degenerate = 0;
  for (const core::EpochEstimate& e : run.estimates) degenerate += e.status == core::SolveStatus::kDegenerate;
  if (localize.solver.dims == 3 && 2 * degenerate > static_cast<int>(run.estimates.size())) {
    messages.Warn("localize: warning: most epochs are degenerate in 3-D; anchors in one plane cannot fix z (its "
                  "mirror image fits as well): solve 2-D with the tag height known (tag_z_m)");
  }

  report.evaluated = log.columns.tag_position;
  report.estimates = report.evaluated ? localization::Evaluate(run, log.truth) : run.estimates;
  report.summaries = localization::Summarize(report.estimates);
  report.dims = localize.solver.dims;
  report.epoch_window_s = localize.epoch_window_s;
  return report;
}

}  // namespace

LocalizeReport LocalizeAndEvaluate(const LocalizeJobOptions& options, const Messages& messages) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("localize options", why);
  const core::MeasurementLog log = LoadLog(options.data, messages, options.invalid_rows, nullptr, options.source);
  RequireAnchorPositions(log, options.data);
  const std::optional<io::RunMetadata> meta = io::ReadRunMetadataFor(options.data);
  std::optional<model::Classifier> classifier;
  const auto load = [&]() -> const model::Classifier* { return &classifier.emplace(model::Classifier::Load(options.model)); };
  LocalizeReport report = LocalizeLoaded(log, meta, !options.model.empty(), load, options,
                                         {options.data, io::RunMetadataPath(options.data)}, messages);
  core::WriteEstimatesCsv(options.out, report.estimates, options.condition_column);
  if (!options.summary_json.empty()) {
    nlohmann::json j = {{"data", options.data},
                        {"model", options.model},
                        {"dims", report.dims},
                        {"epoch_window_s", report.epoch_window_s},
                        {"tag_z_m", report.dims == 2 ? NumberOrNull(report.tag_z_m) : nlohmann::json()},
                        {"epochs", report.epochs},
                        {"tick_schedule", report.ticks ? nlohmann::json{{"t0_s", report.ticks->t0_s},
                                                                        {"rate_hz", report.ticks->rate_hz},
                                                                        {"count", report.ticks->count}}
                                                       : nlohmann::json()},
                        {"methods", SummaryJson(report.summaries)}};
    core::WriteFileAtomically(options.summary_json, j.dump(2) + "\n");
  }
  return report;
}

LocalizeReport LocalizeLog(const core::MeasurementLog& log, const std::optional<io::RunMetadata>& meta,
                           const model::Classifier* classifier, const LocalizeJobOptions& options,
                           const Messages& messages) {
  std::string why;
  LocalizeJobOptions check = options;
  check.data = check.out = "-";  // neither is used
  if (!check.IsValid(&why)) core::ThrowInputError("localize options", why);
  RequireAnchorPositions(log, log.source);
  return LocalizeLoaded(log, meta, classifier != nullptr, [classifier] { return classifier; }, options,
                        {log.source, ""}, messages);
}

EvaluateReport EvaluateResults(const EvaluateJobOptions& options) {
  const std::vector<core::EpochEstimate> estimates = core::ReadEstimatesCsv(options.results);
  EvaluateReport report;
  report.summaries = localization::Summarize(estimates);
  if (!options.cdf_out.empty()) core::WriteFileAtomically(options.cdf_out, localization::FormatErrorCdfCsv(estimates));
  if (!options.summary_json.empty()) {
    nlohmann::json j = {{"results", options.results}, {"methods", SummaryJson(report.summaries)}};
    core::WriteFileAtomically(options.summary_json, j.dump(2) + "\n");
  }
  return report;
}

}  // namespace uwb::pipeline
