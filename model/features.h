#pragma once
// The classifier's inputs (paper, Section III-B): RxRssi, FpRssi, RSSD = RxRssi - FpRssi, the STD of an
// anchor's ranges over a causal window, and optionally the range itself. Computed from the raw columns
// of a core::MeasurementLog, as a real module reports them.
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/measurement.h"
#include "model/metrics.h"

namespace uwb::model {

// The paper's feature names, in their canonical order:
//   rx    rx_rssi_dbm, dBm
//   fp    fp_rssi_dbm, dBm
//   rssd  rx_rssi_dbm - fp_rssi_dbm, dB
//   std   range_std_m (column, or recomputed over std_window_s from t_s, anchor_id, range_m), metres
//   range range_m, metres
// These are the paper's features; `features` and "all" mean these.
const std::vector<std::string>& AllFeatureNames();

// Range-compensated features, an option beside the paper's (a model trained on one site then sees a long
// LOS range as what it is, not as a weak, NLOS-looking one):
//   fp_rel  fp_rssi_dbm - fp_law(range_m): first-path power relative to the LOS path-loss law at the
//           measured range, dB (negative: weaker than a LOS path of that length)
//   rx_rel  rx_rssi_dbm - rx_law(range_m), dB
//   std_dt  the motion-compensated STD: residual STD after a linear trend over the causal window, metres
//           (core::RangeStdTracker::DetrendedStd; the plain std mostly measures the robot's own motion)
// The laws are fitted on the training data's LOS rows (FitPowerLaws) and stored in the model file, so a
// real site uses the model's own law.
const std::vector<std::string>& RangeCompensatedFeatureNames();

// The LOS law of a reported power: the log-distance line l(d) = ref_dbm - slope * 10 log10(max(d, 0.1 m)),
// bent under the module's ceiling: p(d) = ceiling - knee * softplus((ceiling - l(d)) / knee), dBm. A
// DW1000's power estimate compresses strong signals (the ceiling; sim/README.md "Powers", step 4, and
// ../shared/data/README.md: eWINE's LOS powers fall far more slowly than free space), so at short range
// the line alone would call every LOS row weaker than expected. An infinite ceiling is the line alone
// (what model files written before the ceiling hold, and what a fit without curvature gives).
struct PowerLaw {
  double ref_dbm = 0.0;  // the line at 1 m
  double slope = 0.0;    // per decade of distance, in units of 10 dB
  bool fitted = false;
  double ceiling_dbm = std::numeric_limits<double>::infinity();
  double knee_db = 0.0;  // > 0 when the ceiling is finite: how sharply the line bends to it
  double At(double distance_m) const;
  bool Saturates() const { return std::isfinite(ceiling_dbm); }
};

// "-81.09 - 1.106*10log10(d) dBm under a ceiling of -81.82 dBm (knee 3.14 dB)", or the line alone.
std::string DescribePowerLaw(const PowerLaw& law);

// Which features, in which order, and how to compute them.
struct FeatureSpec {
  std::vector<std::string> names = {"rx", "fp", "rssd", "std"};
  // Causal STD window, seconds (the paper's 0.5 s); also the window of std_dt.
  double std_window_s = 0.5;
  // Recompute std from t_s/anchor_id/range_m even when the log has a range_std_m column.
  bool recompute_std = false;
  // The LOS laws behind fp_rel and rx_rel (fitted on training data; read from the model file).
  PowerLaw fp_law;
  PowerLaw rx_law;

  // True when names is non-empty, has only known names and no duplicates, and std_window_s > 0.
  // (Whether a *_rel feature's law is fitted is CheckFeaturesAvailable's question.)
  bool IsValid(std::string* why) const;
  // True when a name needs a fitted law (fp_rel, rx_rel).
  bool NeedsPowerLaws() const;
};

// The index of a feature name in {rx, fp, rssd, std, range, fp_rel, rx_rel, std_dt} (the paper's names,
// then the range-compensated ones), or -1 for an unknown name.
int FeatureKind(const std::string& name);

// Accumulates the LOS rows of the training data, row by row (a streaming reader feeds it), and fits the
// laws of FitPowerLaws. Rows that are not LOS (label 1) or lack a range > 0.1 m and finite powers are
// skipped.
class PowerLawFitter {
 public:
  void Add(const core::Measurement& m, const core::GroundTruth& truth);
  // Sets spec->fp_law and spec->rx_law. Throws core::InputError naming `sources` with fewer than 10 rows.
  void Fit(const std::string& sources, FeatureSpec* spec) const;

  // The rows binned by x = 10 log10(range) in steps of kBinWidth from x = -10 (0.1 m): the fit of the
  // ceiling runs on the bins' means, so the fitter keeps a few kB whatever the rows.
  struct Bin {
    long n = 0;
    double sx = 0, sfp = 0, srx = 0;
  };
  static constexpr double kBinWidth = 0.25;
  static constexpr int kBins = 160;  // to x = 30 (1 km); farther rows fall in the last bin

 private:
  long n_ = 0;
  double sx_ = 0, sxx_ = 0, sfp_ = 0, sxfp_ = 0, srx_ = 0, sxrx_ = 0;  // x = 10 log10(range)
  std::array<Bin, kBins> bins_{};
};

// Fits spec->fp_law and spec->rx_law (PowerLaw: the line, then its ceiling) by least squares on the LOS
// rows (label 1, finite range > 0.1 m and powers) of `logs`. Throws core::InputError naming the sources
// when they have fewer than 10 such rows.
void FitPowerLaws(const std::vector<core::MeasurementLog>& logs, FeatureSpec* spec);

// Parses "rx,fp,rssd,std" (also "all" = rx,fp,rssd,std). Throws core::InputError naming `where`
// (e.g. "features", or a model file's field) for an unknown or repeated name.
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
