#include "localization/epochs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "core/error.h"

namespace uwb::localization {
namespace {

bool HasAnchor(const std::vector<core::Measurement>& measurements, const Epoch& epoch, int anchor_id) {
  if (anchor_id < 0) return false;  // ids unknown to the log cannot be compared
  return std::any_of(epoch.rows.begin(), epoch.rows.end(),
                     [&](int r) { return measurements[r].anchor_id == anchor_id; });
}

// The mean receive time of an epoch's rows (not empty), summed in row order.
double MeanTime(const std::vector<core::Measurement>& measurements, const Epoch& epoch) {
  double sum = 0.0;
  for (int r : epoch.rows) sum += measurements[r].t_s;
  return sum / static_cast<double>(epoch.rows.size());
}

void Close(const std::vector<core::Measurement>& measurements, Epoch* epoch, std::vector<Epoch>* epochs) {
  epoch->t_s = MeanTime(measurements, *epoch);
  epochs->push_back(std::move(*epoch));
  *epoch = Epoch{};
}

}  // namespace

std::vector<Epoch> GroupEpochs(const std::string& source, const std::vector<core::Measurement>& measurements,
                               double window_s) {
  for (size_t i = 0; i < measurements.size(); ++i) {
    if (!std::isfinite(measurements[i].t_s)) {
      core::ThrowInputError(source + ": data row " + std::to_string(i + 1),
                            "t_s: expected a finite time stamp to group ranges into epochs");
    }
  }
  if (!(window_s >= 0.0) || !std::isfinite(window_s)) {
    core::ThrowInputError("epoch_window_s", "expected a finite window >= 0 s, got " + std::to_string(window_s));
  }
  const int n = static_cast<int>(measurements.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return measurements[a].t_s < measurements[b].t_s; });

  std::vector<Epoch> epochs;
  Epoch current;
  double t0 = 0.0;
  for (int r : order) {
    const core::Measurement& m = measurements[r];
    if (!current.rows.empty()) {
      const bool same_epoch = window_s == 0.0 ? m.t_s == t0 : m.t_s < t0 + window_s;
      if (same_epoch && HasAnchor(measurements, current, m.anchor_id)) {
        if (window_s == 0.0) {
          core::ThrowInputError(source + ": t_s=" + std::to_string(m.t_s),
                                "anchor " + std::to_string(m.anchor_id) +
                                    " appears twice in one epoch (expected one range per anchor per tick; "
                                    "give an epoch window for logs that are not tick-synchronised)");
        }
        Close(measurements, &current, &epochs);
      } else if (!same_epoch) {
        Close(measurements, &current, &epochs);
      }
    }
    if (current.rows.empty()) t0 = m.t_s;
    current.rows.push_back(r);
  }
  if (!current.rows.empty()) Close(measurements, &current, &epochs);
  return epochs;
}

bool TickSchedule::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!std::isfinite(t0_s)) return fail("t0_s: expected a finite time in seconds");
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) return fail("rate_hz: expected a finite rate > 0 Hz");
  if (count < 0) return fail("count: expected a tick count >= 0");
  return true;
}

std::vector<Epoch> GroupEpochsByTick(const std::string& source, const std::vector<core::Measurement>& measurements,
                                     const TickSchedule& ticks) {
  std::string why;
  if (!ticks.IsValid(&why)) core::ThrowInputError("tick schedule", why);
  const int n = static_cast<int>(measurements.size());
  for (int r = 0; r < n; ++r) {
    if (!std::isfinite(measurements[r].t_s)) {
      core::ThrowInputError(source + ": data row " + std::to_string(r + 1),
                            "t_s: expected a finite time stamp to match ranges to ticks");
    }
  }
  // The same stable time order as GroupEpochs, so an epoch's rows and its mean time are the same either way.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return measurements[a].t_s < measurements[b].t_s; });

  std::vector<Epoch> epochs(static_cast<size_t>(ticks.count));
  for (int r : order) {
    const core::Measurement& m = measurements[r];
    // The nearest tick; a row within half a tick of the schedule's ends still belongs to the end tick.
    const double k_real = std::round((m.t_s - ticks.t0_s) * ticks.rate_hz);
    if (!(k_real >= 0.0 && k_real < static_cast<double>(ticks.count))) {
      char schedule[160];
      std::snprintf(schedule, sizeof schedule, "%ld ticks at %g Hz from t0 = %g s", ticks.count, ticks.rate_hz,
                    ticks.t0_s);
      core::ThrowInputError(source + ": data row " + std::to_string(r + 1),
                            "t_s=" + std::to_string(m.t_s) + " is outside the run's tick schedule (" + schedule +
                                "): the log does not match its run metadata");
    }
    Epoch& epoch = epochs[static_cast<size_t>(k_real)];
    if (HasAnchor(measurements, epoch, m.anchor_id)) {
      core::ThrowInputError(source + ": t_s=" + std::to_string(m.t_s),
                            "anchor " + std::to_string(m.anchor_id) +
                                " appears twice in one tick (expected one range per anchor per tick)");
    }
    epoch.rows.push_back(r);
  }
  for (size_t k = 0; k < epochs.size(); ++k) {
    Epoch& epoch = epochs[k];
    epoch.t_s = epoch.rows.empty() ? ticks.TickTime(static_cast<long>(k)) : MeanTime(measurements, epoch);
  }
  return epochs;
}

}  // namespace uwb::localization
