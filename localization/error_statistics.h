#pragma once
// Position-error statistics in the paper's table format, per-method summaries and error CDFs.
#include <array>
#include <string>
#include <vector>

#include "core/estimate.h"
#include "localization/method.h"

namespace uwb::localization {

// Statistics of a set of errors, metres. All NaN when n == 0.
struct ErrorStatistics {
  int n = 0;
  double mean_m = core::kNaN;
  double median_m = core::kNaN;
  double sd_m = core::kNaN;    // population standard deviation (divides by n, as numpy.std)
  double rmse_m = core::kNaN;  // sqrt(mean(e^2))
  double p90_m = core::kNaN;   // percentiles by linear interpolation between order statistics (numpy default)
  double p95_m = core::kNaN;
};

// Statistics of the finite values in `errors_m` (NaN entries are skipped).
ErrorStatistics ComputeErrorStatistics(std::vector<double> errors_m);

// The q-th percentile (q in [0, 100]) of sorted, non-empty values, linear interpolation:
// position (n - 1) q / 100 between the two nearest order statistics.
double Percentile(const std::vector<double>& sorted, double q);

// One method's line of the table.
struct MethodSummary {
  Method method = Method::kNwls;
  int n_epochs = 0;
  std::array<int, 4> status_counts{};  // indexed by static_cast<int>(SolveStatus)
  // The share of the epochs solved with status "ok", in [0, 1]; NaN without epochs. What counts the
  // failures (too_few_anchors, including ticks where no anchor was heard when the log's tick schedule is
  // known; degenerate; not_converged), which `error` and the CDFs leave out.
  double availability = core::kNaN;
  ErrorStatistics error;               // over the "ok" epochs with a ground truth only
  // (mean_nwls - mean) / mean_nwls * 100; NaN for nwls itself or when nwls is absent.
  double improvement_pct = core::kNaN;
  double condition_median = core::kNaN;  // median condition number of "ok" epochs (NaN if not known)
  double condition_p95 = core::kNaN;
};

// Summaries per method, in order of first appearance in `results`.
std::vector<MethodSummary> Summarize(const std::vector<core::EpochEstimate>& results);

// The paper's table (Markdown): method, ok/epochs, availability (the share ok, 3 decimals), mean, median,
// SD, RMSE, p90, p95 (m; over the ok epochs only), improvement of the mean vs NWLS (%), then the counts of
// too_few_anchors / degenerate / not_converged epochs and the median condition number.
std::string FormatSummaryTable(const std::vector<MethodSummary>& summaries);

// CSV "method,error_m,cdf": per method, the sorted errors e_(1) <= ... <= e_(n) of its ok epochs with
// cdf k / n. The failed epochs are not in it (availability counts them).
std::string FormatErrorCdfCsv(const std::vector<core::EpochEstimate>& results);

}  // namespace uwb::localization
