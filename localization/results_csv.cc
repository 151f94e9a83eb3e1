#include "localization/results_csv.h"

#include <cmath>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"

namespace uwb::localization {

const char* const kResultsCsvHeader = "t_s,method,x,y,z,status,n_anchors,error_m";

std::string FormatResultsCsv(const std::vector<EpochResult>& results, bool condition_column) {
  std::string out = kResultsCsvHeader;
  if (condition_column) out += ",condition_number";
  out += '\n';
  for (const EpochResult& r : results) {
    core::AppendFixed(&out, r.t_s, 6);
    out += ',';
    out += MethodName(r.method);
    for (int j = 0; j < 3; ++j) {
      out += ',';
      core::AppendFixed(&out, r.p_WT[j], 6);
    }
    out += ',';
    out += SolveStatusName(r.status);
    out += ',';
    core::AppendInt(&out, r.n_anchors);
    out += ',';
    core::AppendFixed(&out, r.error_m, 6);
    if (condition_column) {
      out += ',';
      core::AppendFixed(&out, std::isfinite(r.condition_number) ? r.condition_number : core::kNaN, 3);
    }
    out += '\n';
  }
  return out;
}

void WriteResultsCsv(const std::string& path, const std::vector<EpochResult>& results, bool condition_column) {
  core::WriteFileAtomically(path, FormatResultsCsv(results, condition_column));
}

std::vector<EpochResult> ReadResultsCsv(const std::string& path) {
  core::CsvReader csv(path);
  const char* names[] = {"t_s", "method", "x", "y", "z", "status", "n_anchors", "error_m"};
  int col[8];
  for (int j = 0; j < 8; ++j) {
    col[j] = csv.ColumnIndex(names[j]);
    if (col[j] < 0) {
      core::ThrowInputError(path, std::string("header: expected column '") + names[j] + "' (" + kResultsCsvHeader + ")");
    }
  }
  const int cond_col = csv.ColumnIndex("condition_number");
  std::vector<EpochResult> results;
  while (csv.Next()) {
    EpochResult r;
    r.t_s = csv.Number(col[0]);
    const std::string method(csv.Field(col[1]));
    try {
      r.method = ParseMethod(method);
    } catch (const core::InputError&) {
      core::ThrowInputError(csv.Where(), "method: expected one of nwls, wls-paper, wls, robust, oracle, got '" + method + "'");
    }
    for (int j = 0; j < 3; ++j) r.p_WT[j] = csv.NumberOrEmpty(col[2 + j]);
    const std::string status(csv.Field(col[5]));
    if (!ParseSolveStatus(status, &r.status)) {
      core::ThrowInputError(csv.Where(), "status: expected ok, too_few_anchors, degenerate or not_converged, got '" + status + "'");
    }
    r.n_anchors = static_cast<int>(csv.Integer(col[6]));
    r.error_m = csv.NumberOrEmpty(col[7]);
    if (cond_col >= 0) r.condition_number = csv.NumberOrEmpty(cond_col);
    if (r.status == SolveStatus::kOk && !r.p_WT.allFinite()) {
      core::ThrowInputError(csv.Where(), "x,y,z: expected a position on an 'ok' row");
    }
    if (r.status != SolveStatus::kOk && (!std::isnan(r.p_WT.x()) || !std::isnan(r.error_m))) {
      core::ThrowInputError(csv.Where(), "x,y,z,error_m: expected empty fields on a '" + status + "' row");
    }
    if (!std::isnan(r.error_m) && r.error_m < 0.0) {
      core::ThrowInputError(csv.Where(), "error_m: expected >= 0, got a negative error");
    }
    results.push_back(r);
  }
  if (results.empty()) core::ThrowInputError(path, "expected at least one result row, got none");
  return results;
}

}  // namespace uwb::localization
