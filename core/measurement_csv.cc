#include "core/measurement_csv.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/csv.h"
#include "core/error.h"

namespace uwb::core {

const char* const kMeasurementCsvHeader =
    "t_s,anchor_id,range_m,rx_rssi_dbm,fp_rssi_dbm,rssd_db,range_std_m,los,condition,true_range_m,"
    "anchor_x,anchor_y,anchor_z,tag_x,tag_y,tag_z,tag_yaw,refl_x,refl_y,refl_z";

MeasurementColumns MeasurementCsvSchemaColumns() {
  MeasurementColumns has;
  has.t_s = has.anchor_id = has.range_m = has.rx_rssi_dbm = has.fp_rssi_dbm = has.range_std_m = true;
  has.anchor_position = has.los = has.condition = has.true_range_m = has.tag_position = has.tag_yaw = true;
  has.reflection = true;
  return has;
}

namespace {

// First present column among the names, or -1.
int FindColumn(const CsvReader& csv, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    if (const int i = csv.ColumnIndex(name); i >= 0) return i;
  }
  return -1;
}

// Index of x,y,z columns with a common prefix ("anchor_" -> anchor_x, anchor_y, anchor_z); all or none.
bool FindXyz(const CsvReader& csv, const std::string& prefix, int xyz[3]) {
  int found = 0;
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    xyz[k] = csv.ColumnIndex(prefix + axes[k]);
    found += xyz[k] >= 0;
  }
  if (found != 0 && found != 3) {
    ThrowInputError(csv.path() + ":1", "columns " + prefix + "x/y/z: expected all three or none");
  }
  return found == 3;
}

Eigen::Vector3d ReadXyz(const CsvReader& csv, const int xyz[3]) {
  return {csv.NumberOrEmptyIn(xyz[0], kCoordinateRange), csv.NumberOrEmptyIn(xyz[1], kCoordinateRange),
          csv.NumberOrEmptyIn(xyz[2], kCoordinateRange)};
}

// The column indices a read uses (-1 when absent or outside the scope), and the flags they give.
struct ColumnMap {
  // Every column is found and checked in every scope (a row one command refuses, every command refuses);
  // the scope only decides which of them the flags report.
  ColumnMap(const CsvReader& csv, MeasurementCsvScope scope) {
    all = scope == MeasurementCsvScope::kAll;
    c_range = csv.ColumnIndex("range_m");
    if (c_range < 0) ThrowInputError(csv.path() + ":1", "missing required column 'range_m'");
    c_t = csv.ColumnIndex("t_s");
    c_id = csv.ColumnIndex("anchor_id");
    c_rx = csv.ColumnIndex("rx_rssi_dbm");
    c_fp = csv.ColumnIndex("fp_rssi_dbm");
    c_std = csv.ColumnIndex("range_std_m");
    c_los = csv.ColumnIndex("los");
    c_nlos = c_los >= 0 ? -1 : csv.ColumnIndex("nlos");
    c_cond = csv.ColumnIndex("condition");
    c_true = FindColumn(csv, {"true_range_m", "gt_range_m"});
    c_yaw = csv.ColumnIndex("tag_yaw");
    c_p_los = csv.ColumnIndex("p_los");
    has_anchor = FindXyz(csv, "anchor_", c_anchor);
    has_tag = FindXyz(csv, "tag_", c_tag) || FindXyz(csv, "gt_", c_tag);
    has_refl = FindXyz(csv, "refl_", c_refl);
  }
  MeasurementColumns Flags() const {
    MeasurementColumns cols;
    cols.range_m = true;
    cols.t_s = c_t >= 0;
    cols.anchor_id = c_id >= 0;
    cols.rx_rssi_dbm = c_rx >= 0;
    cols.fp_rssi_dbm = c_fp >= 0;
    cols.range_std_m = c_std >= 0;
    cols.anchor_position = has_anchor && all;
    cols.los = c_los >= 0 || c_nlos >= 0;
    cols.condition = c_cond >= 0 && all;
    cols.true_range_m = c_true >= 0 && all;
    cols.tag_position = has_tag && all;
    cols.tag_yaw = c_yaw >= 0 && all;
    cols.reflection = has_refl && all;
    cols.p_los = c_p_los >= 0 && all;
    return cols;
  }
  // The highest column index a row read uses.
  int LastUsedColumn() const {
    int last = -1;
    for (int c : {c_range, c_t, c_id, c_rx, c_fp, c_std, c_los, c_nlos, c_cond, c_true, c_yaw, c_p_los}) {
      last = std::max(last, c);
    }
    for (int k = 0; k < 3; ++k) {
      if (has_anchor) last = std::max(last, c_anchor[k]);
      if (has_tag) last = std::max(last, c_tag[k]);
      if (has_refl) last = std::max(last, c_refl[k]);
    }
    return last;
  }
  // Parses the current record. Throws CsvRowError for a bad field.
  void ParseRow(const CsvReader& csv, Measurement* m, GroundTruth* g, double* p_los) const;

  int c_range, c_t, c_id, c_rx, c_fp, c_std, c_los, c_nlos, c_cond, c_true, c_yaw, c_p_los;
  int c_anchor[3], c_tag[3], c_refl[3];
  bool has_anchor, has_tag, has_refl;
  bool all;  // the scope is kAll: every column's flag is reported
};

void ColumnMap::ParseRow(const CsvReader& csv, Measurement* m_out, GroundTruth* g_out, double* p_los) const {
  Measurement& m = *m_out;
  GroundTruth& g = *g_out;
  m.range_m = csv.NumberIn(c_range, kMeasuredRange);
  if (c_t >= 0) m.t_s = csv.NumberIn(c_t, kTimeRange);
  if (c_id >= 0) {
    const long id = csv.Integer(c_id);
    if (id < 0 || id > kMaxAnchorId) csv.FailRow(c_id, "an anchor id in [0, 255]", "anchor_id out of range");
    m.anchor_id = static_cast<int>(id);
  }
  if (c_rx >= 0) m.rx_rssi_dbm = csv.NumberIn(c_rx, kPowerRange);
  if (c_fp >= 0) m.fp_rssi_dbm = csv.NumberIn(c_fp, kPowerRange);
  if (c_std >= 0) m.range_std_m = csv.NumberOrEmptyIn(c_std, kDistanceRange);
  if (has_anchor) m.p_WA = ReadXyz(csv, c_anchor);
  const int c_label = c_los >= 0 ? c_los : c_nlos;
  if (c_label >= 0) {
    const std::string_view field = csv.Field(c_label);
    // The two labels, as uwbsim writes them, without a number parse.
    if (field == "1" || field == "0") {
      const int label = field[0] - '0';
      g.los = c_los >= 0 ? label : 1 - label;
    } else if (!field.empty()) {
      const long label = csv.Integer(c_label);
      if (label != 0 && label != 1) csv.FailRow(c_label, "0 or 1", csv.header()[c_label] + " not 0 or 1");
      g.los = c_los >= 0 ? static_cast<int>(label) : static_cast<int>(1 - label);
    }
  }
  if (c_cond >= 0 && !csv.Field(c_cond).empty() && !ParseCondition(std::string(csv.Field(c_cond)), &g.condition)) {
    csv.FailRow(c_cond, "los, nlos_soft or nlos_hard", "unknown condition");
  }
  if (c_true >= 0) g.true_range_m = csv.NumberOrEmptyIn(c_true, kDistanceRange);
  if (has_tag) g.p_WT = ReadXyz(csv, c_tag);
  if (c_yaw >= 0) g.tag_yaw_rad = csv.NumberOrEmpty(c_yaw);
  if (has_refl) g.p_WReflection = ReadXyz(csv, c_refl);
  if (c_p_los >= 0) {
    *p_los = csv.Number(c_p_los);
    if (*p_los < 0.0 || *p_los > 1.0) csv.FailRow(c_p_los, "a probability in [0, 1]", "p_los out of range");
  }
  if (!all) {
    // Checked, but outside the scope: the row carries only what the scope keeps.
    const int los = g.los;
    g = GroundTruth{};
    g.los = los;
    m.p_WA = Measurement{}.p_WA;
    *p_los = kNaN;
  }
}

}  // namespace

MeasurementColumns ReadMeasurementCsvColumns(const std::string& path, MeasurementCsvScope scope) {
  CsvReader csv(path);
  return ColumnMap(csv, scope).Flags();
}

long ReadMeasurementCsvRows(const std::string& path, const MeasurementCsvCallbacks& callbacks,
                            MeasurementCsvScope scope, const InvalidRowOptions& invalid_rows, InvalidRowTally* tally) {
  CsvReader csv(path);
  const ColumnMap map(csv, scope);
  csv.SetLastUsedColumn(map.LastUsedColumn());
  if (callbacks.columns) callbacks.columns(map.Flags());
  InvalidRowTally local;
  InvalidRowTally& dropped = tally != nullptr ? *tally : local;
  long records = 0;
  long rows = 0;
  while (true) {
    Measurement m;
    GroundTruth g;
    double p_los = kNaN;
    bool counted = false;
    try {
      if (!csv.Next()) break;
      counted = true;
      ++records;
      map.ParseRow(csv, &m, &g, &p_los);
    } catch (const CsvRowError& e) {
      if (!invalid_rows.skip) throw;
      records += !counted;  // Next() refused the record (its field count) before it was counted
      dropped.Add(e, csv.line());
      continue;
    }
    callbacks.row(m, g, p_los);
    ++rows;
  }
  dropped.CheckWithin(invalid_rows, records, path);
  if (rows == 0) ThrowInputError(path, "no data rows after the header");
  return rows;
}

MeasurementLog ReadMeasurementCsv(const std::string& path, const InvalidRowOptions& invalid_rows,
                                  InvalidRowTally* tally) {
  MeasurementLog log;
  log.source = path;
  MeasurementCsvCallbacks callbacks;
  callbacks.columns = [&log](const MeasurementColumns& columns) { log.columns = columns; };
  callbacks.row = [&log](const Measurement& m, const GroundTruth& g, double p_los) {
    log.measurements.push_back(m);
    log.truth.push_back(g);
    if (log.columns.p_los) log.p_los.push_back(p_los);
  };
  ReadMeasurementCsvRows(path, callbacks, MeasurementCsvScope::kAll, invalid_rows, tally);
  return log;
}

namespace {

// The decimals each value is written with (and RoundAsMeasurementCsv rounds to).
constexpr int kTimeDecimals = 3;
constexpr int kRangeDecimals = 3;  // 1 mm, as LinkTrack reports
constexpr int kPowerDecimals = 1;  // 0.5 dB steps
constexpr int kStdDecimals = 4;
constexpr int kTrueRangeDecimals = 4;
constexpr int kAnchorDecimals = 3;
constexpr int kTagDecimals = 4;
constexpr int kYawDecimals = 4;
constexpr int kReflectionDecimals = 3;

}  // namespace

void AppendMeasurementRow(std::string* out, const Measurement& m, const GroundTruth& g) {
  const Eigen::Vector3d& refl = g.p_WReflection;
  std::string& s = *out;
  AppendFixed(&s, m.t_s, kTimeDecimals);
  s += ',';
  AppendInt(&s, m.anchor_id);
  s += ',';
  AppendFixed(&s, m.range_m, kRangeDecimals);
  s += ',';
  AppendFixed(&s, m.rx_rssi_dbm, kPowerDecimals);
  s += ',';
  AppendFixed(&s, m.fp_rssi_dbm, kPowerDecimals);
  s += ',';
  AppendFixed(&s, m.rssd_db(), kPowerDecimals);
  s += ',';
  AppendFixed(&s, m.range_std_m, kStdDecimals);
  s += ',';
  if (g.los >= 0) AppendInt(&s, g.los);
  s += ',';
  s += ConditionName(g.condition);
  s += ',';
  AppendFixed(&s, g.true_range_m, kTrueRangeDecimals);
  for (int k = 0; k < 3; ++k) {
    s += ',';
    AppendFixed(&s, m.p_WA[k], kAnchorDecimals);
  }
  for (int k = 0; k < 3; ++k) {
    s += ',';
    AppendFixed(&s, g.p_WT[k], kTagDecimals);
  }
  s += ',';
  AppendFixed(&s, g.tag_yaw_rad, kYawDecimals);
  for (int k = 0; k < 3; ++k) {
    s += ',';
    AppendFixed(&s, refl[k], kReflectionDecimals);
  }
}

void RoundAsMeasurementCsv(Measurement* m, GroundTruth* g, double* rssd_db) {
  if (rssd_db != nullptr) *rssd_db = RoundFixed(m->rssd_db(), kPowerDecimals);
  m->t_s = RoundFixed(m->t_s, kTimeDecimals);
  m->range_m = RoundFixed(m->range_m, kRangeDecimals);
  m->rx_rssi_dbm = RoundFixed(m->rx_rssi_dbm, kPowerDecimals);
  m->fp_rssi_dbm = RoundFixed(m->fp_rssi_dbm, kPowerDecimals);
  m->range_std_m = RoundFixed(m->range_std_m, kStdDecimals);
  g->true_range_m = RoundFixed(g->true_range_m, kTrueRangeDecimals);
  g->tag_yaw_rad = RoundFixed(g->tag_yaw_rad, kYawDecimals);
  for (int k = 0; k < 3; ++k) {
    m->p_WA[k] = RoundFixed(m->p_WA[k], kAnchorDecimals);
    g->p_WT[k] = RoundFixed(g->p_WT[k], kTagDecimals);
    g->p_WReflection[k] = RoundFixed(g->p_WReflection[k], kReflectionDecimals);
  }
}

std::string FormatMeasurementRow(const Measurement& m, const GroundTruth& g) {
  std::string s;
  AppendMeasurementRow(&s, m, g);
  return s;
}

MeasurementCsvWriter::MeasurementCsvWriter(const std::string& path, const std::vector<std::string>& extra_columns)
    : file_(path), extra_columns_(!extra_columns.empty()) {
  buffer_.reserve(1 << 16);
  buffer_ += kMeasurementCsvHeader;
  for (const std::string& name : extra_columns) buffer_ += "," + name;
  buffer_ += '\n';
}

void MeasurementCsvWriter::Write(const Measurement& m, const GroundTruth& truth,
                                 const std::function<void(std::string* out)>& append_extra) {
  UWB_CHECK_MSG(extra_columns_ == static_cast<bool>(append_extra), "extra fields given to a writer without extra "
                                                                   "columns, or none to one with them");
  AppendMeasurementRow(&buffer_, m, truth);
  if (extra_columns_) {
    buffer_ += ',';
    append_extra(&buffer_);
  }
  buffer_ += '\n';
  ++rows_;
  if (buffer_.size() > (1 << 16) - 256) Flush();
}

void MeasurementCsvWriter::Flush() {
  file_.Write(buffer_);
  buffer_.clear();
}

void MeasurementCsvWriter::Commit() {
  Flush();
  file_.Commit();
}

}  // namespace uwb::core
