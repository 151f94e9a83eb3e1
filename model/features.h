#pragma once
// The classifier's inputs (paper, Section III-B): RxRssi, FpRssi, RSSD = RxRssi - FpRssi, the STD of an
// anchor's ranges over a causal window, and optionally the range itself. Computed from the raw columns
// of a core::MeasurementLog, as a real module reports them.
#include <string>
#include <vector>

#include "core/measurement.h"
#include "model/metrics.h"

namespace uwb::model {

// Feature names accepted by `--features`, in their canonical order:
//   rx    rx_rssi_dbm, dBm
//   fp    fp_rssi_dbm, dBm
//   rssd  rx_rssi_dbm - fp_rssi_dbm, dB
//   std   range_std_m (column, or recomputed over std_window_s from t_s, anchor_id, range_m), metres
//   range range_m, metres
const std::vector<std::string>& AllFeatureNames();

// Which features, in which order, and how to compute them.
struct FeatureSpec {
  std::vector<std::string> names = {"rx", "fp", "rssd", "std"};
  // Causal STD window, seconds (the paper's 0.5 s).
  double std_window_s = 0.5;
  // Recompute std from t_s/anchor_id/range_m even when the log has a range_std_m column.
  bool recompute_std = false;

  // True when names is non-empty, has only known names and no duplicates, and std_window_s > 0.
  bool IsValid(std::string* why) const;
};

// Parses "rx,fp,rssd,std" (also "all" = rx,fp,rssd,std). Throws core::InputError naming `where`
// (e.g. "--features") for an unknown or repeated name.
std::vector<std::string> ParseFeatureList(const std::string& text, const std::string& where);
// The same for names already split (e.g. by the CLI): {"all"} expands to rx,fp,rssd,std. Throws
// core::InputError naming `where` for an unknown, repeated or empty name.
std::vector<std::string> ResolveFeatureNames(const std::vector<std::string>& names, const std::string& where);
// "rx,fp,rssd,std".
std::string JoinNames(const std::vector<std::string>& names);

// Features of n samples, sample-major: value of feature j for sample i is data[i * cols + j].
struct FeatureMatrix {
  int rows = 0;
  int cols = 0;
  std::vector<float> data;
  float at(int i, int j) const { return data[static_cast<size_t>(i) * cols + j]; }
};

// Throws core::InputError "<source>: feature '<f>' needs column '<c>'..." for the first feature the log
// cannot provide. Does no work on the rows.
void CheckFeaturesAvailable(const core::MeasurementLog& log, const FeatureSpec& spec);

// Computes the features of every measurement, in log order. Calls CheckFeaturesAvailable first.
// std comes from range_std_m, or is recomputed for the whole log when the column is missing, when
// spec.recompute_std is set, or when some range_std_m fields are empty and t_s/anchor_id are present.
// Throws core::InputError naming the source, data row (1-based) and feature when a value is NaN or inf
// (e.g. an empty range_std_m field), or when recomputing std fails (t_s going backwards).
FeatureMatrix ComputeFeatures(const core::MeasurementLog& log, const FeatureSpec& spec);

// Labels 1 = LOS, 0 = NLOS from log.truth[i].los. Throws core::InputError naming the source when the log
// has no label column or a row's label is unknown.
std::vector<float> ExtractLabels(const core::MeasurementLog& log);

// Ranging error range_m - true_range_m per measurement, metres. Throws core::InputError when the log has
// no true_range_m / gt_range_m column, or when that column is empty in every row. Rows whose true range
// is empty give NaN.
std::vector<double> RangingErrors(const core::MeasurementLog& log);

// The names among `candidates` whose features the log can provide (CheckFeaturesAvailable), in order.
std::vector<std::string> AvailableFeatures(const core::MeasurementLog& log, const std::vector<std::string>& candidates,
                                           double std_window_s = 0.5);

// The name of the ranging error's column in FeatureErrorSpearman: "error".
inline constexpr const char* kRangingErrorName = "error";

// The paper's Fig. 3: Spearman's rho between every pair of spec's features and the ranging error
// (range_m - true_range_m), as one matrix whose names are spec.names then "error". `uwbsim features`
// prints its last row, `uwbsim plot` draws it whole, so the two never disagree. Throws core::InputError
// as RangingErrors and ComputeFeatures do.
SpearmanMatrix FeatureErrorSpearman(const core::MeasurementLog& log, const FeatureSpec& spec);

}  // namespace uwb::model
