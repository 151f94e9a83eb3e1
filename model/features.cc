#include "model/features.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>

#include "core/error.h"
#include "core/range_std.h"
#include "core/text.h"

namespace uwb::model {

const std::vector<std::string>& AllFeatureNames() {
  static const std::vector<std::string> names = {"rx", "fp", "rssd", "std", "range"};
  return names;
}

const std::vector<std::string>& RangeCompensatedFeatureNames() {
  static const std::vector<std::string> names = {"fp_rel", "rx_rel", "std_dt"};
  return names;
}

namespace {

// log(1 + e^u), without overflow.
double Softplus(double u) { return u > 0.0 ? u + std::log1p(std::exp(-u)) : std::log1p(std::exp(u)); }

double Logistic(double u) { return 1.0 / (1.0 + std::exp(-u)); }

// The bounds of a fitted knee, dB: under 0.05 dB the bend is a kink (and the fit's derivatives vanish),
// over 20 dB it is no ceiling within any module's reported range.
constexpr double kMinKneeDb = 0.05;
constexpr double kMaxKneeDb = 20.0;

// Weighted sum of squares of a law against the bins' mean powers (`power`: the fp or rx sums).
double BinnedSse(const PowerLaw& law, const std::array<PowerLawFitter::Bin, PowerLawFitter::kBins>& bins,
                 double PowerLawFitter::Bin::*power) {
  double sse = 0.0;
  for (const PowerLawFitter::Bin& b : bins) {
    if (b.n == 0) continue;
    const double x = b.sx / b.n;
    const double r = law.At(std::pow(10.0, x / 10.0)) - b.*power / b.n;
    sse += b.n * r * r;
  }
  return sse;
}

// Levenberg-Marquardt on (ref, slope, ceiling, log knee) from the line, over the bins' means weighted by
// their rows (the rows' own least squares up to the spread inside a bin, 0.25 dB of x wide). Returns the
// line itself when the bent law fits no better (no curvature in the data) or the fit leaves its bounds.
PowerLaw FitCeiling(const PowerLaw& line, const std::array<PowerLawFitter::Bin, PowerLawFitter::kBins>& bins,
                    double PowerLawFitter::Bin::*power) {
  // Start with the knee at the shortest range the rows reach: the line's value there is the ceiling.
  int first = 0;
  while (first < PowerLawFitter::kBins && bins[first].n == 0) ++first;
  if (first == PowerLawFitter::kBins) return line;
  Eigen::Vector4d theta(line.ref_dbm, line.slope, line.ref_dbm - line.slope * bins[first].sx / bins[first].n,
                        std::log(2.0));
  auto law_of = [&](const Eigen::Vector4d& t) {
    PowerLaw law = line;
    law.ref_dbm = t[0];
    law.slope = t[1];
    law.ceiling_dbm = t[2];
    law.knee_db = std::exp(t[3]);
    return law;
  };
  double sse = BinnedSse(law_of(theta), bins, power);
  double lambda = 1e-3;
  for (int iteration = 0; iteration < 200 && lambda < 1e12; ++iteration) {
    Eigen::Matrix4d jtj = Eigen::Matrix4d::Zero();
    Eigen::Vector4d jtr = Eigen::Vector4d::Zero();
    const double knee = std::exp(theta[3]);
    for (const PowerLawFitter::Bin& b : bins) {
      if (b.n == 0) continue;
      const double x = b.sx / b.n;
      const double u = (theta[2] - (theta[0] - theta[1] * x)) / knee;
      const double s = Logistic(u);
      const double f = theta[2] - knee * Softplus(u);
      // d f / d(ref, slope, ceiling, log knee).
      const Eigen::Vector4d j(s, -s * x, 1.0 - s, knee * (s * u - Softplus(u)));
      const double r = f - b.*power / b.n;
      jtj += b.n * j * j.transpose();
      jtr += b.n * r * j;
    }
    Eigen::Matrix4d damped = jtj;
    damped.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-12);
    const Eigen::Vector4d step = damped.ldlt().solve(-jtr);
    Eigen::Vector4d next = theta + step;
    next[3] = std::clamp(next[3], std::log(kMinKneeDb), std::log(kMaxKneeDb));
    const double next_sse = BinnedSse(law_of(next), bins, power);
    if (std::isfinite(next_sse) && next_sse < sse) {
      const bool converged = sse - next_sse <= 1e-12 * sse;
      theta = next;
      sse = next_sse;
      lambda = std::max(lambda / 10.0, 1e-12);
      if (converged) break;
    } else {
      lambda *= 10.0;
    }
  }
  const PowerLaw bent = law_of(theta);
  if (!theta.allFinite() || !(sse < BinnedSse(line, bins, power))) return line;
  return bent;
}


}  // namespace

double PowerLaw::At(double distance_m) const {
  const double line = ref_dbm - slope * 10.0 * std::log10(std::max(distance_m, 0.1));
  if (!Saturates()) return line;
  return ceiling_dbm - knee_db * Softplus((ceiling_dbm - line) / knee_db);
}

std::string DescribePowerLaw(const PowerLaw& law) {
  char text[160];
  std::snprintf(text, sizeof text, "%.2f - %.3f*10log10(d) dBm", law.ref_dbm, law.slope);
  std::string out = text;
  if (law.Saturates()) {
    std::snprintf(text, sizeof text, " under a ceiling of %.2f dBm (knee %.2f dB)", law.ceiling_dbm, law.knee_db);
    out += text;
  }
  return out;
}

bool FeatureSpec::NeedsPowerLaws() const {
  return std::find(names.begin(), names.end(), "fp_rel") != names.end() ||
         std::find(names.begin(), names.end(), "rx_rel") != names.end();
}

namespace {

bool IsKnownFeature(const std::string& name) { return FeatureKind(name) >= 0; }

}  // namespace

int FeatureKind(const std::string& name) {
  const auto& paper = AllFeatureNames();
  const auto& rel = RangeCompensatedFeatureNames();
  if (const auto it = std::find(paper.begin(), paper.end(), name); it != paper.end()) {
    return static_cast<int>(it - paper.begin());
  }
  if (const auto it = std::find(rel.begin(), rel.end(), name); it != rel.end()) {
    return static_cast<int>(paper.size() + (it - rel.begin()));
  }
  return -1;
}

void PowerLawFitter::Add(const core::Measurement& m, const core::GroundTruth& truth) {
  if (truth.los != 1 || !(m.range_m > 0.1) || !std::isfinite(m.fp_rssi_dbm) || !std::isfinite(m.rx_rssi_dbm)) return;
  const double x = 10.0 * std::log10(m.range_m);
  Bin& bin = bins_[std::clamp(static_cast<int>((x + 10.0) / kBinWidth), 0, kBins - 1)];
  ++bin.n;
  bin.sx += x;
  bin.sfp += m.fp_rssi_dbm;
  bin.srx += m.rx_rssi_dbm;
  ++n_;
  sx_ += x;
  sxx_ += x * x;
  sfp_ += m.fp_rssi_dbm;
  sxfp_ += x * m.fp_rssi_dbm;
  srx_ += m.rx_rssi_dbm;
  sxrx_ += x * m.rx_rssi_dbm;
}

void PowerLawFitter::Fit(const std::string& sources, FeatureSpec* spec) const {
  if (n_ < 10) {
    core::ThrowInputError(sources, "fp_rel/rx_rel need a LOS path-loss law fitted on at least 10 labelled LOS rows "
                                   "with range and powers, got " + std::to_string(n_));
  }
  // Least squares p = ref - slope * x from the centred sums.
  const double n = static_cast<double>(n_);
  const double mx = sx_ / n;
  const double var_x = sxx_ / n - mx * mx;
  auto law = [&](double sp, double sxp) {
    PowerLaw l;
    const double mp = sp / n;
    const double cov = sxp / n - mx * mp;
    l.slope = var_x > 0.0 ? -cov / var_x : 0.0;
    l.ref_dbm = mp + l.slope * mx;
    l.fitted = true;
    return l;
  };
  spec->fp_law = FitCeiling(law(sfp_, sxfp_), bins_, &Bin::sfp);
  spec->rx_law = FitCeiling(law(srx_, sxrx_), bins_, &Bin::srx);
}

void FitPowerLaws(const std::vector<core::MeasurementLog>& logs, FeatureSpec* spec) {
  PowerLawFitter fitter;
  std::string sources;
  for (const core::MeasurementLog& log : logs) {
    sources += (sources.empty() ? "" : ",") + log.source;
    for (size_t i = 0; i < log.measurements.size(); ++i) fitter.Add(log.measurements[i], log.truth[i]);
  }
  fitter.Fit(sources, spec);
}

bool FeatureSpec::IsValid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (names.empty()) return fail("features: expected at least one of rx,fp,rssd,std,range");
  for (size_t i = 0; i < names.size(); ++i) {
    if (!IsKnownFeature(names[i])) {
      return fail("features: unknown feature '" + names[i] +
                  "', expected one of rx,fp,rssd,std,range (the paper's) or fp_rel,rx_rel,std_dt");
    }
    if (std::find(names.begin(), names.begin() + i, names[i]) != names.begin() + i) {
      return fail("features: '" + names[i] + "' is listed twice");
    }
  }
  if (!(std_window_s > 0.0 && std_window_s <= 3600.0)) {
    return fail("std_window_s: expected a window in (0, 3600] s");
  }
  return true;
}

std::vector<std::string> ResolveFeatureNames(const std::vector<std::string>& names, const std::string& where) {
  if (names.size() == 1 && names[0] == "all") return {"rx", "fp", "rssd", "std"};
  FeatureSpec spec;
  spec.names = names;
  std::string why;
  if (!spec.IsValid(&why)) {
    if (why.rfind("features: ", 0) == 0) why.erase(0, 10);  // `where` names the field already
    core::ThrowInputError(where, why + " (got '" + core::JoinList(names) + "')");
  }
  return spec.names;
}

std::vector<std::string> ParseFeatureList(const std::string& text, const std::string& where) {
  return ResolveFeatureNames(core::SplitList(text), where);
}

std::string JoinNames(const std::vector<std::string>& names) { return core::JoinList(names); }

namespace {

std::string SourceName(const core::MeasurementLog& log) { return log.source.empty() ? "<log>" : log.source; }

// True when the log's rows have what recomputing std needs.
bool CanRecomputeStd(const core::MeasurementLog& log) { return log.columns.t_s && log.columns.anchor_id; }

}  // namespace

void CheckFeaturesAvailable(const core::MeasurementLog& log, const FeatureSpec& spec) {
  std::string why;
  if (!spec.IsValid(&why)) core::ThrowInputError(SourceName(log), why);
  const core::MeasurementColumns& c = log.columns;
  for (const std::string& f : spec.names) {
    const auto missing = [&](const std::string& column) {
      core::ThrowInputError(SourceName(log), "feature '" + f + "' needs column '" + column +
                                                 "', which the file does not have");
    };
    if ((f == "rx" || f == "rssd") && !c.rx_rssi_dbm) missing("rx_rssi_dbm");
    if ((f == "fp" || f == "rssd") && !c.fp_rssi_dbm) missing("fp_rssi_dbm");
    if (f == "range" && !c.range_m) missing("range_m");
    if ((f == "fp_rel" || f == "rx_rel") && !(spec.fp_law.fitted && spec.rx_law.fitted)) {
      core::ThrowInputError(SourceName(log), "feature '" + f + "' needs the LOS path-loss laws fitted on training "
                                             "data (FitPowerLaws), which this feature spec does not have");
    }
    if (f == "fp_rel" && !c.fp_rssi_dbm) missing("fp_rssi_dbm");
    if (f == "rx_rel" && !c.rx_rssi_dbm) missing("rx_rssi_dbm");
    if (f == "std_dt" && !CanRecomputeStd(log)) {
      core::ThrowInputError(SourceName(log), "feature 'std_dt' needs columns 't_s' and 'anchor_id'");
    }
    if (f == "std") {
      const bool use_column = c.range_std_m && !spec.recompute_std;
      if (!use_column && !CanRecomputeStd(log)) {
        core::ThrowInputError(SourceName(log),
                              std::string("feature 'std' needs column 'range_std_m', or columns 't_s' and "
                                          "'anchor_id' to recompute it; the file has ") +
                                  (c.t_s ? "t_s but no anchor_id" : c.anchor_id ? "anchor_id but no t_s"
                                                                                : "neither") +
                                  " (eWINE-style logs cannot provide std: use e.g. the features rx,fp,rssd)");
      }
    }
  }
}

FeatureMatrix ComputeFeatures(const core::MeasurementLog& log, const FeatureSpec& spec) {
  CheckFeaturesAvailable(log, spec);
  const std::vector<core::Measurement>* rows = &log.measurements;
  std::vector<core::Measurement> with_std;
  const bool wants_std = std::find(spec.names.begin(), spec.names.end(), "std") != spec.names.end();
  // An empty range_std_m field (NaN) in a log that can recompute std: recompute the whole column rather
  // than mix two sources. Without t_s/anchor_id the NaN is reported below, naming the row.
  bool column_has_gaps = false;
  if (wants_std && log.columns.range_std_m && CanRecomputeStd(log)) {
    for (const auto& m : log.measurements) column_has_gaps = column_has_gaps || std::isnan(m.range_std_m);
  }
  if (wants_std && (!log.columns.range_std_m || spec.recompute_std || column_has_gaps)) {
    with_std = log.measurements;
    core::FillRangeStd(&with_std, spec.std_window_s, SourceName(log));
    rows = &with_std;
  }
  FeatureMatrix x;
  x.rows = static_cast<int>(rows->size());
  x.cols = static_cast<int>(spec.names.size());
  x.data.resize(static_cast<size_t>(x.rows) * x.cols);
  std::vector<double> std_dt;
  if (std::find(spec.names.begin(), spec.names.end(), "std_dt") != spec.names.end()) {
    std_dt = core::DetrendedRangeStd(log.measurements, spec.std_window_s, SourceName(log));
  }
  std::vector<int> kind(x.cols);
  for (int j = 0; j < x.cols; ++j) kind[j] = FeatureKind(spec.names[j]);
  for (int i = 0; i < x.rows; ++i) {
    const core::Measurement& m = (*rows)[i];
    for (int j = 0; j < x.cols; ++j) {
      double v = 0.0;
      switch (kind[j]) {
        case 0: v = m.rx_rssi_dbm; break;
        case 1: v = m.fp_rssi_dbm; break;
        case 2: v = m.rssd_db(); break;
        case 3: v = m.range_std_m; break;
        case 4: v = m.range_m; break;
        case 5: v = m.fp_rssi_dbm - spec.fp_law.At(m.range_m); break;
        case 6: v = m.rx_rssi_dbm - spec.rx_law.At(m.range_m); break;
        default: v = std_dt[i]; break;
      }
      if (!std::isfinite(v) || std::fabs(v) > 1e30) {
        core::ThrowInputError(SourceName(log), "data row " + std::to_string(i + 1) + ": feature '" +
                                                   spec.names[j] + "' is " + (std::isnan(v) ? "NaN (empty field?)" : "not finite") +
                                                   ", expected a finite number");
      }
      x.data[static_cast<size_t>(i) * x.cols + j] = static_cast<float>(v);
    }
  }
  return x;
}

std::vector<float> ExtractLabels(const core::MeasurementLog& log) {
  if (!log.columns.los) {
    core::ThrowInputError(SourceName(log), "training needs labels: expected a 'los' (1 = LOS) or 'nlos' (1 = NLOS) column");
  }
  std::vector<float> y(log.truth.size());
  for (size_t i = 0; i < log.truth.size(); ++i) {
    const int los = log.truth[i].los;
    if (los != 0 && los != 1) {
      core::ThrowInputError(SourceName(log), "data row " + std::to_string(i + 1) + ": label is unknown, expected los 0 or 1");
    }
    y[i] = static_cast<float>(los);
  }
  return y;
}

std::vector<double> RangingErrors(const core::MeasurementLog& log) {
  if (!log.columns.true_range_m) {
    core::ThrowInputError(SourceName(log), "ranging error needs column 'true_range_m' (or 'gt_range_m'), which the file "
                                           "does not have");
  }
  std::vector<double> e(log.measurements.size());
  bool any_finite = false;
  for (size_t i = 0; i < e.size(); ++i) {
    e[i] = log.measurements[i].range_m - log.truth[i].true_range_m;
    any_finite = any_finite || std::isfinite(e[i]);
  }
  // A column that is present but empty in every row (e.g. `uwbsim frames --out` writes the truth columns
  // blank) would otherwise give a table of NaN with n = 0 and exit 0.
  if (!any_finite) {
    core::ThrowInputError(SourceName(log), "column 'true_range_m' (or 'gt_range_m') is empty in every row: the "
                                           "ranging error needs true ranges");
  }
  return e;
}

std::vector<std::string> AvailableFeatures(const core::MeasurementLog& log, const std::vector<std::string>& candidates,
                                           double std_window_s) {
  std::vector<std::string> available;
  for (const std::string& f : candidates) {
    FeatureSpec one;
    one.names = {f};
    one.std_window_s = std_window_s;
    try {
      CheckFeaturesAvailable(log, one);
      available.push_back(f);
    } catch (const core::InputError&) {
      // not in this file: left out
    }
  }
  return available;
}

SpearmanMatrix FeatureErrorSpearman(const core::MeasurementLog& log, const FeatureSpec& spec) {
  const std::vector<double> error = RangingErrors(log);  // refuses before any work without truth
  const FeatureMatrix x = ComputeFeatures(log, spec);
  std::vector<std::string> names = spec.names;
  names.push_back(kRangingErrorName);
  std::vector<std::vector<double>> columns(names.size(), std::vector<double>(x.rows));
  for (int i = 0; i < x.rows; ++i) {
    for (int j = 0; j < x.cols; ++j) columns[j][i] = x.at(i, j);
  }
  columns.back() = error;
  return ComputeSpearmanMatrix(names, columns);
}

}  // namespace uwb::model
