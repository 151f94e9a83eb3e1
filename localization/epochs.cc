#include "localization/epochs.h"

#include <algorithm>
#include <cmath>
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

void Close(const std::vector<core::Measurement>& measurements, Epoch* epoch, std::vector<Epoch>* epochs) {
  double sum = 0.0;
  for (int r : epoch->rows) sum += measurements[r].t_s;
  epoch->t_s = sum / static_cast<double>(epoch->rows.size());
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

}  // namespace uwb::localization
