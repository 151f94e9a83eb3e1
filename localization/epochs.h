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

}  // namespace uwb::localization
