#include "core/measurement_table.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <initializer_list>

#include "core/csv.h"
#include "core/error.h"
#include "core/measurement_csv.h"

namespace uwb::core {

long TableColumn::size() const {
  switch (type) {
    case Type::kReal: return static_cast<long>(real.size());
    case Type::kInteger: return static_cast<long>(integer.size());
    case Type::kCondition: return static_cast<long>(condition.size());
  }
  return 0;
}

double TableColumn::At(long row) const {
  switch (type) {
    case Type::kReal: return real[row];
    case Type::kInteger: return static_cast<double>(integer[row]);
    case Type::kCondition: return condition[row];
  }
  return kNaN;
}

const TableColumn* MeasurementTable::Find(const std::string& name) const {
  for (const TableColumn& c : columns) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

namespace {

using RealOf = std::function<double(size_t)>;

void AddReal(MeasurementTable* t, const std::string& name, size_t rows, const RealOf& value) {
  TableColumn c;
  c.name = name;
  c.real.resize(rows);
  for (size_t i = 0; i < rows; ++i) c.real[i] = value(i);
  t->columns.push_back(std::move(c));
}

void AddXyz(MeasurementTable* t, const std::string& prefix, size_t rows,
            const std::function<const Eigen::Vector3d&(size_t)>& p) {
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) AddReal(t, prefix + axes[k], rows, [&](size_t i) { return p(i)[k]; });
}

}  // namespace

MeasurementTable ToMeasurementTable(const MeasurementLog& log) {
  const MeasurementColumns& has = log.columns;
  const std::vector<Measurement>& m = log.measurements;
  const std::vector<GroundTruth>& g = log.truth;
  const size_t n = m.size();
  MeasurementTable t;
  t.source = log.source;
  t.rows = static_cast<long>(n);
  if (has.t_s) AddReal(&t, "t_s", n, [&](size_t i) { return m[i].t_s; });
  if (has.anchor_id) {
    TableColumn c;
    c.name = "anchor_id";
    c.type = TableColumn::Type::kInteger;
    c.integer.resize(n);
    for (size_t i = 0; i < n; ++i) c.integer[i] = m[i].anchor_id;
    t.columns.push_back(std::move(c));
  }
  AddReal(&t, "range_m", n, [&](size_t i) { return m[i].range_m; });
  if (has.rx_rssi_dbm) AddReal(&t, "rx_rssi_dbm", n, [&](size_t i) { return m[i].rx_rssi_dbm; });
  if (has.fp_rssi_dbm) AddReal(&t, "fp_rssi_dbm", n, [&](size_t i) { return m[i].fp_rssi_dbm; });
  if (has.rx_rssi_dbm && has.fp_rssi_dbm) AddReal(&t, "rssd_db", n, [&](size_t i) { return m[i].rssd_db(); });
  if (has.range_std_m) AddReal(&t, "range_std_m", n, [&](size_t i) { return m[i].range_std_m; });
  if (has.los) {
    bool all = true;
    for (const GroundTruth& truth : g) all = all && truth.los >= 0;
    if (all) {
      TableColumn c;
      c.name = "los";
      c.type = TableColumn::Type::kInteger;
      c.integer.resize(n);
      for (size_t i = 0; i < n; ++i) c.integer[i] = g[i].los;
      t.columns.push_back(std::move(c));
    } else {
      AddReal(&t, "los", n, [&](size_t i) { return g[i].los >= 0 ? static_cast<double>(g[i].los) : kNaN; });
    }
  }
  if (has.condition) {
    TableColumn c;
    c.name = "condition";
    c.type = TableColumn::Type::kCondition;
    c.condition.resize(n);
    for (size_t i = 0; i < n; ++i) c.condition[i] = static_cast<uint8_t>(g[i].condition);
    t.columns.push_back(std::move(c));
  }
  if (has.true_range_m) AddReal(&t, "true_range_m", n, [&](size_t i) { return g[i].true_range_m; });
  if (has.anchor_position) AddXyz(&t, "anchor_", n, [&](size_t i) -> const Eigen::Vector3d& { return m[i].p_WA; });
  if (has.tag_position) AddXyz(&t, "tag_", n, [&](size_t i) -> const Eigen::Vector3d& { return g[i].p_WT; });
  if (has.tag_yaw) AddReal(&t, "tag_yaw", n, [&](size_t i) { return g[i].tag_yaw_rad; });
  if (has.reflection) {
    AddXyz(&t, "refl_", n, [&](size_t i) -> const Eigen::Vector3d& { return g[i].p_WReflection; });
  }
  if (has.p_los) AddReal(&t, "p_los", n, [&](size_t i) { return log.p_los[i]; });
  return t;
}

namespace {

std::string FormatValue(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

// The checks ReadMeasurementCsv makes on a field, on a table's values.
class TableReader {
 public:
  explicit TableReader(const MeasurementTable& table) : table_(table) {}

  const TableColumn* Column(std::initializer_list<const char*> names) const {
    for (const char* name : names) {
      if (const TableColumn* c = table_.Find(name)) return c;
    }
    return nullptr;
  }
  // All three of prefix x/y/z, or none (nullptr in xyz).
  bool Xyz(const std::string& prefix, const TableColumn* xyz[3]) const {
    const char* axes[3] = {"x", "y", "z"};
    int found = 0;
    for (int k = 0; k < 3; ++k) found += (xyz[k] = table_.Find(prefix + axes[k])) != nullptr;
    if (found != 0 && found != 3) {
      ThrowInputError(table_.source, "columns " + prefix + "x/y/z: expected all three or none");
    }
    return found == 3;
  }

  [[noreturn]] void Fail(long row, const TableColumn& c, const std::string& expected, double got) const {
    ThrowInputError(table_.source + ": row " + std::to_string(row + 1),
                    "column '" + c.name + "': expected " + expected + ", got " + FormatValue(got));
  }
  // A required value: finite and within `range`.
  double In(long row, const TableColumn& c, const ValueRange& range) const {
    const double v = c.At(row);
    if (!std::isfinite(v)) Fail(row, c, "a finite number", v);
    if (v < range.lo || v > range.hi) Fail(row, c, std::string("a value in ") + range.text, v);
    return v;
  }
  // NaN (an empty field) or a value within `range`.
  double OrEmptyIn(long row, const TableColumn& c, const ValueRange& range) const {
    return std::isnan(c.At(row)) ? kNaN : In(row, c, range);
  }
  double OrEmpty(long row, const TableColumn& c) const {
    const double v = c.At(row);
    if (std::isinf(v)) Fail(row, c, "a finite number", v);
    return v;
  }
  Eigen::Vector3d XyzAt(long row, const TableColumn* const xyz[3]) const {
    return {OrEmptyIn(row, *xyz[0], kCoordinateRange), OrEmptyIn(row, *xyz[1], kCoordinateRange),
            OrEmptyIn(row, *xyz[2], kCoordinateRange)};
  }

 private:
  const MeasurementTable& table_;
};

}  // namespace

MeasurementLog FromMeasurementTable(const MeasurementTable& table) {
  const TableReader r(table);
  for (const TableColumn& c : table.columns) {
    if (c.size() != table.rows) {
      ThrowInputError(table.source, "column '" + c.name + "' has " + std::to_string(c.size()) +
                                        " rows, expected " + std::to_string(table.rows) + " as the others");
    }
  }
  const TableColumn* range = r.Column({"range_m"});
  if (range == nullptr) ThrowInputError(table.source, "missing required column 'range_m'");
  if (table.rows == 0) ThrowInputError(table.source, "no data rows");
  const TableColumn* t = r.Column({"t_s"});
  const TableColumn* id = r.Column({"anchor_id"});
  const TableColumn* rx = r.Column({"rx_rssi_dbm"});
  const TableColumn* fp = r.Column({"fp_rssi_dbm"});
  const TableColumn* sd = r.Column({"range_std_m"});
  const TableColumn* los = r.Column({"los"});
  const TableColumn* nlos = los != nullptr ? nullptr : r.Column({"nlos"});
  const TableColumn* cond = r.Column({"condition"});
  const TableColumn* true_range = r.Column({"true_range_m", "gt_range_m"});
  const TableColumn* yaw = r.Column({"tag_yaw"});
  const TableColumn* p_los = r.Column({"p_los"});
  const TableColumn *anchor[3], *tag[3], *refl[3];
  const bool has_anchor = r.Xyz("anchor_", anchor);
  const bool has_tag = r.Xyz("tag_", tag) || r.Xyz("gt_", tag);
  const bool has_refl = r.Xyz("refl_", refl);

  MeasurementLog log;
  log.source = table.source;
  MeasurementColumns& has = log.columns;
  has.range_m = true;
  has.t_s = t != nullptr;
  has.anchor_id = id != nullptr;
  has.rx_rssi_dbm = rx != nullptr;
  has.fp_rssi_dbm = fp != nullptr;
  has.range_std_m = sd != nullptr;
  has.anchor_position = has_anchor;
  has.los = los != nullptr || nlos != nullptr;
  has.condition = cond != nullptr;
  has.true_range_m = true_range != nullptr;
  has.tag_position = has_tag;
  has.tag_yaw = yaw != nullptr;
  has.reflection = has_refl;
  has.p_los = p_los != nullptr;
  const size_t n = static_cast<size_t>(table.rows);
  log.measurements.resize(n);
  log.truth.resize(n);
  if (has.p_los) log.p_los.resize(n);
  for (long i = 0; i < table.rows; ++i) {
    Measurement& m = log.measurements[i];
    GroundTruth& g = log.truth[i];
    m.range_m = r.In(i, *range, kMeasuredRange);
    if (t != nullptr) m.t_s = r.In(i, *t, kTimeRange);
    if (id != nullptr) {
      const double v = id->At(i);
      if (!(std::isfinite(v) && v == std::floor(v) && std::abs(v) < 2e9)) r.Fail(i, *id, "an integer", v);
      m.anchor_id = static_cast<int>(v);
    }
    if (rx != nullptr) m.rx_rssi_dbm = r.In(i, *rx, kPowerRange);
    if (fp != nullptr) m.fp_rssi_dbm = r.In(i, *fp, kPowerRange);
    if (sd != nullptr) m.range_std_m = r.OrEmptyIn(i, *sd, kDistanceRange);
    if (has_anchor) m.p_WA = r.XyzAt(i, anchor);
    if (const TableColumn* label = los != nullptr ? los : nlos) {
      const double v = label->At(i);
      if (!std::isnan(v)) {
        if (v != 0.0 && v != 1.0) r.Fail(i, *label, "0 or 1", v);
        g.los = los != nullptr ? static_cast<int>(v) : 1 - static_cast<int>(v);
      }
    }
    if (cond != nullptr) {
      const double v = cond->At(i);
      if (!(v >= 0.0 && v <= static_cast<double>(Condition::kNlosHard) && v == std::floor(v))) {
        r.Fail(i, *cond, "los, nlos_soft or nlos_hard", v);
      }
      g.condition = static_cast<Condition>(static_cast<int>(v));
    }
    if (true_range != nullptr) g.true_range_m = r.OrEmptyIn(i, *true_range, kDistanceRange);
    if (has_tag) g.p_WT = r.XyzAt(i, tag);
    if (yaw != nullptr) g.tag_yaw_rad = r.OrEmpty(i, *yaw);
    if (has_refl) g.p_WReflection = r.XyzAt(i, refl);
    if (p_los != nullptr) {
      const double v = p_los->At(i);
      if (!(v >= 0.0 && v <= 1.0)) r.Fail(i, *p_los, "a probability in [0, 1]", v);
      log.p_los[i] = v;
    }
  }
  return log;
}

}  // namespace uwb::core
