#pragma once
// The classifier's whole jobs: the Fig. 3 feature table, training (and the Table I sweep), and
// classifying a log (adding p_los).
#include <string>
#include <vector>

#include "core/csv.h"
#include "core/measurement.h"
#include "io/ros2_bag.h"

#include "model/classifier.h"
#include "model/features.h"
#include "model/metrics.h"
#include "model/sweep.h"
#include "model/trainer.h"
#include "pipeline/messages.h"

namespace uwb::pipeline {

// ---- features -----------------------------------------------------------------------------------

struct FeaturesOptions {
  std::string data;                   // measurement log with true ranges
  std::vector<std::string> features;  // empty: every feature the file can provide
  double std_window_s = 0.5;
  std::string out;                    // optional CSV feature,spearman_rho,n
  core::InvalidRowOptions invalid_rows;
};

struct FeaturesReport {
  std::string source;
  model::SpearmanMatrix matrix;         // the features then "error"
  std::vector<std::string> unavailable;  // features the file cannot provide (when none were asked for)
  std::string table;                     // the human table, as `uwbsim features` prints it
};

// Throws core::InputError for a log without true ranges or a feature it cannot provide. The summary of
// rows options.invalid_rows dropped goes to messages.warning.
FeaturesReport Features(const FeaturesOptions& options, const Messages& messages = {});

// ---- train --------------------------------------------------------------------------------------

struct TrainJobOptions {
  std::vector<std::string> data;  // labelled logs (LOS and NLOS may be separate files)
  model::FeatureSpec features;
  model::TrainOptions train;
  long max_rows = 0;              // use a seeded random subset of at most this many rows (0 = all)
  // Optional, one per data file (no dataset folders): 1 = every row of that recording is LOS, 0 = every row
  // NLOS (the paper labels its separate LOS / NLOS recordings as a whole), -1 = the rows' own labels.
  std::vector<int> file_labels;
  std::string out;                // model file
  core::InvalidRowOptions invalid_rows;  // per CSV file (the share limit applies to each)

  bool IsValid(std::string* why) const;
};

struct TrainReport {
  std::string data_summary;  // "data: N rows (L LOS, M NLOS) from F file(s), features ..."
  std::string plan;          // "train: <options>, T training / V validation rows, P parameters"
  std::string result;        // "wrote MODEL: ... validation accuracy ..."
  model::TrainResult train;
  model::Classifier model;   // the model written (its file's bytes: model.Serialize())
};

// Loads the logs, trains and writes the model file atomically. One note per epoch.
TrainReport Train(const TrainJobOptions& options, const model::ProgressFn& on_epoch, const Messages& messages = {});

struct SweepJobOptions {
  std::vector<std::string> data;
  model::FeatureSpec features;
  model::SweepOptions sweep;
  long max_rows = 0;
  std::vector<int> file_labels;  // as TrainJobOptions::file_labels
  std::string out;  // optional CSV
  core::InvalidRowOptions invalid_rows;
};

struct SweepReport {
  model::SweepResult result;
  std::string table;  // the Table I text
};

SweepReport Sweep(const SweepJobOptions& options, const model::ProgressFn& on_epoch, const Messages& messages = {});

// Trains on logs already in memory (the Python module's tables) as Train trains on files with the same rows:
// the same model bytes, for the training data fingerprint covers the rows and never the path. Writes the
// model file only when options.out is set; options.data must be empty (file_labels, one per log, apply).
TrainReport TrainOnLogs(std::vector<core::MeasurementLog> logs, const TrainJobOptions& options,
                        const model::ProgressFn& on_epoch, const Messages& messages = {});

// ---- classify -----------------------------------------------------------------------------------

struct ClassifyOptions {
  std::string model;
  std::string data;
  std::string out;  // the input rows plus p_los (a dropped invalid row is left out)
  core::InvalidRowOptions invalid_rows;
  io::BagReadOptions source;         // a ROS 2 bag's topic and anchors (io/ros2_bag.h); --anchors also a stream's
  // Also write each row's features, the model's input (raw units, in the model's order), as columns
  // feature_<name> after p_los, each the shortest text of its float32 value (exact: another runtime fed
  // them gets the network's input bit for bit).
  bool with_features = false;
};

struct ClassifyReport {
  long rows = 0;
  double seconds = 0.0;
  std::string model_description;  // "3x100 MLP on rx,fp,rssd,std"
  bool labelled = false;          // the log has a true label on every row
  model::BinaryMetrics metrics;   // when labelled
  std::string source;
  model::RangeCheck range;        // the rows outside the model's training ranges
};

// Classifies every row and writes `out`: a CSV input keeps every one of its columns (known to uwbsim or
// not) with p_los appended; a LinkTrack input is written in the measurement CSV schema plus p_los.
ClassifyReport Classify(const ClassifyOptions& options, const Messages& messages = {});

// The column `classify --with-features` writes for feature `name`: "feature_<name>".
std::string FeatureColumnName(const std::string& name);

// ---- export -------------------------------------------------------------------------------------

// The formats a model can be exported to.
enum class ExportFormat { kOnnx };

struct ExportOptions {
  std::string model;  // model file from `train`
  ExportFormat format = ExportFormat::kOnnx;
  std::string out;    // written atomically
};

struct ExportReport {
  std::string model_description;  // "3x100 MLP on rx,fp,rssd,std"
  long bytes = 0;                 // size of the file written
};

// Writes options.model in options.format (ONNX: model/onnx_export.h, producer uwbsim Version()). Throws
// core::InputError when the model file cannot be read, is truncated or fails its checksum, or `out` cannot be
// written; nothing is left under `out` then.
ExportReport Export(const ExportOptions& options);
// The bytes Export writes for `classifier`.
std::string ExportBytes(const model::Classifier& classifier, ExportFormat format);

// Warns (messages.warning) when more than model::kOutOfRangeWarnShare of `range`'s rows lie outside the
// model's training ranges, naming the features: "<what>: 34.0 % of the rows of <data> are outside the
// ranges <model> was trained on: fp 30.1 % (trained on -97..-79), ...; its P(LOS) there is extrapolated".
void WarnOutsideTrainingRanges(const std::string& what, const model::Classifier& classifier,
                               const std::string& model_path, const model::RangeCheck& range, const std::string& data,
                               const Messages& messages);

// The classification metrics block as `classify` prints it.
std::string FormatMetrics(const model::BinaryMetrics& m, const std::string& title);

// Loads one log (io::LoadMeasurementLog: never empty); the LinkTrack frame count goes to messages as a note,
// the summary of the rows `invalid_rows` dropped (InvalidRowTally::Summary) as a warning. *dropped
// (optional) receives those rows.
core::MeasurementLog LoadLog(const std::string& path, const Messages& messages,
                             const core::InvalidRowOptions& invalid_rows = {}, core::InvalidRowTally* dropped = nullptr,
                             const io::BagReadOptions& source = {});

// Warns (messages.warning) with tally.Summary when it dropped any row of `records`.
void WarnInvalidRows(const core::InvalidRowTally& tally, long records, const std::string& path,
                     const Messages& messages);

}  // namespace uwb::pipeline
