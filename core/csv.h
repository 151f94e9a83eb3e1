#pragma once
// A small strict reader for numeric CSV files with a header line, and number formatting for writers.
#include <cstdio>
#include <functional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/error.h"

namespace uwb::core {

// A record that fails a check of its own fields (a bad number, an out-of-range value, a wrong field
// count): the InputError, plus a short reason a skip summary counts rows by ("rx_rssi_dbm not finite",
// "empty field range_m", "tag_x out of range").
class CsvRowError : public InputError {
 public:
  CsvRowError(const std::string& what, std::string reason) : InputError(what), reason_(std::move(reason)) {}
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

// What a reader does with a record that fails a field check (CsvRowError). By default the first such
// record refuses the file; with `skip`, such records are dropped and counted, and the file is refused
// only when more than `max_fraction` of its records were dropped.
struct InvalidRowOptions {
  bool skip = false;
  double max_fraction = 0.01;

  bool IsValid(std::string* why) const;
};

// The records a read dropped, by reason (CsvRowError::reason), with the first line of each.
class InvalidRowTally {
 public:
  void Add(const CsvRowError& error, int line);
  long skipped() const { return static_cast<long>(lines_.size()); }
  // The dropped records' 1-based line numbers, in file order.
  const std::vector<int>& lines() const { return lines_; }
  // "skipped 3 invalid rows of 9155 in run.csv: 2 × rx_rssi_dbm not finite (first at line 118), 1 × empty
  // field range_m (first at line 4001)"; `records` counts every record read, dropped or not. Empty when
  // nothing was dropped.
  std::string Summary(long records, const std::string& path) const;
  // Throws InputError "<path>: 3 of 100 rows are invalid (3.0 %), more than max_invalid_fraction 0.01
  // allows; first: <the first error>" when the dropped share of `records` is above options.max_fraction.
  void CheckWithin(const InvalidRowOptions& options, long records, const std::string& path) const;

 private:
  struct Reason {
    std::string text;
    long count = 0;
    int first_line = 0;
  };
  std::vector<Reason> reasons_;  // in order of first appearance
  std::vector<int> lines_;
  std::string first_error_;
};

// The closed interval a column's values must lie in, and how messages print it ("[-1e5, 1e5] m").
struct ValueRange {
  double lo;
  double hi;
  const char* text;
};

// Reads a comma-separated file with a header row, one record per line (no quoting: every uwbsim and
// real log we read is plain numeric/word CSV). Errors are InputError naming "file:line" and the column.
// The file is read in 1 MiB blocks and records are views into the block: no allocation per line or per
// field (bench/README.md, "Training on millions of rows").
class CsvReader {
 public:
  // Opens `path` and reads the header. Throws InputError when it cannot be opened or has no header.
  explicit CsvReader(std::string path);
  ~CsvReader();
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  const std::vector<std::string>& header() const { return header_; }
  // The header line as read (BOM and line ending stripped, names untrimmed).
  const std::string& header_text() const { return header_text_; }
  // Index of a header column, or -1 when absent.
  int ColumnIndex(std::string_view name) const;

  // Splits records only up to column `last` (>= every column the caller reads), counting the rest of the
  // fields: the field-count check stays, the unused fields cost a byte count. Field(c) for c > last is
  // then invalid. -1 (the default) splits every field.
  void SetLastUsedColumn(int last) { last_used_ = last; }

  // Reads the rest of the file and returns how many records Next() would still give (non-blank lines),
  // without splitting or checking them. Next() then returns false.
  long CountRemainingRecords();

  // Advances to the next non-blank record. Returns false at end of file. Throws CsvRowError when the
  // record has a different number of fields than the header (the record is still current: the next call
  // goes on with the following line).
  bool Next();

  // Raw text of field `column` in the current record.
  std::string_view Field(int column) const;
  // Field as a finite double. Throws CsvRowError "file:line: column 'name': expected a finite number, got 'x'".
  double Number(int column) const;
  // Like Number, but an empty field gives NaN (for optional values). "nan"/"inf" text is still an error.
  double NumberOrEmpty(int column) const;
  // Number / NumberOrEmpty within `range`. Throws CsvRowError
  // "file:line: column 'name': expected a value in [-1e5, 1e5] m, got '1e308'".
  double NumberIn(int column, const ValueRange& range) const;
  double NumberOrEmptyIn(int column, const ValueRange& range) const;
  // Field as an integer. Throws CsvRowError when it is not one.
  long Integer(int column) const;
  // Throws CsvRowError "file:line: column 'name': expected <expected>, got '<field>'" counted under `reason`.
  [[noreturn]] void FailRow(int column, const std::string& expected, const std::string& reason) const;

  // The current record's text as read (without its line ending), every field untrimmed. Valid until the
  // next call to Next().
  std::string_view record() const { return record_; }
  // 1-based line number of the current record.
  int line() const { return line_; }
  const std::string& path() const { return path_; }
  // "file:line" of the current record, for messages.
  std::string Where() const;

 private:
  // The next line (without '\n' / "\r\n") as a view into buffer_; false at end of file.
  bool NextLine(std::string_view* line);

  std::string path_;
  int fd_ = -1;
  std::vector<char> buffer_;  // block being parsed: [begin_, end_) not consumed yet
  size_t begin_ = 0;
  size_t end_ = 0;
  bool eof_ = false;
  std::vector<std::string> header_;
  std::string header_text_;
  std::unordered_map<std::string, int> index_;
  std::string_view record_;
  std::vector<std::string_view> fields_;
  int line_ = 0;
  int last_used_ = -1;
};

// The CSV at `path` with the columns `names` appended: the header as CsvReader reads it (BOM stripped),
// then each non-blank record's text unchanged plus "," and the fields of the k-th kept record (0-based)
// from append_fields(k, out), which appends them comma-separated (no leading comma). Every column the file
// has is kept, known to uwbsim or not. The records on `dropped_lines` (1-based, ascending:
// InvalidRowTally::lines) are left out and take no fields. Throws InputError naming the column(s) when the
// file already has one of `names`, cannot be read, or its record count differs from `rows`.
std::string CsvWithAppendedColumns(const std::string& path, const std::vector<std::string>& names, size_t rows,
                                   const std::function<void(size_t row, std::string* out)>& append_fields,
                                   const std::vector<int>& dropped_lines = {});

// Appends `value` rounded to exactly `decimals` digits after the point (half away from zero; "-0.000"
// is written as "0.000"). Locale-independent. NaN is written as an empty field.
void AppendFixed(std::string* out, double value, int decimals);
// The value AppendFixed(value, decimals) prints, as a reader parses it back: the double nearest the printed
// decimal (NaN stays NaN, a value rounded to zero is +0). Lets a table built in memory equal its CSV.
double RoundFixed(double value, int decimals);
// Appends an integer.
void AppendInt(std::string* out, long value);
// Appends the shortest text that reads back as exactly `value` (a float32: "0.1", "-81.25", "1e-05").
// Locale-independent. NaN is written as an empty field.
void AppendShortestFloat(std::string* out, float value);

}  // namespace uwb::core
