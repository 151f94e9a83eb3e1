#pragma once
// The NLOS classifier as the rest of uwbsim sees it: load a model file, check a log can feed it, and
// get P(LOS) for every measurement. No Eigen type appears here (model/'s kernels, optionally built
// with -march=native, are kept private; see model/README.md).
#include <string>
#include <utility>
#include <vector>

#include "core/measurement.h"
#include "model/features.h"
#include "model/mlp.h"
#include "model/standardizer.h"

namespace uwb::model {

// Where a model came from; stored in the model file and printed by `uwbsim classify`.
struct ModelProvenance {
  std::vector<std::string> training_data;  // per training log, in order: TrainingDataFingerprint text
  long training_rows = 0;                  // rows used for fitting (validation rows excluded)
  std::string train_options;               // "epochs=300 batch=64 lr=0.001 seed=1 threads=2 ..."
  double val_accuracy = -1.0;              // accuracy on the validation split at the kept epoch, -1 if none
  // The central 99 % of each training feature (the 0.5 % and 99.5 % quantiles of the fitting rows, raw
  // units, in feature order): the domain the model was fitted on. Empty for a model file without them.
  std::vector<float> feature_lo, feature_hi;
};

// How much of some data lies outside a model's training ranges (ModelProvenance::feature_lo/hi).
struct RangeCheck {
  long rows = 0;
  long rows_outside = 0;                   // rows with any feature outside its range
  std::vector<long> outside_per_feature;   // by feature, in the model's order (empty: no ranges known)
  double OutsideShare() const { return rows > 0 ? static_cast<double>(rows_outside) / rows : 0.0; }
  // "fp 31.0 % (trained on -97.1..-79.4), rx 12.5 % (...)" for the features with rows outside.
  std::string Describe(const std::vector<std::string>& names, const ModelProvenance& provenance) const;
};

// The share above which `classify` and `localize` warn that the model extrapolates (issue 12: 10 %).
inline constexpr double kOutOfRangeWarnShare = 0.10;

// A trained MLP with the feature list it expects and the input standardization fitted on its training
// data. Copyable; all methods are const and thread-safe after construction.
class Classifier {
 public:
  Classifier() = default;
  Classifier(FeatureSpec features, Standardizer standardizer, Mlp mlp, ModelProvenance provenance);

  // Reads a model file (format in model/README.md). Throws core::InputError naming the file and the
  // field when it cannot be opened, is truncated, fails its checksum, has another version, or is
  // inconsistent (e.g. input width differs from the number of features), or has a weight that is not
  // finite or above kMaxAbsWeight in magnitude.
  static Classifier Load(const std::string& path);
  // Writes the model file atomically (temporary file + rename). Throws core::InputError on I/O failure.
  void Save(const std::string& path) const;
  // The file's bytes, as Save writes them. Same model => same bytes.
  std::string Serialize() const;
  // The header fields of the model file (model/README.md), after the magic line and before end_header, in
  // file order: {"version", "1"}, {"architecture", "mlp"}, ..., {"weights_layout", "..."}; "training_data"
  // once per training file. Serialize writes each as "key: value"; the ONNX export copies them.
  std::vector<std::pair<std::string, std::string>> HeaderFields() const;
  // Parses bytes as Load does; `where` names the source in error messages.
  static Classifier Deserialize(const std::string& bytes, const std::string& where);

  // Throws core::InputError naming the missing column BEFORE any work when the log cannot provide a
  // feature the model needs (e.g. the model uses fp and the log has no fp_rssi_dbm column, or it uses
  // std and the log has neither range_std_m nor t_s + anchor_id to recompute it).
  void CheckCompatible(const core::MeasurementLog& log) const;

  // P(LOS) in [0, 1] per measurement, in the order of log.measurements. Features are recomputed as
  // needed (rssd from rx and fp; std over the model's window when the log has no range_std_m).
  // Throws core::InputError as CheckCompatible does, or naming the row when a feature is NaN or inf.
  // With `range_check`, also counts the rows outside the training ranges (from the same features); with
  // `features`, also returns the raw feature rows the network was fed (the model's input, in its order).
  std::vector<double> PredictLos(const core::MeasurementLog& log, RangeCheck* range_check = nullptr,
                                 FeatureMatrix* features = nullptr) const;
  // Counts the raw feature rows of x outside the training ranges.
  RangeCheck CheckRanges(const FeatureMatrix& x) const;

  // P(LOS) for raw (unstandardized) feature rows laid out as FeatureMatrix (sample-major). Throws
  // core::InputError for a NaN or inf value, and when the network's output is not finite (it overflowed):
  // "<model file>: P(LOS) of data row 3 is not finite (the network overflows there), expected a probability
  // in [0, 1]". Precondition: x.cols == feature_names().size().
  std::vector<float> PredictFeatures(const FeatureMatrix& x) const;

  // Feature names in the model's input order, e.g. {"rx", "fp", "rssd", "std"}.
  const std::vector<std::string>& feature_names() const { return features_.names; }
  const FeatureSpec& features() const { return features_; }
  const Standardizer& standardizer() const { return standardizer_; }
  const Mlp& mlp() const { return mlp_; }
  const ModelProvenance& provenance() const { return provenance_; }
  // The file it was loaded from (Deserialize's `where`), or "model" for one built in memory.
  const std::string& source() const { return source_; }

 private:
  FeatureSpec features_;
  Standardizer standardizer_;
  Mlp mlp_;
  ModelProvenance provenance_;
  std::string source_ = "model";
};

// The largest weight magnitude a model file may hold. Trained networks stay within a few tens; a weight
// near float32's limit (3e38) overflows the first layer into inf and the output into NaN.
inline constexpr float kMaxAbsWeight = 1e4f;

}  // namespace uwb::model
