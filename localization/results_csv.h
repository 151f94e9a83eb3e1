#pragma once
// The localization results CSV: one row per epoch and method.
#include <string>
#include <vector>

#include "localization/localizer.h"

namespace uwb::localization {

// "t_s,method,x,y,z,status,n_anchors,error_m". x, y, z are empty unless status is "ok"; error_m is empty
// when there is no ground truth or no position. Metres, 6 decimals; t_s in seconds, 6 decimals.
extern const char* const kResultsCsvHeader;

// The whole CSV text for `results` (header and one line per result). With `condition_column`, a ninth
// column `condition_number` (see EpochSolution; empty when not solved) is appended for diagnostics.
std::string FormatResultsCsv(const std::vector<EpochResult>& results, bool condition_column = false);

// Writes FormatResultsCsv atomically (temporary file + rename). Throws core::InputError when the directory
// is not writable.
void WriteResultsCsv(const std::string& path, const std::vector<EpochResult>& results, bool condition_column = false);

// Reads a results CSV (condition_number from its optional column, else NaN; other extra columns are ignored). Throws core::InputError naming file:line and the
// column for a missing column, an unknown method or status, a non-numeric value, a position on a row whose
// status is not "ok", or a file with no rows.
std::vector<EpochResult> ReadResultsCsv(const std::string& path);

}  // namespace uwb::localization
