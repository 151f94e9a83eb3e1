#pragma once
// A small strict reader for numeric CSV files with a header line, and number formatting for writers.
#include <cstdio>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace uwb::core {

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

  // Advances to the next non-blank record. Returns false at end of file. Throws InputError when the
  // record has a different number of fields than the header.
  bool Next();

  // Raw text of field `column` in the current record.
  std::string_view Field(int column) const;
  // Field as a finite double. Throws InputError "file:line: column 'name': expected a finite number, got 'x'".
  double Number(int column) const;
  // Like Number, but an empty field gives NaN (for optional values). "nan"/"inf" text is still an error.
  double NumberOrEmpty(int column) const;
  // Field as an integer. Throws InputError when it is not one.
  long Integer(int column) const;

  // The current record's text as read (without its line ending), every field untrimmed. Valid until the
  // next call to Next().
  std::string_view record() const { return record_; }
  // 1-based line number of the current record.
  int line() const { return line_; }
  const std::string& path() const { return path_; }
  // "file:line" of the current record, for messages.
  std::string Where() const;

 private:
  [[noreturn]] void Fail(int column, const std::string& expected) const;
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

// The CSV at `path` with one numeric column `name` appended: the header as CsvReader reads it (BOM
// stripped), then each non-blank record's text unchanged plus ",<value>" (AppendFixed with
// `decimals`). Every column the file has is kept, known to uwbsim or not. Throws InputError when the file
// already has a column `name`, cannot be read, or its record count differs from values.size().
std::string CsvWithAppendedColumn(const std::string& path, const std::string& name, const std::vector<double>& values,
                                  int decimals);

// Appends `value` rounded to exactly `decimals` digits after the point (half away from zero; "-0.000"
// is written as "0.000"). Locale-independent. NaN is written as an empty field.
void AppendFixed(std::string* out, double value, int decimals);
// Appends an integer.
void AppendInt(std::string* out, long value);

}  // namespace uwb::core
