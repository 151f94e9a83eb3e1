#include "localization/error_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/csv.h"
#include "core/empirical_cdf.h"
#include "core/error.h"

namespace uwb::localization {

double Percentile(const std::vector<double>& sorted, double q) {
  UWB_CHECK(!sorted.empty());
  UWB_CHECK(q >= 0.0 && q <= 100.0);
  const double pos = (static_cast<double>(sorted.size()) - 1.0) * q / 100.0;
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  return sorted[lo] + frac * (sorted[hi] - sorted[lo]);
}

ErrorStatistics ComputeErrorStatistics(std::vector<double> errors_m) {
  errors_m.erase(std::remove_if(errors_m.begin(), errors_m.end(), [](double e) { return !std::isfinite(e); }),
                 errors_m.end());
  ErrorStatistics s;
  s.n = static_cast<int>(errors_m.size());
  if (s.n == 0) return s;
  std::sort(errors_m.begin(), errors_m.end());
  double sum = 0.0;
  double sum_sq = 0.0;
  for (double e : errors_m) {
    sum += e;
    sum_sq += e * e;
  }
  s.mean_m = sum / s.n;
  double var = 0.0;
  for (double e : errors_m) var += (e - s.mean_m) * (e - s.mean_m);
  s.sd_m = std::sqrt(var / s.n);
  s.rmse_m = std::sqrt(sum_sq / s.n);
  s.median_m = Percentile(errors_m, 50.0);
  s.p90_m = Percentile(errors_m, 90.0);
  s.p95_m = Percentile(errors_m, 95.0);
  return s;
}

std::vector<MethodSummary> Summarize(const std::vector<core::EpochEstimate>& results) {
  std::vector<MethodSummary> summaries;
  std::vector<std::vector<double>> errors;
  std::vector<std::vector<double>> conditions;
  for (const core::EpochEstimate& r : results) {
    auto it = std::find_if(summaries.begin(), summaries.end(), [&](const MethodSummary& s) { return s.method == r.method; });
    size_t k = static_cast<size_t>(it - summaries.begin());
    if (it == summaries.end()) {
      summaries.push_back(MethodSummary{});
      summaries.back().method = r.method;
      errors.emplace_back();
      conditions.emplace_back();
    }
    MethodSummary& s = summaries[k];
    ++s.n_epochs;
    ++s.status_counts[static_cast<int>(r.status)];
    if (r.status == SolveStatus::kOk) {
      errors[k].push_back(r.error_m);
      if (std::isfinite(r.condition_number)) conditions[k].push_back(r.condition_number);
    }
  }
  const MethodSummary* nwls = nullptr;
  for (size_t k = 0; k < summaries.size(); ++k) {
    summaries[k].error = ComputeErrorStatistics(errors[k]);
    summaries[k].availability = static_cast<double>(summaries[k].status_counts[static_cast<int>(SolveStatus::kOk)]) /
                                static_cast<double>(summaries[k].n_epochs);
    if (!conditions[k].empty()) {
      std::sort(conditions[k].begin(), conditions[k].end());
      summaries[k].condition_median = Percentile(conditions[k], 50.0);
      summaries[k].condition_p95 = Percentile(conditions[k], 95.0);
    }
    if (summaries[k].method == Method::kNwls) nwls = &summaries[k];
  }
  if (nwls != nullptr && nwls->error.n > 0 && nwls->error.mean_m > 0.0) {
    for (MethodSummary& s : summaries) {
      if (s.method != Method::kNwls && s.error.n > 0) {
        s.improvement_pct = (nwls->error.mean_m - s.error.mean_m) / nwls->error.mean_m * 100.0;
      }
    }
  }
  return summaries;
}

namespace {

std::string Fixed(double value, int decimals) {
  if (std::isnan(value)) return "-";
  std::string out;
  core::AppendFixed(&out, value, decimals);
  return out;
}

}  // namespace

std::string FormatSummaryTable(const std::vector<MethodSummary>& summaries) {
  std::string out =
      "| method | ok/epochs | availability | mean (m) | median (m) | SD (m) | RMSE (m) | p90 (m) | p95 (m) "
      "| improvement vs NWLS | too_few_anchors | degenerate | not_converged | median cond |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MethodSummary& s : summaries) {
    std::string improvement;
    if (s.method == Method::kNwls) {
      improvement = "Nil";
    } else if (std::isnan(s.improvement_pct)) {
      improvement = "-";
    } else {
      improvement = Fixed(s.improvement_pct, 2) + "%";
    }
    char line[512];
    std::snprintf(line, sizeof(line), "| %s | %d/%d | %s | %s | %s | %s | %s | %s | %s | %s | %d | %d | %d | %s |\n",
                  MethodName(s.method), s.status_counts[static_cast<int>(SolveStatus::kOk)], s.n_epochs,
                  Fixed(s.availability, 3).c_str(), Fixed(s.error.mean_m, 3).c_str(), Fixed(s.error.median_m, 3).c_str(),
                  Fixed(s.error.sd_m, 3).c_str(),
                  Fixed(s.error.rmse_m, 3).c_str(), Fixed(s.error.p90_m, 3).c_str(), Fixed(s.error.p95_m, 3).c_str(),
                  improvement.c_str(), s.status_counts[static_cast<int>(SolveStatus::kTooFewAnchors)],
                  s.status_counts[static_cast<int>(SolveStatus::kDegenerate)],
                  s.status_counts[static_cast<int>(SolveStatus::kNotConverged)], Fixed(s.condition_median, 1).c_str());
    out += line;
  }
  return out;
}

std::string FormatErrorCdfCsv(const std::vector<core::EpochEstimate>& results) {
  std::vector<Method> order;
  for (const core::EpochEstimate& r : results) {
    if (std::find(order.begin(), order.end(), r.method) == order.end()) order.push_back(r.method);
  }
  std::string out = "method,error_m,cdf\n";
  for (Method m : order) {
    std::vector<double> e;
    for (const core::EpochEstimate& r : results) {
      if (r.method == m && r.status == SolveStatus::kOk) e.push_back(r.error_m);
    }
    const core::EmpiricalCdf cdf = core::MakeEmpiricalCdf(e);
    for (size_t k = 0; k < cdf.x.size(); ++k) {
      out += MethodName(m);
      out += ',';
      core::AppendFixed(&out, cdf.x[k], 6);
      out += ',';
      core::AppendFixed(&out, cdf.p[k], 6);
      out += '\n';
    }
  }
  return out;
}

}  // namespace uwb::localization
