#pragma once
// Grouping a log's ranges into epochs: the set of ranges one position fix uses.
#include <string>
#include <vector>

#include "core/measurement.h"

namespace uwb::localization {

// One epoch: indices into the measurements, in time order.
struct Epoch {
  double t_s = 0.0;       // mean receive time of the epoch's rows, seconds
  std::vector<int> rows;  // indices into the measurements (and a log's truth, row for row)
};

// Groups the rows (stably sorted by t_s) into epochs.
//  - window_s == 0: rows with identical t_s form one epoch (one simulator tick, one LinkTrack frame).
//    Two rows of the same anchor id (>= 0) in one epoch are an error.
//  - window_s > 0 (logs that are not tick-synchronised, such as Hanyang's): an epoch opens at the earliest
//    unassigned row, time t0, and takes the following rows while t_s < t0 + window_s and the row's anchor
//    id is not already in the epoch; the first row that fails either test opens the next epoch. So each
//    epoch holds at most one range per anchor, all within window_s of each other.
// `source` names the data in messages. Throws core::InputError when a t_s is not finite, window_s is
// negative or not finite, or (window 0) an anchor id repeats within an epoch:
// "<source>: t_s=<t>: anchor <id> appears twice in one epoch ...".
std::vector<Epoch> GroupEpochs(const std::string& source, const std::vector<core::Measurement>& measurements,
                               double window_s);

// The ticks a tick-synchronised log was recorded at: tick k (0 <= k < count) at t0_s + k / rate_hz seconds.
// A simulated run knows it (`generate` records it in the run metadata); a real log does not.
struct TickSchedule {
  double t0_s = 0.0;     // time of tick 0, seconds, finite
  double rate_hz = 0.0;  // ticks per second, finite and > 0
  long count = 0;        // number of ticks, >= 0

  // Time of tick k, seconds (computed from k, so no rounding accumulates).
  double TickTime(long k) const { return t0_s + static_cast<double>(k) / rate_hz; }
  // False, with the reason in *why, for a non-finite t0_s, a rate that is not finite and > 0, or count < 0.
  bool IsValid(std::string* why) const;
};

// Groups the rows into one epoch per tick of `ticks`, in tick order: exactly ticks.count epochs, so a tick
// where no anchor was heard is an epoch with no rows (t_s = its tick time). A row belongs to the tick
// nearest its t_s (within half a tick, so the millisecond rounding of a CSV or a LinkTrack frame does not
// matter). An epoch with rows has t_s = the mean of its rows' times, as in GroupEpochs.
// Throws core::InputError naming `source` and the data row when a t_s is not finite or lies more than half
// a tick outside the schedule, when an anchor id (>= 0) repeats within a tick, and ("tick schedule: <why>")
// for an invalid schedule.
std::vector<Epoch> GroupEpochsByTick(const std::string& source, const std::vector<core::Measurement>& measurements,
                                     const TickSchedule& ticks);

}  // namespace uwb::localization
