#pragma once
// The paper's STD feature: the standard deviation of one anchor's ranges over a trailing time window.
#include <deque>
#include <string>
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

  // The motion-compensated STD of the same window: the population STD of the residuals of a least-squares
  // line range = a + b t through the window's samples, metres. A moving tag changes its true range inside
  // the window (at 1 m/s, 0.5 m in 0.5 s), which the plain STD counts as spread; the line removes that
  // first-order trend and leaves the channel's own jitter. Fewer than 3 samples give 0 (a line fits them).
  // Call after Update for the same anchor.
  double DetrendedStd(int anchor_id) const;

  double window_s() const { return window_s_; }

 private:
  double window_s_;
  std::unordered_map<int, std::deque<std::pair<double, double>>> samples_;  // anchor -> (t_s, range_m)
};

// Fills measurement.range_std_m for every row with RangeStdTracker, in row order. Rows need t_s and
// anchor_id. Throws InputError (naming `source`) when t_s or anchor_id is missing or time goes backwards
// for an anchor.
void FillRangeStd(std::vector<Measurement>* measurements, double window_s, const std::string& source);

// RangeStdTracker::DetrendedStd of every row, in row order, over the same causal window. Same
// preconditions and errors as FillRangeStd.
std::vector<double> DetrendedRangeStd(const std::vector<Measurement>& measurements, double window_s,
                                      const std::string& source);

}  // namespace uwb::core
