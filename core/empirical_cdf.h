#pragma once
// The empirical CDF of a set of errors: what the results' CDF CSV (`evaluate --cdf-out`) and the CDF
// figure (`plot`) both show, computed in one place.
#include <vector>

namespace uwb::core {

struct EmpiricalCdf {
  std::vector<double> x;  // the finite values, ascending
  std::vector<double> p;  // p[k] = (k + 1) / n: the share of values <= x[k]
};

// The CDF of the finite values of `values` (NaN and inf are left out; empty when none is finite).
EmpiricalCdf MakeEmpiricalCdf(const std::vector<double>& values);

}  // namespace uwb::core
