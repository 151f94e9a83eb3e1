#include "model/standardizer.h"

#include <cmath>

#include "core/error.h"

namespace uwb::model {

Standardizer Standardizer::Fit(const FeatureMatrix& x, const std::vector<int>& rows) {
  UWB_CHECK(x.rows > 0 && x.cols > 0);
  const size_t n = rows.empty() ? static_cast<size_t>(x.rows) : rows.size();
  UWB_CHECK(n > 0);
  auto row = [&](size_t k) { return rows.empty() ? static_cast<int>(k) : rows[k]; };
  Standardizer s;
  s.mean.resize(x.cols);
  s.stddev.resize(x.cols);
  for (int j = 0; j < x.cols; ++j) {
    double sum = 0.0;
    for (size_t k = 0; k < n; ++k) sum += x.at(row(k), j);
    const double mean = sum / static_cast<double>(n);
    double var = 0.0;
    for (size_t k = 0; k < n; ++k) {
      const double d = x.at(row(k), j) - mean;
      var += d * d;
    }
    const double sd = std::sqrt(var / static_cast<double>(n));
    s.mean[j] = static_cast<float>(mean);
    // A constant feature carries no information; mapping it to 0 beats dividing by zero.
    s.stddev[j] = sd >= kMinStd ? static_cast<float>(sd) : 1.0f;
  }
  return s;
}

void Standardizer::Apply(FeatureMatrix* x) const {
  UWB_CHECK(x->cols == static_cast<int>(mean.size()));
  for (int i = 0; i < x->rows; ++i) {
    float* r = x->data.data() + static_cast<size_t>(i) * x->cols;
    for (int j = 0; j < x->cols; ++j) r[j] = (r[j] - mean[j]) / stddev[j];
  }
}

bool Standardizer::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (mean.size() != stddev.size()) return fail("normalization: mean and std have different lengths");
  for (size_t j = 0; j < mean.size(); ++j) {
    if (!std::isfinite(mean[j])) return fail("normalization: mean[" + std::to_string(j) + "] is not finite");
    // Fit never gives less than kMinStd (a constant feature gets 1); a smaller one is a corrupt file.
    if (!std::isfinite(stddev[j]) || !(stddev[j] >= kMinStd)) {
      return fail("normalization: std[" + std::to_string(j) + "] must be finite and >= 1e-12");
    }
  }
  return true;
}

}  // namespace uwb::model
