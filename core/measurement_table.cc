#include "core/measurement_table.h"

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <initializer_list>

#include "core/csv.h"
#include "core/error.h"
#include "core/measurement_csv.h"
#include "core/text.h"

namespace uwb::core {

void* AllocateColumn(size_t bytes) {
  constexpr size_t kHuge = size_t{2} << 20;
  void* p = nullptr;
  if (bytes >= kHuge) {
    const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    p = std::aligned_alloc(kHuge, rounded);
    if (p != nullptr) madvise(p, rounded, MADV_HUGEPAGE);  // a hint: the kernel may decline it
  } else {
    p = std::malloc(bytes > 0 ? bytes : 1);
  }
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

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

enum class MeasurementTableBuilder::Field {
  kT, kAnchorId, kRange, kRx, kFp, kRssd, kStd, kLos, kCondition, kTrueRange,
  kAnchorX, kAnchorY, kAnchorZ, kTagX, kTagY, kTagZ, kYaw, kReflX, kReflY, kReflZ, kPLos
};

MeasurementTableBuilder::MeasurementTableBuilder(const MeasurementColumns& has, std::string source, size_t rows) {
  table_.source = std::move(source);
  const auto add = [&](bool present, const char* name, Field field, TableColumn::Type type) {
    if (!present) return;
    TableColumn c;
    c.name = name;
    c.type = type;
    c.real.reserve(type == TableColumn::Type::kReal ? rows : 0);
    c.integer.reserve(type == TableColumn::Type::kInteger ? rows : 0);
    c.condition.reserve(type == TableColumn::Type::kCondition ? rows : 0);
    table_.columns.push_back(std::move(c));
    fields_.push_back(field);
  };
  using T = TableColumn::Type;
  add(has.t_s, "t_s", Field::kT, T::kReal);
  add(has.anchor_id, "anchor_id", Field::kAnchorId, T::kInteger);
  add(true, "range_m", Field::kRange, T::kReal);
  add(has.rx_rssi_dbm, "rx_rssi_dbm", Field::kRx, T::kReal);
  add(has.fp_rssi_dbm, "fp_rssi_dbm", Field::kFp, T::kReal);
  add(has.rx_rssi_dbm && has.fp_rssi_dbm, "rssd_db", Field::kRssd, T::kReal);
  add(has.range_std_m, "range_std_m", Field::kStd, T::kReal);
  add(has.los, "los", Field::kLos, T::kInteger);  // -1 for unknown until Finish
  add(has.condition, "condition", Field::kCondition, T::kCondition);
  add(has.true_range_m, "true_range_m", Field::kTrueRange, T::kReal);
  add(has.anchor_position, "anchor_x", Field::kAnchorX, T::kReal);
  add(has.anchor_position, "anchor_y", Field::kAnchorY, T::kReal);
  add(has.anchor_position, "anchor_z", Field::kAnchorZ, T::kReal);
  add(has.tag_position, "tag_x", Field::kTagX, T::kReal);
  add(has.tag_position, "tag_y", Field::kTagY, T::kReal);
  add(has.tag_position, "tag_z", Field::kTagZ, T::kReal);
  add(has.tag_yaw, "tag_yaw", Field::kYaw, T::kReal);
  add(has.reflection, "refl_x", Field::kReflX, T::kReal);
  add(has.reflection, "refl_y", Field::kReflY, T::kReal);
  add(has.reflection, "refl_z", Field::kReflZ, T::kReal);
  add(has.p_los, "p_los", Field::kPLos, T::kReal);
}

void MeasurementTableBuilder::Add(const Measurement& m, const GroundTruth& g, double p_los, double rssd_db) {
  for (size_t k = 0; k < fields_.size(); ++k) {
    TableColumn& c = table_.columns[k];
    switch (fields_[k]) {
      case Field::kT: c.real.push_back(m.t_s); break;
      case Field::kAnchorId: c.integer.push_back(m.anchor_id); break;
      case Field::kRange: c.real.push_back(m.range_m); break;
      case Field::kRx: c.real.push_back(m.rx_rssi_dbm); break;
      case Field::kFp: c.real.push_back(m.fp_rssi_dbm); break;
      case Field::kRssd: c.real.push_back(std::isnan(rssd_db) ? m.rssd_db() : rssd_db); break;
      case Field::kStd: c.real.push_back(m.range_std_m); break;
      case Field::kLos: c.integer.push_back(g.los); break;
      case Field::kCondition: c.condition.push_back(static_cast<uint8_t>(g.condition)); break;
      case Field::kTrueRange: c.real.push_back(g.true_range_m); break;
      case Field::kAnchorX: c.real.push_back(m.p_WA.x()); break;
      case Field::kAnchorY: c.real.push_back(m.p_WA.y()); break;
      case Field::kAnchorZ: c.real.push_back(m.p_WA.z()); break;
      case Field::kTagX: c.real.push_back(g.p_WT.x()); break;
      case Field::kTagY: c.real.push_back(g.p_WT.y()); break;
      case Field::kTagZ: c.real.push_back(g.p_WT.z()); break;
      case Field::kYaw: c.real.push_back(g.tag_yaw_rad); break;
      case Field::kReflX: c.real.push_back(g.p_WReflection.x()); break;
      case Field::kReflY: c.real.push_back(g.p_WReflection.y()); break;
      case Field::kReflZ: c.real.push_back(g.p_WReflection.z()); break;
      case Field::kPLos: c.real.push_back(p_los); break;
    }
  }
  ++table_.rows;
}

MeasurementTable MeasurementTableBuilder::Finish() {
  for (size_t k = 0; k < fields_.size(); ++k) {
    TableColumn& c = table_.columns[k];
    if (fields_[k] != Field::kLos) continue;
    // As pandas reads a CSV label column with empty fields: float64, NaN for unknown.
    if (std::any_of(c.integer.begin(), c.integer.end(), [](int64_t v) { return v < 0; })) {
      c.type = TableColumn::Type::kReal;
      c.real.reserve(c.integer.size());
      for (int64_t v : c.integer) c.real.push_back(v >= 0 ? static_cast<double>(v) : kNaN);
      c.integer = {};
    }
  }
  MeasurementTable out = std::move(table_);
  table_ = MeasurementTable();
  fields_.clear();
  return out;
}

MeasurementTable ToMeasurementTable(const MeasurementLog& log) {
  MeasurementTableBuilder builder(log.columns, log.source, log.measurements.size());
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    builder.Add(log.measurements[i], log.truth[i], log.columns.p_los ? log.p_los[i] : kNaN);
  }
  return builder.Finish();
}

namespace {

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
                    "column '" + c.name + "': expected " + expected + ", got " + FormatG(got, 10));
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

bool IsMeasurementTableColumn(const std::string& name) {
  // The names FromMeasurementTable looks up below.
  static const char* const kNames[] = {
      "range_m", "t_s", "anchor_id", "rx_rssi_dbm", "fp_rssi_dbm", "range_std_m", "los", "nlos", "condition",
      "true_range_m", "gt_range_m", "tag_yaw", "p_los", "anchor_x", "anchor_y", "anchor_z", "tag_x", "tag_y",
      "tag_z", "gt_x", "gt_y", "gt_z", "refl_x", "refl_y", "refl_z"};
  for (const char* known : kNames) {
    if (name == known) return true;
  }
  return false;
}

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
      if (v < 0 || v > kMaxAnchorId) r.Fail(i, *id, "an anchor id in [0, 255]", v);  // as the CSV readers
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
