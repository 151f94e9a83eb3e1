#pragma once
// Input standardization (z-score per feature), fitted on the training rows and stored in the model.
#include <string>
#include <vector>

#include "model/features.h"

namespace uwb::model {

struct Standardizer {
  std::vector<float> mean;    // per feature, in the feature's unit
  std::vector<float> stddev;  // per feature, >= kMinStd (a constant feature gets 1 so it maps to 0)
  static constexpr float kMinStd = 1e-12f;  // the smallest std Fit keeps; IsValid refuses less

  // Fits mean and population stddev over the rows listed in `rows` (all rows when empty). Accumulates in
  // double. Precondition: x.rows > 0.
  static Standardizer Fit(const FeatureMatrix& x, const std::vector<int>& rows = {});
  // x := (x - mean) / stddev, in place. Precondition: x.cols == mean.size().
  void Apply(FeatureMatrix* x) const;
  // Sizes match, every stddev > 0 and every value finite.
  bool IsValid(std::string* why) const;
};

}  // namespace uwb::model
