#pragma once
// The results CSV: one row per epoch and method (core/estimate.h). The one reader and the one writer of
// the format; `localize` writes it, `evaluate`, `render` and `plot` read it.
#include <string>
#include <vector>

#include "core/estimate.h"

namespace uwb::core {

// "t_s,method,x,y,z,status,n_anchors,error_m". x, y, z are empty unless status is "ok"; error_m is empty
// when there is no ground truth or no position. Metres, 6 decimals; t_s in seconds, 6 decimals.
extern const char* const kEstimatesCsvHeader;

// The whole CSV text for `estimates` (header and one line per row). With `condition_column`, a ninth
// column `condition_number` (empty when not solved) is appended for diagnostics.
std::string FormatEstimatesCsv(const std::vector<EpochEstimate>& estimates, bool condition_column = false);

// Writes FormatEstimatesCsv atomically (temporary file + rename). Throws InputError when the directory is
// not writable.
void WriteEstimatesCsv(const std::string& path, const std::vector<EpochEstimate>& estimates,
                       bool condition_column = false);

// Reads a results CSV (condition_number from its optional column, else NaN; other extra columns are
// ignored). Throws InputError naming file:line and the column for a missing column, an unknown method or
// status, a non-numeric value, a position on a row whose status is not "ok" (or none on an "ok" row), a
// negative error, or a file with no rows.
std::vector<EpochEstimate> ReadEstimatesCsv(const std::string& path);

}  // namespace uwb::core
