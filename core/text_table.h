#pragma once
// Numbers and tables as text, for console summaries and reports: one fixed-point formatter and one
// column aligner instead of a copy in every command.
#include <string>
#include <string_view>
#include <vector>

namespace uwb::core {

// `value` with exactly `decimals` digits after the point (AppendFixed's rounding, core/csv.h), or `missing`
// when it is not finite (NaN: no value; an infinite error is no value a reader can use either).
std::string FormatFixed(double value, int decimals, std::string_view missing = "-");

// The rows (the first is the header) as lines, each column padded to its widest cell and two spaces apart:
// the first `left_columns` columns left-aligned (names), the rest right-aligned (numbers). A row shorter
// than the header is padded with empty cells. Every line ends in '\n'; no trailing spaces.
std::string FormatTextTable(const std::vector<std::vector<std::string>>& rows, size_t left_columns);

}  // namespace uwb::core
