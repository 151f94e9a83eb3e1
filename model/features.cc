#include "model/features.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/range_std.h"
#include "core/text.h"

namespace uwb::model {

const std::vector<std::string>& AllFeatureNames() {
  static const std::vector<std::string> names = {"rx", "fp", "rssd", "std", "range"};
  return names;
}

bool FeatureSpec::IsValid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (names.empty()) return fail("features: expected at least one of rx,fp,rssd,std,range");
  const auto& all = AllFeatureNames();
  for (size_t i = 0; i < names.size(); ++i) {
    if (std::find(all.begin(), all.end(), names[i]) == all.end()) {
      return fail("features: unknown feature '" + names[i] + "', expected one of rx,fp,rssd,std,range");
    }
    if (std::find(names.begin(), names.begin() + i, names[i]) != names.begin() + i) {
      return fail("features: '" + names[i] + "' is listed twice");
    }
  }
  if (!(std_window_s > 0.0) || !std::isfinite(std_window_s)) {
    return fail("std_window_s: expected a positive number of seconds");
  }
  return true;
}

std::vector<std::string> ResolveFeatureNames(const std::vector<std::string>& names, const std::string& where) {
  if (names.size() == 1 && names[0] == "all") return {"rx", "fp", "rssd", "std"};
  FeatureSpec spec;
  spec.names = names;
  std::string why;
  if (!spec.IsValid(&why)) core::ThrowInputError(where, why + " (got '" + core::JoinList(names) + "')");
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
  std::vector<int> kind(x.cols);
  for (int j = 0; j < x.cols; ++j) {
    const auto& all = AllFeatureNames();
    kind[j] = static_cast<int>(std::find(all.begin(), all.end(), spec.names[j]) - all.begin());
  }
  for (int i = 0; i < x.rows; ++i) {
    const core::Measurement& m = (*rows)[i];
    for (int j = 0; j < x.cols; ++j) {
      double v = 0.0;
      switch (kind[j]) {
        case 0: v = m.rx_rssi_dbm; break;
        case 1: v = m.fp_rssi_dbm; break;
        case 2: v = m.rssd_db(); break;
        case 3: v = m.range_std_m; break;
        default: v = m.range_m; break;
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
