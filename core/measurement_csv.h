#pragma once
// The measurement CSV: uwbsim's own schema (written by `generate`), and the real logs we read.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/measurement.h"

namespace uwb::core {

// The columns `uwbsim generate` writes, in order:
// t_s, anchor_id, range_m, rx_rssi_dbm, fp_rssi_dbm, rssd_db, range_std_m, los, condition, true_range_m,
// anchor_x, anchor_y, anchor_z, tag_x, tag_y, tag_z, tag_yaw, refl_x, refl_y, refl_z
// (refl_* is the reflection point of an nlos_hard path, empty otherwise).
extern const char* const kMeasurementCsvHeader;
// The columns a read of a file with exactly that header finds (every one but p_los).
MeasurementColumns MeasurementCsvSchemaColumns();

// The values a reader accepts (core/README.md, "Value ranges"). Wider than any real module reports, narrow
// enough that no sum or square of them overflows: a row outside is refused like a non-finite one.
inline constexpr ValueRange kCoordinateRange{-1e5, 1e5, "[-1e5, 1e5] m"};  // anchor_*, tag_*, refl_*, x/y/z
inline constexpr ValueRange kMeasuredRange{-1e3, 1e5, "[-1e3, 1e5] m"};    // range_m: small negatives occur
inline constexpr ValueRange kDistanceRange{0.0, 1e5, "[0, 1e5] m"};        // range_std_m, true_range_m
inline constexpr ValueRange kPowerRange{-150.0, 0.0, "[-150, 0] dBm"};     // rx_rssi_dbm, fp_rssi_dbm
inline constexpr ValueRange kTimeRange{0.0, 1e10, "[0, 1e10] s"};          // t_s (Unix seconds fit)

// Reads a measurement CSV. Recognised columns (any order; unknown columns are ignored):
//   required: range_m
//   optional: t_s, anchor_id, rx_rssi_dbm, fp_rssi_dbm, range_std_m, anchor_x/y/z,
//             los (1 = LOS) or nlos (1 = NLOS, the eWINE convention), condition,
//             true_range_m or gt_range_m, tag_x/y/z or gt_x/y/z, tag_yaw, refl_x/y/z (kept in
//             GroundTruth::p_WReflection), p_los (classify's output, kept in MeasurementLog::p_los)
// This covers uwbsim's own output, ../shared/data/ewine_features.csv and hanyang_*.csv.
// Throws InputError naming file:line and column for a missing required column, a non-finite number
// (NaN or inf never enters a log), a value outside its range above, a label other than 0/1, a p_los
// outside [0, 1], or a file with no data rows.
// With invalid_rows.skip, a row failing such a field check (or with the wrong field count) is dropped and
// counted in *tally (optional) instead; the file is still refused when more than invalid_rows.max_fraction
// of its rows were dropped (InvalidRowTally::CheckWithin), or when none is left.
MeasurementLog ReadMeasurementCsv(const std::string& path, const InvalidRowOptions& invalid_rows = {},
                                  InvalidRowTally* tally = nullptr);

// Which columns a streaming read parses.
enum class MeasurementCsvScope {
  kAll,               // everything ReadMeasurementCsv keeps
  kFeaturesAndLabels  // t_s, anchor_id, range_m, rx/fp_rssi_dbm, range_std_m and los/nlos only: what training
                      // needs. The other columns are still checked (a row is valid or not whatever reads it),
                      // but their MeasurementColumns flags are false, as if the file did not have them.
};

// Called once with the columns found (after the header), then once per data row in file order with the
// row's measurement, truth, and P(LOS) (NaN without a p_los column).
struct MeasurementCsvCallbacks {
  std::function<void(const MeasurementColumns&)> columns;
  std::function<void(const Measurement&, const GroundTruth&, double p_los)> row;
};

// The columns a read of `path` in `scope` finds, from its header alone. Throws as ReadMeasurementCsv does
// for the header (a missing range_m, a partial x/y/z set).
MeasurementColumns ReadMeasurementCsvColumns(const std::string& path,
                                             MeasurementCsvScope scope = MeasurementCsvScope::kAll);

// Streams a measurement CSV with constant memory. Same columns, errors and invalid-row handling as
// ReadMeasurementCsv (every column checked in every scope); ReadMeasurementCsv is this with
// kAll and the rows collected. Returns the number of data rows given to callbacks.row.
long ReadMeasurementCsvRows(const std::string& path, const MeasurementCsvCallbacks& callbacks,
                            MeasurementCsvScope scope = MeasurementCsvScope::kAll,
                            const InvalidRowOptions& invalid_rows = {}, InvalidRowTally* tally = nullptr);

// Rounds every value to the decimals the writer below prints it with, as a reader parses it back
// (core::RoundFixed): a row kept in memory then equals the same row written and read again.
// With `rssd_db`, also the rssd_db field the writer prints for the row as given (rx - fp before rounding,
// then rounded), which the rounded rx and fp need not give.
void RoundAsMeasurementCsv(Measurement* m, GroundTruth* g, double* rssd_db = nullptr);

// Writes rows in the schema above to a temporary file and renames it onto `path` on Commit().
// Memory use is constant: rows are formatted into a buffer and streamed.
class MeasurementCsvWriter {
 public:
  // With `extra_columns` (e.g. classify's p_los), those names follow the schema's columns.
  explicit MeasurementCsvWriter(const std::string& path, const std::vector<std::string>& extra_columns = {});
  // Appends one row (refl_* from truth.p_WReflection); with extra columns, `append_extra` appends their
  // fields, comma-separated without a leading comma. Precondition: append_extra given iff extra columns are.
  void Write(const Measurement& m, const GroundTruth& truth,
             const std::function<void(std::string* out)>& append_extra = {});
  // Completes the file under its final name.
  void Commit();
  long rows_written() const { return rows_; }

 private:
  void Flush();
  AtomicFile file_;
  bool extra_columns_ = false;
  std::string buffer_;
  long rows_ = 0;
};

// Appends one row of the schema's 20 columns (no trailing newline) to *out.
void AppendMeasurementRow(std::string* out, const Measurement& m, const GroundTruth& truth);

// Formats one row exactly as MeasurementCsvWriter does (no trailing newline).
std::string FormatMeasurementRow(const Measurement& m, const GroundTruth& truth);

}  // namespace uwb::core
