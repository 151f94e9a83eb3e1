#pragma once
// Training the MLP: He initialization, Adam, binary cross-entropy, shuffled mini-batches, a validation
// split and optional early stopping. Data-parallel over a small thread pool (internal/thread_pool.h): every batch
// is cut into fixed slices (one per thread) claimed dynamically, each slice's gradient has its own buffer
// and the buffers are summed in slice order, so the model depends only on (seed, threads), never on
// scheduling or on how many workers run the slices.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <unordered_map>
#include <string>
#include <vector>

#include "core/measurement.h"
#include "core/range_std.h"
#include "core/sha256.h"
#include "model/classifier.h"
#include "model/features.h"
#include "model/mlp.h"

namespace uwb::model {

// The limits of TrainOptions (README.md "Limits"): far above the paper's 10x300 network, 300 epochs and
// batches of 64, and low enough that a typo cannot ask for terabytes.
inline constexpr int kMaxHiddenLayers = 32;
inline constexpr int kMaxHiddenWidth = 4096;
inline constexpr int kMaxEpochs = 100000;
inline constexpr int kMaxBatch = 1000000;

// How the training loss weighs the two classes.
enum class ClassBalance {
  kNone,     // every row weighs 1: the model learns the training data's LOS/NLOS share as its prior
  kClasses,  // LOS and NLOS rows each weigh n / (2 n_class) on the training split: both classes count alike,
             // so the prior a model learns is 1/2 and not the share a scene's anchor layout happens to give
};
// "none" | "classes".
const char* ClassBalanceName(ClassBalance b);
// Inverse of ClassBalanceName. Throws core::InputError "<where>: expected none or classes, got '<name>'".
ClassBalance ParseClassBalance(const std::string& name, const std::string& where);

struct TrainOptions {
  std::vector<int> hidden = {100, 100, 100};  // paper's best: 10 layers of 300
  int epochs = 20;                             // paper's best: 300
  int batch = 64;                              // samples per Adam step
  double lr = 1e-3;                            // Adam step size
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  uint64_t seed = 1;             // He init, split and shuffling
  double val_fraction = 0.2;     // share of rows held out for validation (0 = none)
  int early_stop_patience = 0;   // stop after this many epochs without a better val loss (0 = off)
  int threads = 2;               // gradient slices per batch (one per thread); part of the determinism key
  // Threads that run those slices (0 = `threads`). Not part of the determinism key: any count gives the
  // same bytes, so a caller training two models at once can give each one worker (pipeline experiment --jobs).
  int workers = 0;
  ClassBalance balance = ClassBalance::kNone;  // class weights of the loss (training and validation)

  // hidden: at most kMaxHiddenLayers layers of 1..kMaxHiddenWidth; epochs 1..kMaxEpochs; batch 1..kMaxBatch; ...
  bool IsValid(std::string* why) const;
  // "hidden=3x100 epochs=20 batch=64 lr=0.001 seed=1 val=0.2 patience=0 threads=2", stored in models;
  // " balance=classes" follows when balance is not kNone (so unbalanced models keep their bytes).
  std::string Describe() const;
};

// Per-epoch figures, reported to the progress callback.
struct EpochStats {
  int epoch = 0;               // 1-based
  int epochs = 0;              // planned
  double train_loss = 0.0;     // mean BCE over the epoch's batches
  double val_loss = -1.0;      // mean BCE on the validation rows, -1 without validation
  double val_accuracy = -1.0;  // threshold 0.5, -1 without validation
  double seconds = 0.0;        // wall time of the epoch's training steps (validation excluded)
  double cpu_seconds = 0.0;    // CPU time of the whole process (all threads) over the same steps
  double samples_per_s = 0.0;  // training samples / seconds
};
using ProgressFn = std::function<void(const EpochStats&)>;

// Weights and biases of an MLP with `inputs` features, these hidden widths and one output unit (counted,
// not allocated).
long ParameterCount(int inputs, const std::vector<int>& hidden);

// About the bytes TrainMlp allocates for `inputs` features, options.hidden, `train_rows` training and
// `val_rows` validation rows (batches of min(batch, train_rows)): parameters, per-slice gradients, Adam's
// moments, the best epoch's copy, each worker's batch and activations, and the validation pass. The feature
// matrix itself is not counted (the caller holds it already). Preconditions: options.IsValid.
double TrainingMemoryBytes(int inputs, const TrainOptions& options, long train_rows, long val_rows);

// Features and labels of one or more logs, concatenated in order.
struct LabelledData {
  FeatureMatrix x;                  // raw (unstandardized)
  std::vector<float> y;             // 1 LOS, 0 NLOS
  std::vector<std::string> sources;  // log sources, in order (for messages)
  // Per log, in order: what the model file records as its training data, from the content alone
  // (TrainingDataFingerprint), so the same data gives the same model bytes whatever its path.
  std::vector<std::string> fingerprints;
};

// "rows=N columns=t_s,anchor_id,range_m,rx_rssi_dbm,fp_rssi_dbm,range_std_m,los sha256=<64 hex>": the
// training columns a log has, its row count, and SHA-256 of the column list followed by every row's seven
// values t_s, anchor_id, range_m, rx_rssi_dbm, fp_rssi_dbm, range_std_m, los (float64 little-endian, every
// NaN as one pattern; absent columns hold their defaults; the label as training saw it). A CSV and the same
// table in memory give the same text. (Models written before SHA-256 have "fnv1a64=<16 hex>" there;
// readers keep the text as it is.)
class TrainingDataFingerprint {
 public:
  explicit TrainingDataFingerprint(const core::MeasurementColumns& columns);
  ~TrainingDataFingerprint();
  TrainingDataFingerprint(TrainingDataFingerprint&&) noexcept;
  TrainingDataFingerprint& operator=(TrainingDataFingerprint&&) noexcept;
  void Add(const core::Measurement& m, const core::GroundTruth& truth);
  std::string Text() const;

 private:
  std::string columns_;
  long rows_ = 0;
  std::unique_ptr<core::Sha256> hash_;
};

// Computes features (per log, so std windows never span two files) and labels. Throws core::InputError
// naming the file for missing columns, NaN/inf features, unlabelled rows, or when the data has no rows
// of one class (naming the missing class).
LabelledData BuildLabelledData(const std::vector<core::MeasurementLog>& logs, const FeatureSpec& spec);

// Throws core::InputError naming `source` when a log with these columns cannot give spec's features or
// has no label column: the checks BuildLabelledData makes before reading any row.
void CheckLabelledColumns(const std::string& source, const core::MeasurementColumns& columns, const FeatureSpec& spec);

// BuildLabelledData one row at a time, so that a caller streaming files (pipeline::Train reading
// millions of CSV rows) never holds a MeasurementLog: only the feature matrix and the labels grow. The
// result is identical to BuildLabelledData on the same rows. Use: per log BeginLog, Add per row, EndLog
// (and the replay EndLog may ask for); then Finish once. Memory beyond the result: the per-anchor STD
// windows when std is recomputed.
class LabelledDataBuilder {
 public:
  explicit LabelledDataBuilder(FeatureSpec spec);
  // Reserves room for about `rows` rows (an estimate; more may be added).
  void Reserve(long rows);
  // Keeps only rows `keep` (indices over every row of every log, in the order the result lists them,
  // distinct), giving what SelectRows(<all rows>, keep) gives without storing the other rows; every row
  // is still checked. Call before the first BeginLog; Finish checks that every kept row was added.
  void KeepOnly(const std::vector<int>& keep);
  // Starts a log. Throws as CheckLabelledColumns.
  void BeginLog(const std::string& source, const core::MeasurementColumns& columns);
  // Adds one row. Throws core::InputError naming the source and data row (1-based within the log) for a
  // NaN/inf feature, an unknown label, or a recomputed std whose t_s goes backwards.
  void Add(const core::Measurement& m, const core::GroundTruth& truth);
  // Ends the log. Returns false when its range_std_m column has empty fields and t_s/anchor_id are there,
  // so std must be recomputed for the whole log, as ComputeFeatures does: the caller then passes the log's
  // rows again, in the same order, to ReplayStd and calls EndLog once more (which returns true). Throws
  // core::InputError naming the source and row for a std that is NaN or not finite.
  bool EndLog();
  // One row of the replay EndLog asked for. Throws as core::FillRangeStd (t_s going backwards, ...).
  void ReplayStd(const core::Measurement& m);
  // The data; throws core::InputError (naming every source) when it has no rows of one class.
  LabelledData Finish();

 private:
  enum class StdMode { kNone, kColumn, kColumnUnlessGaps, kRecompute, kReplay };
  // core::FillRangeStd's step for row `row` of the log: its checks, then the windowed STD.
  double RecomputeStd(long row, const core::Measurement& m);
  [[noreturn]] void FailFeature(long row, int feature, double v) const;

  FeatureSpec spec_;
  std::optional<TrainingDataFingerprint> fingerprint_;  // of the current log
  std::vector<int> kinds_;  // FeatureKind per column
  int std_col_ = -1;
  LabelledData data_;
  // The current log.
  std::string source_;
  StdMode std_mode_ = StdMode::kNone;
  long row_ = 0;         // rows added in this log
  long first_row_ = 0;   // its first row in data_
  bool gaps_ = false;    // kColumnUnlessGaps: a NaN range_std_m was seen
  long replay_row_ = 0;  // kReplay: rows replayed
  long huge_row_ = -1;   // kColumnUnlessGaps: first row with |std| > 1e30 (an error unless recomputed)
  double huge_value_ = 0.0;
  // KeepOnly: (row over all logs, slot in the result), by row; the cursor of the next one to fill.
  bool keep_mode_ = false;
  std::vector<std::pair<long, int>> keep_;
  size_t keep_cursor_ = 0;
  size_t log_keep_cursor_ = 0;  // keep_cursor_ at BeginLog, for the replay
  long rows_seen_ = 0;          // every row added, kept or not
  long los_seen_ = 0;
  long log_first_seen_ = 0;     // rows_seen_ at BeginLog
  std::unique_ptr<core::RangeStdTracker> tracker_;
  std::unordered_map<int, double> last_t_;
  // std_dt (motion-compensated STD), computed as each row arrives.
  int dt_col_ = -1;
  std::unique_ptr<core::RangeStdTracker> dt_tracker_;
  std::unordered_map<int, double> dt_last_t_;
};

// Shuffles 0..n-1 with `seed` and puts round(n * val_fraction) rows in `val`, the rest in `train`.
struct RowSplit {
  std::vector<int> train;
  std::vector<int> val;
};
RowSplit SplitRows(int n, double val_fraction, uint64_t seed);

// The rows model::SubsampleRows(data, max_rows, seed) keeps from n rows, in its order (all of 0..n-1 when
// n <= max_rows or max_rows <= 0). A test holds the two together.
std::vector<int> SubsampleIndices(int n, long max_rows, uint64_t seed);

struct TrainResult {
  std::vector<EpochStats> history;
  int kept_epoch = 0;            // epoch whose weights were kept (last, or best val loss when early stopping)
  double val_accuracy = -1.0;    // at kept_epoch
  double train_seconds = 0.0;    // sum of EpochStats::seconds
};

// Trains an MLP on standardized rows `train` of x (sample-major, x.cols inputs), validating on `val`.
// Throws core::InputError when options are invalid, `train` is empty, or the loss becomes NaN (too high
// learning rate). Precondition: x is finite and y in {0, 1}.
Mlp TrainMlp(const FeatureMatrix& x, const std::vector<float>& y, const std::vector<int>& train,
             const std::vector<int>& val, const TrainOptions& options, const ProgressFn& progress,
             TrainResult* result);

// The whole pipeline: standardization fitted on `train` rows, then TrainMlp, packaged as a Classifier
// with provenance. `train`/`val` index data.x rows.
Classifier TrainClassifier(const LabelledData& data, const std::vector<int>& train, const std::vector<int>& val,
                           const FeatureSpec& spec, const TrainOptions& options, const ProgressFn& progress,
                           TrainResult* result);
// The same, standardizing data.x in place (no copy of the feature matrix): for a caller that is done with
// the raw features. Gives the same model bytes.
Classifier TrainClassifier(LabelledData&& data, const std::vector<int>& train, const std::vector<int>& val,
                           const FeatureSpec& spec, const TrainOptions& options, const ProgressFn& progress,
                           TrainResult* result);

}  // namespace uwb::model
