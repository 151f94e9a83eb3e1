#include "core/csv.h"

#include <charconv>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/text.h"

namespace uwb::core {
namespace {

// Reads one line (without the trailing '\n' / '\r\n'). Returns false at EOF with nothing read.
bool ReadLine(std::FILE* file, std::string* line) {
  line->clear();
  char buffer[4096];
  bool any = false;
  while (std::fgets(buffer, sizeof(buffer), file) != nullptr) {
    any = true;
    line->append(buffer);
    if (!line->empty() && line->back() == '\n') break;
  }
  while (!line->empty() && (line->back() == '\n' || line->back() == '\r')) line->pop_back();
  return any;
}

void Split(std::string_view text, std::vector<std::string_view>* fields) {
  fields->clear();
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    if (comma == std::string_view::npos) {
      fields->push_back(text.substr(start));
      return;
    }
    fields->push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

CsvReader::CsvReader(std::string path) : path_(std::move(path)) {
  file_ = std::fopen(path_.c_str(), "rb");
  if (file_ == nullptr) ThrowInputError(path_, std::string("cannot open file: ") + std::strerror(errno));
  std::string header_line;
  if (!ReadLine(file_, &header_line)) ThrowInputError(path_, "file is empty, expected a CSV header line");
  line_ = 1;
  // Strip a UTF-8 byte-order mark, as spreadsheets write one.
  if (header_line.rfind("\xEF\xBB\xBF", 0) == 0) header_line.erase(0, 3);
  header_text_ = header_line;
  std::vector<std::string_view> names;
  Split(header_line, &names);
  for (std::string_view name : names) {
    header_.emplace_back(Trim(name));
    if (header_.back().empty()) ThrowInputError(path_ + ":1", "empty column name in the header");
    if (!index_.emplace(header_.back(), static_cast<int>(header_.size()) - 1).second) {
      ThrowInputError(path_ + ":1", "duplicate column '" + header_.back() + "' in the header");
    }
  }
}

CsvReader::~CsvReader() {
  if (file_ != nullptr) std::fclose(file_);
}

int CsvReader::ColumnIndex(std::string_view name) const {
  const auto it = index_.find(std::string(name));
  return it == index_.end() ? -1 : it->second;
}

bool CsvReader::Next() {
  while (ReadLine(file_, &line_text_)) {
    ++line_;
    if (Trim(line_text_).empty()) continue;
    Split(line_text_, &fields_);
    if (fields_.size() != header_.size()) {
      ThrowInputError(Where(), "expected " + std::to_string(header_.size()) + " fields as in the header, got " +
                                   std::to_string(fields_.size()));
    }
    return true;
  }
  return false;
}

std::string_view CsvReader::Field(int column) const {
  UWB_CHECK(column >= 0 && column < static_cast<int>(fields_.size()));
  return Trim(fields_[column]);
}

std::string CsvReader::Where() const { return path_ + ":" + std::to_string(line_); }

void CsvReader::Fail(int column, const std::string& expected) const {
  ThrowInputError(Where(), "column '" + header_[column] + "': expected " + expected + ", got '" +
                               std::string(Field(column)) + "'");
}

double CsvReader::Number(int column) const {
  double value = 0.0;
  if (!ParseFiniteDouble(Field(column), &value)) Fail(column, "a finite number");
  return value;
}

double CsvReader::NumberOrEmpty(int column) const {
  return Field(column).empty() ? std::nan("") : Number(column);
}

long CsvReader::Integer(int column) const {
  long value = 0;
  if (!ParseInteger(Field(column), &value)) Fail(column, "an integer");
  return value;
}

std::string CsvWithAppendedColumn(const std::string& path, const std::string& name, const std::vector<double>& values,
                                  int decimals) {
  CsvReader csv(path);
  if (csv.ColumnIndex(name) >= 0) {
    ThrowInputError(path + ":1", "already has a '" + name + "' column; use the file it was added to instead");
  }
  std::string out = csv.header_text() + "," + name + "\n";
  size_t row = 0;
  while (csv.Next()) {
    if (row >= values.size()) ThrowInputError(csv.Where(), "more rows than values for column '" + name + "'");
    out += csv.record();
    out += ',';
    AppendFixed(&out, values[row++], decimals);
    out += '\n';
  }
  if (row != values.size()) ThrowInputError(path, "fewer rows than values for column '" + name + "'");
  return out;
}

void AppendFixed(std::string* out, double value, int decimals) {
  if (std::isnan(value)) return;
  static constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
  const double scaled = decimals >= 0 && decimals <= 9 ? value * kPow10[decimals] : HUGE_VAL;
  if (!(std::abs(scaled) < 1e15)) {
    // Outside the fast path's range: exact shortest-round-trip formatting.
    char buffer[512];
    auto result = std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, decimals);
    UWB_CHECK(result.ec == std::errc());
    out->append(buffer, result.ptr - buffer);
    return;
  }
  // Fast path for the CSV writers (a third of generate's time went to to_chars): round to an integer
  // count of the last decimal and print its digits with the point inserted. Deterministic; a value
  // rounded to zero prints without a sign, so output never depends on the sign of a rounded-away value.
  const long long q = std::llround(scaled);
  unsigned long long u = q < 0 ? 0ULL - static_cast<unsigned long long>(q) : static_cast<unsigned long long>(q);
  char digits[32];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + u % 10);
    u /= 10;
  } while (u != 0 || n <= decimals);
  if (q < 0) out->push_back('-');
  for (int i = n - 1; i >= 0; --i) {
    out->push_back(digits[i]);
    if (i == decimals && decimals > 0) out->push_back('.');
  }
}

void AppendInt(std::string* out, long value) {
  char buffer[32];
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr - buffer);
}

}  // namespace uwb::core
