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

double RangeStdTracker::DetrendedStd(int anchor_id) const {
  const auto it = samples_.find(anchor_id);
  UWB_CHECK_MSG(it != samples_.end(), "DetrendedStd before any Update of the anchor");
  const auto& window = it->second;
  const double n = static_cast<double>(window.size());
  if (window.size() < 3) return 0.0;
  // Centred sums (times relative to the window's mean) keep the normal equations well conditioned.
  double t_mean = 0.0, r_mean = 0.0;
  for (const auto& s : window) {
    t_mean += s.first;
    r_mean += s.second;
  }
  t_mean /= n;
  r_mean /= n;
  double stt = 0.0, str = 0.0;
  for (const auto& s : window) {
    stt += (s.first - t_mean) * (s.first - t_mean);
    str += (s.first - t_mean) * (s.second - r_mean);
  }
  const double slope = stt > 0.0 ? str / stt : 0.0;
  double var = 0.0;
  for (const auto& s : window) {
    const double e = s.second - r_mean - slope * (s.first - t_mean);
    var += e * e;
  }
  return std::sqrt(var / n);
}

namespace {

// Runs `tracker` over the rows in order, checking what both fills need; calls on_row(i, tracker).
template <typename OnRow>
void TrackRows(const std::vector<Measurement>& measurements, double window_s, const std::string& source,
               const OnRow& on_row) {
  RangeStdTracker tracker(window_s);
  std::unordered_map<int, double> last_t;
  for (size_t i = 0; i < measurements.size(); ++i) {
    const Measurement& m = measurements[i];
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
    on_row(i, tracker.Update(m.anchor_id, m.t_s, m.range_m), tracker);
  }
}

}  // namespace

void FillRangeStd(std::vector<Measurement>* measurements, double window_s, const std::string& source) {
  TrackRows(*measurements, window_s, source,
            [&](size_t i, double std_m, const RangeStdTracker&) { (*measurements)[i].range_std_m = std_m; });
}

std::vector<double> DetrendedRangeStd(const std::vector<Measurement>& measurements, double window_s,
                                      const std::string& source) {
  std::vector<double> out(measurements.size());
  TrackRows(measurements, window_s, source, [&](size_t i, double, const RangeStdTracker& tracker) {
    out[i] = tracker.DetrendedStd(measurements[i].anchor_id);
  });
  return out;
}

}  // namespace uwb::core
