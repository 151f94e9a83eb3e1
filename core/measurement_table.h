#pragma once
// A measurement log as named columns, the measurement CSV's (core/measurement_csv.h) kept in memory: what
// the Python module hands out as numpy arrays and takes back, without a file in between.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/measurement.h"

namespace uwb::core {

// The allocator of a table's columns: a buffer of 2 MiB or more is 2 MiB-aligned, rounded up to whole
// 2 MiB and marked for transparent huge pages (madvise MADV_HUGEPAGE), as numpy does for its own large
// arrays. A long run's table is tens of MB of fresh memory, and filling it a 4 KiB page fault at a time is
// a fifth of generating it in memory under a hypervisor (bench/README.md, "Python module"). Smaller
// buffers come from malloc as usual.
// ColumnAllocator's allocation; std::free releases it. Throws std::bad_alloc when memory is short.
void* AllocateColumn(size_t bytes);

template <typename T>
struct ColumnAllocator {
  using value_type = T;
  ColumnAllocator() = default;
  template <typename U>
  ColumnAllocator(const ColumnAllocator<U>&) {}  // NOLINT: allocators convert implicitly
  T* allocate(size_t n) { return static_cast<T*>(AllocateColumn(n * sizeof(T))); }
  void deallocate(T* p, size_t) { std::free(p); }
  template <typename U>
  bool operator==(const ColumnAllocator<U>&) const { return true; }
  template <typename U>
  bool operator!=(const ColumnAllocator<U>&) const { return false; }
};
template <typename T>
using ColumnVector = std::vector<T, ColumnAllocator<T>>;

// One column: float64 values (NaN for an empty field), int64 values, or a Condition code per row.
struct TableColumn {
  enum class Type { kReal, kInteger, kCondition };
  std::string name;
  Type type = Type::kReal;
  ColumnVector<double> real;        // kReal
  ColumnVector<int64_t> integer;    // kInteger
  ColumnVector<uint8_t> condition;  // kCondition: static_cast<uint8_t>(Condition), 0 (kUnknown) = empty field

  long size() const;
  // Row `row` as a number (a condition code for kCondition). Precondition: 0 <= row < size().
  double At(long row) const;
};

struct MeasurementTable {
  std::string source;  // where the rows came from, for messages
  long rows = 0;
  std::vector<TableColumn> columns;

  // The column named `name`, or nullptr.
  const TableColumn* Find(const std::string& name) const;
};

// The columns of `log` that the measurement CSV's schema has (kMeasurementCsvHeader), in its order and
// under its names, then p_los when the log has one: the columns a CSV of the log would hold. anchor_id is
// int64; los is int64 when every row is labelled and float64 (NaN unknown) otherwise, as pandas reads a CSV
// with empty fields; condition holds codes; rssd_db is rx_rssi_dbm - fp_rssi_dbm. A column the log does
// not have (MeasurementColumns) is left out.
MeasurementTable ToMeasurementTable(const MeasurementLog& log);

// Builds ToMeasurementTable's columns row by row, without a MeasurementLog in between (a generated run
// goes straight into columns).
class MeasurementTableBuilder {
 public:
  // The columns ToMeasurementTable gives for a log with `columns`; `rows` is a size hint.
  MeasurementTableBuilder(const MeasurementColumns& columns, std::string source, size_t rows = 0);
  // Appends one row. `p_los` is used only when columns.p_los; `rssd_db` replaces m.rssd_db() when given
  // (not NaN): the CSV's rounded rssd of the unrounded row (RoundAsMeasurementCsv).
  void Add(const Measurement& m, const GroundTruth& g, double p_los = kNaN, double rssd_db = kNaN);
  // The table; the builder is left empty.
  MeasurementTable Finish();

 private:
  enum class Field;
  MeasurementTable table_;
  std::vector<Field> fields_;  // per column of table_
};

// The log a table gives, read as ReadMeasurementCsv reads a file: the same column names and aliases (nlos
// for los, gt_range_m, gt_x/y/z), unknown columns ignored, an x/y/z set all or none, and the same checks:
// a value outside its range (core/measurement_csv.h), a NaN where a value is required, a label other than
// 0/1, a fractional anchor_id or a p_los outside [0, 1]. Throws InputError "<source>: row N: column 'c':
// expected ..., got ..." (rows 1-based), or naming the column when the columns differ in length, range_m
// is missing or the table has no rows.
MeasurementLog FromMeasurementTable(const MeasurementTable& table);

// True for a column name FromMeasurementTable reads (any other is ignored).
bool IsMeasurementTableColumn(const std::string& name);

}  // namespace uwb::core
