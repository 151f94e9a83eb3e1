#include "localization/epochs.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/error.h"

namespace uwb::localization {
namespace {

bool HasAnchor(const core::MeasurementLog& log, const Epoch& epoch, int anchor_id) {
  if (anchor_id < 0) return false;  // ids unknown to the log cannot be compared
  return std::any_of(epoch.rows.begin(), epoch.rows.end(),
                     [&](int r) { return log.measurements[r].anchor_id == anchor_id; });
}

void Close(const core::MeasurementLog& log, Epoch* epoch, std::vector<Epoch>* epochs) {
  double sum = 0.0;
  for (int r : epoch->rows) sum += log.measurements[r].t_s;
  epoch->t_s = sum / static_cast<double>(epoch->rows.size());
  epochs->push_back(std::move(*epoch));
  *epoch = Epoch{};
}

}  // namespace

std::vector<Epoch> GroupEpochs(const core::MeasurementLog& log, double window_s) {
  if (!log.columns.t_s) {
    core::ThrowInputError(log.source, "t_s: expected a time stamp column to group ranges into epochs, the log has none");
  }
  if (!(window_s >= 0.0) || !std::isfinite(window_s)) {
    core::ThrowInputError("--epoch-window", "expected a finite window >= 0 s, got " + std::to_string(window_s));
  }
  const int n = static_cast<int>(log.measurements.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return log.measurements[a].t_s < log.measurements[b].t_s; });

  std::vector<Epoch> epochs;
  Epoch current;
  double t0 = 0.0;
  for (int r : order) {
    const core::Measurement& m = log.measurements[r];
    if (!current.rows.empty()) {
      const bool same_epoch = window_s == 0.0 ? m.t_s == t0 : m.t_s < t0 + window_s;
      if (same_epoch && HasAnchor(log, current, m.anchor_id)) {
        if (window_s == 0.0) {
          core::ThrowInputError(log.source + ": t_s=" + std::to_string(m.t_s),
                                "anchor " + std::to_string(m.anchor_id) +
                                    " appears twice in one epoch (expected one range per anchor per tick; "
                                    "use --epoch-window for logs that are not tick-synchronised)");
        }
        Close(log, &current, &epochs);
      } else if (!same_epoch) {
        Close(log, &current, &epochs);
      }
    }
    if (current.rows.empty()) t0 = m.t_s;
    current.rows.push_back(r);
  }
  if (!current.rows.empty()) Close(log, &current, &epochs);
  return epochs;
}

}  // namespace uwb::localization
