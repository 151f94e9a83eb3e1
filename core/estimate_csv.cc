#include "core/estimate_csv.h"

#include <cmath>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/measurement_csv.h"

namespace uwb::core {
namespace {

// An error between two positions in kCoordinateRange is at most 2e5 * sqrt(3) m.
constexpr ValueRange kErrorRange{0.0, 1e6, "[0, 1e6] m"};
// An epoch hears at most every anchor id (anchor ids are small integers; LinkTrack's are one byte).
constexpr long kMaxAnchorCount = 1000000;

}  // namespace

const char* const kEstimatesCsvHeader = "t_s,method,x,y,z,status,n_anchors,error_m";

std::string FormatEstimatesCsv(const std::vector<EpochEstimate>& estimates, bool condition_column) {
  std::string out = kEstimatesCsvHeader;
  if (condition_column) out += ",condition_number";
  out += '\n';
  for (const EpochEstimate& r : estimates) {
    AppendFixed(&out, r.t_s, 6);
    out += ',';
    out += MethodName(r.method);
    for (int j = 0; j < 3; ++j) {
      out += ',';
      AppendFixed(&out, r.p_WT[j], 6);
    }
    out += ',';
    out += SolveStatusName(r.status);
    out += ',';
    AppendInt(&out, r.n_anchors);
    out += ',';
    AppendFixed(&out, r.error_m, 6);
    if (condition_column) {
      out += ',';
      AppendFixed(&out, std::isfinite(r.condition_number) ? r.condition_number : kNaN, 3);
    }
    out += '\n';
  }
  return out;
}

void WriteEstimatesCsv(const std::string& path, const std::vector<EpochEstimate>& estimates, bool condition_column) {
  WriteFileAtomically(path, FormatEstimatesCsv(estimates, condition_column));
}

std::vector<EpochEstimate> ReadEstimatesCsv(const std::string& path) {
  CsvReader csv(path);
  const char* names[] = {"t_s", "method", "x", "y", "z", "status", "n_anchors", "error_m"};
  int col[8];
  for (int j = 0; j < 8; ++j) {
    col[j] = csv.ColumnIndex(names[j]);
    if (col[j] < 0) {
      ThrowInputError(path + ":1", std::string("missing column '") + names[j] + "', expected the results header " +
                                       kEstimatesCsvHeader);
    }
  }
  const int cond_col = csv.ColumnIndex("condition_number");
  std::vector<EpochEstimate> estimates;
  while (csv.Next()) {
    EpochEstimate r;
    r.t_s = csv.NumberIn(col[0], kTimeRange);
    const std::string method(csv.Field(col[1]));
    if (!ParseMethodName(method, &r.method)) {
      ThrowInputError(csv.Where(), std::string("column 'method': expected one of ") + AllMethodNames() + ", got '" +
                                       method + "'");
    }
    for (int j = 0; j < 3; ++j) r.p_WT[j] = csv.NumberOrEmptyIn(col[2 + j], kCoordinateRange);
    const std::string status(csv.Field(col[5]));
    if (!ParseSolveStatus(status, &r.status)) {
      ThrowInputError(csv.Where(),
                      "column 'status': expected ok, too_few_anchors, degenerate or not_converged, got '" + status + "'");
    }
    const long n_anchors = csv.Integer(col[6]);
    if (n_anchors < 0 || n_anchors > kMaxAnchorCount) {
      csv.FailRow(col[6], "a count in [0, " + std::to_string(kMaxAnchorCount) + "]", "n_anchors out of range");
    }
    r.n_anchors = static_cast<int>(n_anchors);
    r.error_m = csv.NumberOrEmptyIn(col[7], kErrorRange);
    if (cond_col >= 0) r.condition_number = csv.NumberOrEmpty(cond_col);
    if (r.status == SolveStatus::kOk && !r.p_WT.allFinite()) {
      ThrowInputError(csv.Where(), "columns 'x,y,z': expected a position on an 'ok' row");
    }
    if (r.status != SolveStatus::kOk && (!std::isnan(r.p_WT.x()) || !std::isnan(r.error_m))) {
      ThrowInputError(csv.Where(), "columns 'x,y,z,error_m': expected empty fields on a '" + status + "' row");
    }
    estimates.push_back(r);
  }
  if (estimates.empty()) ThrowInputError(path, "expected at least one result row, got none");
  return estimates;
}

}  // namespace uwb::core
