#pragma once
// The localization results CSV: one row per epoch and method.
#include <string>
#include <vector>

#include "localization/localizer.h"

namespace uwb::localization {

// "t_s,method,x,y,z,status,n_anchors,error_m". x, y, z are empty unless status is "ok"; error_m is empty
// when there is no ground truth or no position. Metres, 6 decimals; t_s in seconds, 6 decimals.
extern const char* const kResultsCsvHeader;

// The whole CSV text for `results` (header and one line per result).
std::string FormatResultsCsv(const std::vector<EpochResult>& results);

// Writes FormatResultsCsv atomically (temporary file + rename). Throws core::InputError when the directory
// is not writable.
void WriteResultsCsv(const std::string& path, const std::vector<EpochResult>& results);

// Reads a results CSV (condition_number comes back NaN). Throws core::InputError naming file:line and the
// column for a missing column, an unknown method or status, a non-numeric value, a position on a row whose
// status is not "ok", or a file with no rows.
std::vector<EpochResult> ReadResultsCsv(const std::string& path);

}  // namespace uwb::localization
