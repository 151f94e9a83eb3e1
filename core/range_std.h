#pragma once
// The paper's STD feature: the standard deviation of one anchor's ranges over a trailing time window.
#include <deque>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/measurement.h"

namespace uwb::core {

// Causal windowed STD per anchor (paper, Section III-B: "STD of ranging measurements made within a
// 0.5-second window"). The window holds samples with t in (t_now - window_s, t_now]. The value is the
// population standard deviation (divide by n); a single sample gives 0.
class RangeStdTracker {
 public:
  // window_s > 0, seconds. The paper uses 0.5 s.
  explicit RangeStdTracker(double window_s = 0.5);

  // Adds a range for `anchor_id` at `t_s` (non-decreasing per anchor) and returns the STD over the window
  // ending at t_s, this sample included, in metres.
  double Update(int anchor_id, double t_s, double range_m);

  double window_s() const { return window_s_; }

 private:
  double window_s_;
  std::unordered_map<int, std::deque<std::pair<double, double>>> samples_;  // anchor -> (t_s, range_m)
};

// Fills measurement.range_std_m for every row with RangeStdTracker, in row order. Rows need t_s and
// anchor_id. Throws InputError (naming `source`) when t_s or anchor_id is missing or time goes backwards
// for an anchor.
void FillRangeStd(std::vector<Measurement>* measurements, double window_s, const std::string& source);

}  // namespace uwb::core
