#include "core/range_std.h"

#include <cmath>

#include "core/error.h"

namespace uwb::core {

RangeStdTracker::RangeStdTracker(double window_s) : window_s_(window_s) { UWB_CHECK(window_s > 0.0); }

double RangeStdTracker::Update(int anchor_id, double t_s, double range_m) {
  auto& window = samples_[anchor_id];
  window.emplace_back(t_s, range_m);
  // A small tolerance keeps a sample exactly one window old out, whatever the rounding of t_s.
  while (!window.empty() && window.front().first <= t_s - window_s_ + 1e-9) window.pop_front();
  // Two passes over at most window_s * rate samples (25 at 50 Hz): exact, and independent of history,
  // so the value never drifts over a long run.
  double mean = 0.0;
  for (const auto& s : window) mean += s.second;
  mean /= static_cast<double>(window.size());
  double var = 0.0;
  for (const auto& s : window) var += (s.second - mean) * (s.second - mean);
  return std::sqrt(var / static_cast<double>(window.size()));
}

void FillRangeStd(std::vector<Measurement>* measurements, double window_s, const std::string& source) {
  RangeStdTracker tracker(window_s);
  std::unordered_map<int, double> last_t;
  for (size_t i = 0; i < measurements->size(); ++i) {
    Measurement& m = (*measurements)[i];
    if (std::isnan(m.t_s) || m.anchor_id < 0) {
      ThrowInputError(source, "row " + std::to_string(i + 1) +
                                  ": computing range_std_m needs columns t_s and anchor_id");
    }
    auto [it, inserted] = last_t.emplace(m.anchor_id, m.t_s);
    if (!inserted) {
      if (m.t_s < it->second) {
        ThrowInputError(source, "row " + std::to_string(i + 1) + ": t_s goes backwards for anchor " +
                                    std::to_string(m.anchor_id) + ", expected rows in time order");
      }
      it->second = m.t_s;
    }
    m.range_std_m = tracker.Update(m.anchor_id, m.t_s, m.range_m);
  }
}

}  // namespace uwb::core
