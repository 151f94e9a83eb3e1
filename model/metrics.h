#pragma once
// Classification metrics (positive class = LOS, as the model outputs P(LOS)) and Spearman's rank
// correlation for the feature table (paper, Fig. 3).
#include <string>
#include <vector>

namespace uwb::model {

struct BinaryMetrics {
  long tp = 0, fp = 0, tn = 0, fn = 0;  // LOS predicted LOS / NLOS predicted LOS / ...
  // NaN where a metric is undefined (see Undefined below): a number there would be a made-up one.
  double accuracy = 0.0;
  double precision = 0.0;  // tp / (tp + fp); NaN when nothing is predicted LOS
  double recall = 0.0;     // tp / (tp + fn); NaN without LOS rows
  double f1 = 0.0;         // NaN when precision or recall is, or both are 0
  double roc_auc = 0.0;    // area under ROC of p_los, ties counted half (Mann-Whitney U); NaN without both classes
};

// Why a metric of `m` is undefined, for printing in its place: "no LOS rows", "no NLOS rows", "no predicted
// LOS", "precision and recall are 0", or "" when it is defined. `metric` is one of "precision", "recall",
// "f1", "roc_auc".
std::string Undefined(const BinaryMetrics& m, const std::string& metric);

// Metrics of p_los against labels y (1 LOS, 0 NLOS) at `threshold`. Precondition: same sizes, non-empty.
BinaryMetrics EvaluateBinary(const std::vector<double>& p_los, const std::vector<float>& y, double threshold = 0.5);

// Mann-Whitney ROC AUC; NaN when one class is absent.
double RocAuc(const std::vector<double>& score, const std::vector<float>& y);

// Average ranks (1-based, ties share their mean rank).
std::vector<double> Ranks(const std::vector<double>& v);

// Spearman's rho over pairs where both values are finite; sets *n_used. NaN when fewer than 3 pairs or
// either variable is constant.
double Spearman(const std::vector<double>& a, const std::vector<double>& b, long* n_used = nullptr);

// Spearman's rho (as Spearman above) between every pair of columns: the paper's Fig. 3.
struct SpearmanMatrix {
  std::vector<std::string> names;  // one per column, in the order given
  std::vector<double> rho;         // k x k, row-major, symmetric; NaN where fewer than 3 finite pairs
  std::vector<long> n;             // k x k: finite pairs behind each rho
  long n_rows = 0;                 // rows of the input columns
  size_t size() const { return names.size(); }
  double at(size_t i, size_t j) const { return rho[i * names.size() + j]; }
  long pairs(size_t i, size_t j) const { return n[i * names.size() + j]; }
};
// Precondition: names.size() == columns.size() and every column has the same length.
SpearmanMatrix ComputeSpearmanMatrix(const std::vector<std::string>& names,
                                     const std::vector<std::vector<double>>& columns);

}  // namespace uwb::model
