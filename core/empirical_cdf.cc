#include "core/empirical_cdf.h"

#include <algorithm>
#include <cmath>

namespace uwb::core {

EmpiricalCdf MakeEmpiricalCdf(const std::vector<double>& values) {
  EmpiricalCdf cdf;
  for (double v : values) {
    if (std::isfinite(v)) cdf.x.push_back(v);
  }
  std::sort(cdf.x.begin(), cdf.x.end());
  cdf.p.resize(cdf.x.size());
  for (size_t k = 0; k < cdf.x.size(); ++k) cdf.p[k] = static_cast<double>(k + 1) / static_cast<double>(cdf.x.size());
  return cdf;
}

}  // namespace uwb::core
