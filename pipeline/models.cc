#include "pipeline/models.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/measurement_csv.h"
#include "core/text.h"
#include "io/measurement_log.h"
#include "io/run_metadata.h"
#include "model/classifier.h"
#include "model/mlp.h"
#include "model/onnx_export.h"
#include "pipeline/dataset.h"
#include "pipeline/preflight.h"

namespace uwb::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// "3x100 MLP on rx,fp,rssd,std".
std::string ModelDescription(const model::Classifier& clf) {
  return model::FormatHidden(clf.mlp().hidden()) + " MLP on " + model::JoinNames(clf.feature_names());
}

std::string Fixed(double v, int decimals) {
  std::string s;
  core::AppendFixed(&s, v, decimals);
  return s;
}

// About how many data rows a CSV has, from its size and its first 64 KiB (for reserving the matrix).
long EstimateCsvRows(const std::string& path) {
  if (!core::IsRegularFile(path)) return 0;  // the reader refuses it
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return 0;
  std::vector<char> head(1 << 16);
  const size_t n = std::fread(head.data(), 1, head.size(), f);
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  std::fclose(f);
  const long lines = std::count(head.begin(), head.begin() + static_cast<long>(n), '\n');
  if (lines < 2 || size <= 0) return lines;
  // +2 %: a little room for longer lines later in the file (the vectors grow if it is not enough).
  return static_cast<long>(static_cast<double>(size) / (static_cast<double>(n) / static_cast<double>(lines)) * 1.02);
}

// The rows of a measurement CSV a read with `invalid_rows` keeps (without skipping, every record: the
// read itself refuses a bad one).
long CountValidRows(const std::string& path, core::MeasurementCsvScope scope, const core::InvalidRowOptions& invalid_rows) {
  if (!invalid_rows.skip) return core::CsvReader(path).CountRemainingRecords();
  core::MeasurementCsvCallbacks count;
  count.row = [](const core::Measurement&, const core::GroundTruth&, double) {};
  return core::ReadMeasurementCsvRows(path, count, scope, invalid_rows);
}

// The features and labels of every file, streamed: a measurement CSV goes row by row into the matrix
// (no MeasurementLog is kept), a LinkTrack stream (small) is loaded whole. Every file's columns are
// checked before any row is read, as model::BuildLabelledData does.
//
// Range-compensated features (fp_rel, rx_rel) are relative to the training data's own LOS law: when *spec
// needs one, a first streamed pass over the same files fits it into *spec (and so into the model file).
// With `in_memory`, its logs are the data instead of `given`'s files (TrainOnLogs), and are consumed.
model::LabelledData LoadLabelled(const std::vector<std::string>& given, const std::vector<int>& file_labels,
                                 model::FeatureSpec* spec_in_out, long max_rows, uint64_t seed,
                                 const core::InvalidRowOptions& invalid_rows, const Messages& messages,
                                 std::vector<core::MeasurementLog>* in_memory = nullptr) {
  std::vector<std::string> paths;
  if (in_memory != nullptr) {
    for (const core::MeasurementLog& log : *in_memory) paths.push_back(log.source);
  } else {
    paths = ExpandDatasetPaths(given);
  }
  if (paths.empty()) core::ThrowInputError("data", "expected at least one file");
  const size_t given_count = in_memory != nullptr ? paths.size() : given.size();
  auto is_csv = [&](size_t i) { return in_memory == nullptr && io::IsMeasurementCsv(paths[i]); };
  if (!file_labels.empty() && (file_labels.size() != given_count || paths.size() != given_count)) {
    core::ThrowInputError("file_labels", "expected one label per data file (and no dataset folders), got " +
                                             std::to_string(file_labels.size()) + " for " +
                                             std::to_string(paths.size()) + " file(s)");
  }
  // The truth of row r of file i as training sees it: a recording labelled as a whole overrides the row's
  // own label (the paper's protocol: separate LOS and NLOS recordings).
  auto labelled = [&](size_t i, const core::GroundTruth& g) {
    core::GroundTruth out = g;
    if (!file_labels.empty() && file_labels[i] >= 0) out.los = file_labels[i];
    return out;
  };
  const auto scope = core::MeasurementCsvScope::kFeaturesAndLabels;
  model::FeatureSpec& spec = *spec_in_out;
  // The columns are checked before any row is read; the laws (fitted next, from these rows) count as there.
  model::FeatureSpec column_check = spec;
  column_check.fp_law.fitted = column_check.rx_law.fitted = true;
  // The logs that are not CSVs (streams, bags), read whole, or those given in memory.
  std::vector<core::MeasurementLog> decoded = in_memory != nullptr ? std::move(*in_memory)
                                                                   : std::vector<core::MeasurementLog>(paths.size());
  long estimate = 0;
  for (size_t i = 0; i < paths.size(); ++i) {
    if (in_memory != nullptr) {
      model::CheckLabelledColumns(paths[i], decoded[i].columns, column_check);
      estimate += static_cast<long>(decoded[i].measurements.size());
    } else if (!is_csv(i)) {
      decoded[i] = LoadLog(paths[i], messages, invalid_rows);
      model::CheckLabelledColumns(paths[i], decoded[i].columns, column_check);
      estimate += static_cast<long>(decoded[i].measurements.size());
    } else {
      model::CheckLabelledColumns(paths[i], core::ReadMeasurementCsvColumns(paths[i], scope), column_check);
      estimate += EstimateCsvRows(paths[i]);
    }
  }
  if (spec.NeedsPowerLaws()) {
    model::PowerLawFitter fitter;
    for (size_t i = 0; i < paths.size(); ++i) {
      if (!is_csv(i)) {
        for (size_t r = 0; r < decoded[i].measurements.size(); ++r) {
          fitter.Add(decoded[i].measurements[r], labelled(i, decoded[i].truth[r]));
        }
      } else {
        core::MeasurementCsvCallbacks callbacks;
        callbacks.row = [&](const core::Measurement& m, const core::GroundTruth& g, double) {
          fitter.Add(m, labelled(i, g));
        };
        core::ReadMeasurementCsvRows(paths[i], callbacks, scope, invalid_rows);
      }
    }
    fitter.Fit(core::JoinList(paths), &spec);
  }
  model::LabelledDataBuilder builder(spec);
  if (max_rows > 0) {
    // The rows model::SubsampleRows would keep, chosen before reading: it needs only the row count, so the
    // other rows are checked but never stored (the seeded shuffle of all n row indices is the one cost
    // that grows with n, 4 bytes a row, freed before the rows are read).
    long n = 0;
    for (size_t i = 0; i < paths.size(); ++i) {
      n += !is_csv(i) ? static_cast<long>(decoded[i].measurements.size())
                                         : CountValidRows(paths[i], scope, invalid_rows);
    }
    if (n > max_rows && n <= std::numeric_limits<int>::max()) {
      std::vector<int> keep = model::SubsampleIndices(static_cast<int>(n), max_rows, seed);
      builder.KeepOnly(keep);
    } else {
      max_rows = 0;
    }
  }
  if (max_rows <= 0) builder.Reserve(estimate);
  for (size_t i = 0; i < paths.size(); ++i) {
    if (!is_csv(i)) {
      const core::MeasurementLog& log = decoded[i];
      builder.BeginLog(log.source, log.columns);
      for (size_t r = 0; r < log.measurements.size(); ++r) builder.Add(log.measurements[r], labelled(i, log.truth[r]));
      if (!builder.EndLog()) {
        for (const core::Measurement& m : log.measurements) builder.ReplayStd(m);
        builder.EndLog();
      }
      decoded[i] = core::MeasurementLog();
    } else {
      core::MeasurementCsvCallbacks callbacks;
      callbacks.columns = [&](const core::MeasurementColumns& columns) { builder.BeginLog(paths[i], columns); };
      callbacks.row = [&](const core::Measurement& m, const core::GroundTruth& g, double) {
        builder.Add(m, labelled(i, g));
      };
      core::InvalidRowTally dropped;
      const long rows = core::ReadMeasurementCsvRows(paths[i], callbacks, scope, invalid_rows, &dropped);
      WarnInvalidRows(dropped, rows + dropped.skipped(), paths[i], messages);
      if (!builder.EndLog()) {
        // Empty range_std_m fields: std is recomputed for the whole file, on a second read.
        core::MeasurementCsvCallbacks replay;
        replay.row = [&](const core::Measurement& m, const core::GroundTruth&, double) { builder.ReplayStd(m); };
        core::ReadMeasurementCsvRows(paths[i], replay, scope, invalid_rows);
        builder.EndLog();
      }
    }
  }
  return builder.Finish();
}

std::string DataSummary(const model::LabelledData& data, const model::FeatureSpec& spec) {
  long los = 0;
  for (float v : data.y) los += v > 0.5f;
  char line[512];
  std::snprintf(line, sizeof line, "data: %d rows (%ld LOS, %ld NLOS) from %zu file(s), features %s", data.x.rows, los,
                data.x.rows - los, data.sources.size(), model::JoinNames(spec.names).c_str());
  return line;
}

// Notes the LOS laws behind fp_rel / rx_rel, so a user sees where the ceiling came out (it is only as good
// as the training rows near it: model/README.md). Nothing without range-compensated features.
void NoteLaws(const model::FeatureSpec& spec, const Messages& messages) {
  if (!spec.NeedsPowerLaws()) return;
  messages.Note("LOS laws (fitted on the training LOS rows): fp " + model::DescribePowerLaw(spec.fp_law) + "; rx " +
                model::DescribePowerLaw(spec.rx_law));
}

}  // namespace

void WarnInvalidRows(const core::InvalidRowTally& tally, long records, const std::string& path,
                     const Messages& messages) {
  if (tally.skipped() > 0) messages.Warn(tally.Summary(records, path));
}

core::MeasurementLog LoadLog(const std::string& path, const Messages& messages,
                             const core::InvalidRowOptions& invalid_rows, core::InvalidRowTally* dropped,
                             const io::BagReadOptions& source) {
  std::string note;
  core::InvalidRowTally local;
  core::InvalidRowTally& tally = dropped != nullptr ? *dropped : local;
  core::MeasurementLog log = io::LoadMeasurementLog(path, &note, invalid_rows, &tally, source);
  if (!note.empty()) messages.Note("uwbsim: " + note);
  WarnInvalidRows(tally, static_cast<long>(log.measurements.size()) + tally.skipped(), path, messages);
  return log;
}

// ---- features -----------------------------------------------------------------------------------

FeaturesReport Features(const FeaturesOptions& options, const Messages& messages) {
  std::string why;
  if (!options.invalid_rows.IsValid(&why)) core::ThrowInputError("features options", why);
  const core::MeasurementLog log = LoadLog(options.data, messages, options.invalid_rows);
  model::RangingErrors(log);  // refuses a log without truth before any other work
  model::FeatureSpec spec;
  spec.std_window_s = options.std_window_s;
  FeaturesReport report;
  report.source = log.source;
  if (!options.features.empty()) {
    spec.names = options.features;
    model::CheckFeaturesAvailable(log, spec);
  } else {
    spec.names = model::AvailableFeatures(log, model::AllFeatureNames(), options.std_window_s);
    for (const std::string& f : model::AllFeatureNames()) {
      if (std::find(spec.names.begin(), spec.names.end(), f) == spec.names.end()) report.unavailable.push_back(f);
    }
    if (spec.names.empty()) core::ThrowInputError(options.data, "no classifier feature can be computed from this file");
  }
  report.matrix = model::FeatureErrorSpearman(log, spec);
  const model::SpearmanMatrix& m = report.matrix;
  const size_t error = m.size() - 1;
  char line[512];
  std::snprintf(line, sizeof line, "Spearman correlation with the ranging error (range_m - true_range_m), %s, %ld rows\n",
                log.source.c_str(), m.n_rows);
  report.table = line;
  std::snprintf(line, sizeof line, "  %-6s  %8s  %8s\n", "feature", "rho", "n");
  report.table += line;
  std::string csv = "feature,spearman_rho,n\n";
  for (size_t j = 0; j < error; ++j) {
    const double rho = m.at(j, error);
    std::snprintf(line, sizeof line, "  %-6s  %+8.4f  %8ld\n", m.names[j].c_str(), rho, m.pairs(j, error));
    report.table += line;
    csv += m.names[j] + "," + Fixed(rho, 6) + "," + std::to_string(m.pairs(j, error)) + "\n";
  }
  for (const std::string& f : report.unavailable) {
    std::snprintf(line, sizeof line, "  %-6s  (not available in this file)\n", f.c_str());
    report.table += line;
  }
  if (!options.out.empty()) {
    core::WriteFileAtomically(options.out, csv);
    report.table += "wrote " + options.out + "\n";
  }
  return report;
}

// ---- train --------------------------------------------------------------------------------------

bool TrainJobOptions::IsValid(std::string* why) const {
  if (out.empty()) {
    *why = "out: expected a model file to write";
    return false;
  }
  if (max_rows < 0 || max_rows > 1000000000) {
    *why = "max_rows: expected a number of rows in [0, 10^9] (0 = all rows)";
    return false;
  }
  return features.IsValid(why) && train.IsValid(why) && invalid_rows.IsValid(why);
}

namespace {

// Train, or with `in_memory` TrainOnLogs (then options.out may be empty: no file is written).
TrainReport TrainInto(const TrainJobOptions& options, const model::ProgressFn& on_epoch, const Messages& messages,
                      std::vector<core::MeasurementLog>* in_memory) {
  std::string why;
  TrainJobOptions check = options;
  if (in_memory != nullptr && check.out.empty()) check.out = "-";  // the model is returned, not written
  if (!check.IsValid(&why)) core::ThrowInputError("train options", why);
  model::FeatureSpec spec = options.features;
  model::LabelledData data = LoadLabelled(options.data, options.file_labels, &spec, options.max_rows, options.train.seed,
                                            options.invalid_rows, messages, in_memory);
  const model::RowSplit split = model::SplitRows(data.x.rows, options.train.val_fraction, options.train.seed);
  const model::TrainOptions& train = options.train;
  const long train_rows = static_cast<long>(split.train.size());
  // Checked before the first note, so that a refused run prints only its error.
  CheckMemory(model::TrainingMemoryBytes(data.x.cols, train, train_rows, static_cast<long>(split.val.size())),
              "train: the " + model::FormatHidden(train.hidden) + " network with batches of " +
                  std::to_string(std::min<long>(train.batch, train_rows)));
  TrainReport report;
  report.data_summary = DataSummary(data, spec);
  messages.Note(report.data_summary);
  NoteLaws(spec, messages);
  if (train.batch > train_rows) {
    // TrainMlp allocates for the rows there are: a larger batch is one batch of all of them per epoch.
    messages.Note("train: batch " + std::to_string(train.batch) + " is more than the " + std::to_string(train_rows) +
                  " training rows: each epoch is one batch of all of them");
  }
  char line[1024];
  std::snprintf(line, sizeof line, "train: %s, %zu training / %zu validation rows, %ld parameters",
                train.Describe().c_str(), split.train.size(), split.val.size(),
                model::ParameterCount(data.x.cols, train.hidden));
  report.plan = line;
  messages.Note(report.plan);
  report.model = model::TrainClassifier(std::move(data), split.train, split.val, spec, train, on_epoch, &report.train);
  if (!options.out.empty()) report.model.Save(options.out);
  std::snprintf(line, sizeof line, "%s %s: %s MLP on %s, epoch %d kept, %.1f s training",
                options.out.empty() ? "trained" : "wrote", options.out.empty() ? "a model" : options.out.c_str(),
                model::FormatHidden(options.train.hidden).c_str(), model::JoinNames(options.features.names).c_str(),
                report.train.kept_epoch, report.train.train_seconds);
  report.result = line;
  if (!split.val.empty()) {
    std::snprintf(line, sizeof line, ", validation accuracy %.4f", report.train.val_accuracy);
    report.result += line;
  }
  return report;
}

}  // namespace

TrainReport Train(const TrainJobOptions& options, const model::ProgressFn& on_epoch, const Messages& messages) {
  return TrainInto(options, on_epoch, messages, nullptr);
}

TrainReport TrainOnLogs(std::vector<core::MeasurementLog> logs, const TrainJobOptions& options,
                        const model::ProgressFn& on_epoch, const Messages& messages) {
  if (!options.data.empty()) core::ThrowInputError("data", "expected no files when training on logs in memory");
  if (logs.empty()) core::ThrowInputError("data", "expected at least one table");
  return TrainInto(options, on_epoch, messages, &logs);
}

SweepReport Sweep(const SweepJobOptions& options, const model::ProgressFn& on_epoch, const Messages& messages) {
  std::string why;
  if (!options.features.IsValid(&why) || !options.sweep.IsValid(&why) || !options.invalid_rows.IsValid(&why)) {
    core::ThrowInputError("sweep options", why);
  }
  model::FeatureSpec spec = options.features;
  const model::LabelledData data = LoadLabelled(options.data, options.file_labels, &spec, options.max_rows,
                                                  options.sweep.train.seed, options.invalid_rows, messages);
  messages.Note(DataSummary(data, spec));
  NoteLaws(spec, messages);
  SweepReport report;
  report.result = model::RunSweep(
      data, spec, options.sweep,
      [&](const model::SweepConfig& c, int epochs) {
        messages.Note("sweep: " + std::to_string(c.layers) + " x " + std::to_string(c.neurons) + ", " +
                      std::to_string(epochs) + " epochs");
      },
      on_epoch);
  char line[512];
  std::snprintf(line, sizeof line, "Table I sweep on %d training / %d held-out rows, features %s, epochs x %.3g\n",
                report.result.train_rows, report.result.test_rows, model::JoinNames(options.features.names).c_str(),
                options.sweep.epoch_scale);
  report.table = line;
  std::snprintf(line, sizeof line, "  %13s  %7s  %6s  %8s  %9s  %7s\n", "hidden layers", "neurons", "epochs", "accuracy",
                "precision", "seconds");
  report.table += line;
  for (const model::SweepRow& r : report.result.rows) {
    char precision[32] = "undefined";  // nothing predicted LOS
    if (std::isfinite(r.precision)) std::snprintf(precision, sizeof precision, "%.4f", r.precision);
    std::snprintf(line, sizeof line, "  %13d  %7d  %6d  %8.2f  %9s  %7.2f\n", r.config.layers, r.config.neurons,
                  r.epochs_run, 100.0 * r.accuracy, precision, r.seconds);
    report.table += line;
  }
  if (!options.out.empty()) {
    core::WriteFileAtomically(options.out, model::FormatSweepCsv(report.result));
    report.table += "wrote " + options.out + "\n";
  }
  return report;
}

// ---- classify -----------------------------------------------------------------------------------

void WarnOutsideTrainingRanges(const std::string& what, const model::Classifier& classifier,
                               const std::string& model_path, const model::RangeCheck& range, const std::string& data,
                               const Messages& messages) {
  if (range.OutsideShare() <= model::kOutOfRangeWarnShare) return;
  char share[32];
  std::snprintf(share, sizeof share, "%.1f %%", 100.0 * range.OutsideShare());
  messages.Warn(what + ": " + share + " of the rows of " + data + " are outside the ranges " + model_path +
                " was trained on (its central 99 %): " + range.Describe(classifier.feature_names(), classifier.provenance()) +
                "; P(LOS) there is an extrapolation, so retrain on data like this site's");
}

namespace {

// "0.9123", or "undefined (no LOS rows)" where the metric has no value.
std::string MetricText(const model::BinaryMetrics& m, const std::string& metric, double value) {
  if (std::isfinite(value)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4f", value);
    return buf;
  }
  return "undefined (" + model::Undefined(m, metric) + ")";
}

}  // namespace

std::string FormatMetrics(const model::BinaryMetrics& m, const std::string& title) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "%s (positive class = LOS, threshold 0.5)\n"
                "  accuracy  %.4f\n  precision %s\n  recall    %s\n  F1        %s\n  ROC AUC   %s\n"
                "  confusion matrix      predicted LOS  predicted NLOS\n"
                "    actual LOS  %14ld  %14ld\n"
                "    actual NLOS %14ld  %14ld\n",
                title.c_str(), m.accuracy, MetricText(m, "precision", m.precision).c_str(),
                MetricText(m, "recall", m.recall).c_str(), MetricText(m, "f1", m.f1).c_str(),
                MetricText(m, "roc_auc", m.roc_auc).c_str(), m.tp, m.fn, m.fp, m.tn);
  return buf;
}

ClassifyReport Classify(const ClassifyOptions& options, const Messages& messages) {
  std::string why;
  if (!options.invalid_rows.IsValid(&why)) core::ThrowInputError("classify options", why);
  const model::Classifier clf = model::Classifier::Load(options.model);
  core::InvalidRowTally dropped;
  const core::MeasurementLog log = LoadLog(options.data, messages, options.invalid_rows, &dropped, options.source);
  clf.CheckCompatible(log);
  const auto t0 = Clock::now();
  ClassifyReport report;
  model::FeatureMatrix x;
  const std::vector<double> p = clf.PredictLos(log, &report.range, options.with_features ? &x : nullptr);
  WarnOutsideTrainingRanges("classify", clf, options.model, report.range, options.data, messages);
  report.seconds = SecondsSince(t0);
  report.rows = static_cast<long>(p.size());
  report.source = log.source;
  report.model_description = ModelDescription(clf);
  std::optional<io::RunMetadata> meta = io::ReadRunMetadataFor(options.data);
  std::vector<std::string> added = {"p_los"};
  if (options.with_features) {
    for (const std::string& name : clf.feature_names()) added.push_back(FeatureColumnName(name));
  }
  auto append_fields = [&](size_t i, std::string* out) {
    core::AppendFixed(out, p[i], 6);
    for (int j = 0; j < x.cols; ++j) {
      *out += ',';
      core::AppendShortestFloat(out, x.at(static_cast<int>(i), j));
    }
  };
  if (io::IsMeasurementCsv(options.data)) {
    core::WriteFileAtomically(options.out,
                              core::CsvWithAppendedColumns(options.data, added, p.size(), append_fields, dropped.lines()));
  } else {
    core::MeasurementCsvWriter writer(options.out, added);
    for (size_t i = 0; i < p.size(); ++i) {
      writer.Write(log.measurements[i], log.truth[i], [&](std::string* out) { append_fields(i, out); });
    }
    writer.Commit();
    if (meta) meta->data_format = "csv";
  }
  // The classified rows are the same run: its metadata (tag height, scene, layout) goes with them.
  io::SetRunMetadataFor(options.out, meta);
  bool labelled = log.columns.los && !p.empty();
  std::vector<float> y;
  for (const auto& g : log.truth) {
    labelled = labelled && g.los >= 0;
    y.push_back(static_cast<float>(g.los));
  }
  report.labelled = labelled;
  if (labelled) report.metrics = model::EvaluateBinary(p, y);
  return report;
}

std::string FeatureColumnName(const std::string& name) { return "feature_" + name; }

std::string ExportBytes(const model::Classifier& classifier, ExportFormat format) {
  switch (format) {
    case ExportFormat::kOnnx: {
      model::OnnxExportOptions onnx;
      onnx.producer_version = Version();
      return model::ExportOnnx(classifier, onnx);
    }
  }
  return {};
}

ExportReport Export(const ExportOptions& options) {
  const model::Classifier clf = model::Classifier::Load(options.model);
  ExportReport report;
  report.model_description = ModelDescription(clf);
  const std::string bytes = ExportBytes(clf, options.format);
  core::WriteFileAtomically(options.out, bytes);
  report.bytes = static_cast<long>(bytes.size());
  return report;
}

}  // namespace uwb::pipeline
