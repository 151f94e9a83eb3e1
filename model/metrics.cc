#include "model/metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"

namespace uwb::model {

std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i + 1;
    while (j < order.size() && v[order[j]] == v[order[i]]) ++j;
    const double r = 0.5 * (static_cast<double>(i + 1) + static_cast<double>(j));  // mean of ranks i+1..j
    for (size_t k = i; k < j; ++k) rank[order[k]] = r;
    i = j;
  }
  return rank;
}

double RocAuc(const std::vector<double>& score, const std::vector<float>& y) {
  UWB_CHECK(score.size() == y.size());
  const std::vector<double> r = Ranks(score);
  double pos_rank_sum = 0.0;
  long pos = 0;
  for (size_t i = 0; i < y.size(); ++i) {
    if (y[i] > 0.5f) {
      pos_rank_sum += r[i];
      ++pos;
    }
  }
  const long neg = static_cast<long>(y.size()) - pos;
  if (pos == 0 || neg == 0) return NAN;
  const double u = pos_rank_sum - 0.5 * static_cast<double>(pos) * (pos + 1);
  return u / (static_cast<double>(pos) * neg);
}

BinaryMetrics EvaluateBinary(const std::vector<double>& p_los, const std::vector<float>& y, double threshold) {
  UWB_CHECK(p_los.size() == y.size() && !y.empty());
  BinaryMetrics m;
  for (size_t i = 0; i < y.size(); ++i) {
    const bool predicted = p_los[i] >= threshold;
    const bool actual = y[i] > 0.5f;
    m.tp += predicted && actual;
    m.fp += predicted && !actual;
    m.tn += !predicted && !actual;
    m.fn += !predicted && actual;
  }
  const double n = static_cast<double>(y.size());
  m.accuracy = (m.tp + m.tn) / n;
  m.precision = m.tp + m.fp > 0 ? static_cast<double>(m.tp) / (m.tp + m.fp) : NAN;
  m.recall = m.tp + m.fn > 0 ? static_cast<double>(m.tp) / (m.tp + m.fn) : NAN;
  m.f1 = m.precision + m.recall > 0 ? 2 * m.precision * m.recall / (m.precision + m.recall) : NAN;
  m.roc_auc = RocAuc(p_los, y);
  return m;
}

std::string Undefined(const BinaryMetrics& m, const std::string& metric) {
  const bool no_los = m.tp + m.fn == 0, no_nlos = m.fp + m.tn == 0, no_predicted_los = m.tp + m.fp == 0;
  if (metric == "roc_auc") return no_los ? "no LOS rows" : no_nlos ? "no NLOS rows" : "";
  if (metric == "recall" || (metric == "f1" && no_los)) return no_los ? "no LOS rows" : "";
  if (metric == "precision" || (metric == "f1" && no_predicted_los)) return no_predicted_los ? "no predicted LOS" : "";
  if (metric == "f1" && m.tp == 0) return "precision and recall are 0";
  return "";
}

double Spearman(const std::vector<double>& a, const std::vector<double>& b, long* n_used) {
  UWB_CHECK(a.size() == b.size());
  std::vector<double> x, y;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::isfinite(a[i]) && std::isfinite(b[i])) {
      x.push_back(a[i]);
      y.push_back(b[i]);
    }
  }
  if (n_used != nullptr) *n_used = static_cast<long>(x.size());
  if (x.size() < 3) return NAN;
  const std::vector<double> rx = Ranks(x), ry = Ranks(y);
  const double mean = 0.5 * (static_cast<double>(x.size()) + 1.0);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  if (sxx <= 0.0 || syy <= 0.0) return NAN;
  return sxy / std::sqrt(sxx * syy);
}

SpearmanMatrix ComputeSpearmanMatrix(const std::vector<std::string>& names,
                                     const std::vector<std::vector<double>>& columns) {
  UWB_CHECK(names.size() == columns.size());
  const size_t k = names.size();
  SpearmanMatrix m;
  m.names = names;
  m.rho.assign(k * k, NAN);
  m.n.assign(k * k, 0);
  m.n_rows = k > 0 ? static_cast<long>(columns[0].size()) : 0;
  for (size_t i = 0; i < k; ++i) {
    UWB_CHECK(columns[i].size() == columns[0].size());
    for (size_t j = i; j < k; ++j) {
      long used = 0;
      const double rho = Spearman(columns[i], columns[j], &used);
      m.rho[i * k + j] = m.rho[j * k + i] = rho;
      m.n[i * k + j] = m.n[j * k + i] = used;
    }
  }
  return m;
}

}  // namespace uwb::model
