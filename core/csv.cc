#include "core/csv.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/input_file.h"
#include "core/text.h"

namespace uwb::core {
namespace {

constexpr size_t kBlockBytes = size_t{1} << 20;

// Splits at commas. With last >= 0, only fields 0..last are stored and the rest are counted: *count is
// the number of fields either way.
void SplitUpTo(std::string_view text, int last, std::vector<std::string_view>* fields, size_t* count) {
  fields->clear();
  const char* p = text.data();
  const char* const end = p + text.size();
  for (int k = 0; k <= last; ++k) {
    const char* q = p;
    while (q != end && *q != ',') ++q;  // fields are a few bytes: a byte loop beats a memchr call
    fields->emplace_back(p, static_cast<size_t>(q - p));
    if (q == end) {
      *count = fields->size();
      return;
    }
    p = q + 1;
  }
  *count = fields->size() + 1 + static_cast<size_t>(std::count(p, end, ','));
}

void Split(std::string_view text, std::vector<std::string_view>* fields) {
  fields->clear();
  const char* p = text.data();
  const char* const end = p + text.size();
  while (true) {
    const char* comma = static_cast<const char*>(std::memchr(p, ',', static_cast<size_t>(end - p)));
    if (comma == nullptr) {
      fields->emplace_back(p, static_cast<size_t>(end - p));
      return;
    }
    fields->emplace_back(p, static_cast<size_t>(comma - p));
    p = comma + 1;
  }
}

// The decimals uwbsim and the real logs write ("-12.345"): at most 15 digits, no exponent. Such a value is
// mantissa / 10^k with both exact in a double, and IEEE division rounds that quotient correctly, so the
// result is bit-identical to std::from_chars (which stays the path for anything else), at a fraction of
// its cost. Returns false when the text is not of that form.
bool ParsePlainDecimal(std::string_view text, double* value) {
  static constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
  const char* p = text.data();
  const char* const end = p + text.size();
  bool negative = false;
  if (p != end && (*p == '-' || *p == '+')) negative = *p++ == '-';
  uint64_t mantissa = 0;
  int digits = 0;
  int decimals = 0;
  bool point = false;
  for (; p != end; ++p) {
    const char c = *p;
    if (c >= '0' && c <= '9') {
      mantissa = mantissa * 10 + static_cast<uint64_t>(c - '0');
      ++digits;
      decimals += point;
    } else if (c == '.' && !point) {
      point = true;
    } else {
      return false;
    }
  }
  if (digits == 0 || digits > 15) return false;
  const double v = static_cast<double>(mantissa) / kPow10[decimals];
  *value = negative ? -v : v;
  return true;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

CsvReader::CsvReader(std::string path) : path_(std::move(path)) {
  ThrowIfNotRegularFile(path_);
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) ThrowInputError(path_, std::string("cannot open file: ") + std::strerror(errno));
  buffer_.resize(kBlockBytes);
  std::string_view first;
  if (!NextLine(&first)) ThrowInputError(path_, "file is empty, expected a CSV header line");
  std::string header_line(first);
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
  if (fd_ >= 0) ::close(fd_);
}

int CsvReader::ColumnIndex(std::string_view name) const {
  const auto it = index_.find(std::string(name));
  return it == index_.end() ? -1 : it->second;
}

bool CsvReader::NextLine(std::string_view* line) {
  while (true) {
    const char* start = buffer_.data() + begin_;
    const char* nl = static_cast<const char*>(std::memchr(start, '\n', end_ - begin_));
    if (nl != nullptr || (eof_ && begin_ < end_)) {
      const size_t length = nl != nullptr ? static_cast<size_t>(nl - start) : end_ - begin_;
      begin_ += length + (nl != nullptr ? 1 : 0);
      std::string_view text(start, length);
      while (!text.empty() && text.back() == '\r') text.remove_suffix(1);
      *line = text;
      return true;
    }
    if (eof_) return false;
    // Keep the partial line, move it to the front, and fill the rest (growing for a line longer than a block).
    const size_t kept = end_ - begin_;
    if (begin_ > 0 && kept > 0) std::memmove(buffer_.data(), buffer_.data() + begin_, kept);
    begin_ = 0;
    end_ = kept;
    if (buffer_.size() - end_ < kBlockBytes / 2) buffer_.resize(buffer_.size() * 2);
    // read(2) straight into the block: stdio would copy every byte once more.
    ssize_t n = 0;
    do {
      n = ::read(fd_, buffer_.data() + end_, buffer_.size() - end_);
    } while (n < 0 && errno == EINTR);
    if (n < 0) ThrowInputError(path_, std::string("read error: ") + std::strerror(errno));
    if (n == 0) eof_ = true;
    end_ += static_cast<size_t>(n);
  }
}

long CsvReader::CountRemainingRecords() {
  long n = 0;
  std::string_view text;
  while (NextLine(&text)) {
    ++line_;
    n += !Trim(text).empty();
  }
  return n;
}

bool CsvReader::Next() {
  std::string_view text;
  while (NextLine(&text)) {
    ++line_;
    if (Trim(text).empty()) continue;
    record_ = text;
    size_t count = 0;
    if (last_used_ >= 0) {
      SplitUpTo(text, last_used_, &fields_, &count);
    } else {
      Split(text, &fields_);
      count = fields_.size();
    }
    if (count != header_.size()) {
      throw CsvRowError(Where() + ": expected " + std::to_string(header_.size()) + " fields as in the header, got " +
                            std::to_string(count),
                        "wrong field count");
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

void CsvReader::FailRow(int column, const std::string& expected, const std::string& reason) const {
  throw CsvRowError(Where() + ": column '" + header_[column] + "': expected " + expected + ", got '" +
                        std::string(Field(column)) + "'",
                    reason);
}

namespace {

// Why a field is not a usable number, as skip summaries count it.
std::string NotANumberReason(std::string_view text, const std::string& name) {
  if (text.empty()) return "empty field " + name;
  if (text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  const bool parsed_whole = end == text.data() + text.size() && ec == std::errc();
  return name + (parsed_whole || ec == std::errc::result_out_of_range ? " not finite" : " not a number");
}

}  // namespace

double CsvReader::Number(int column) const {
  double value = 0.0;
  const std::string_view text = Field(column);
  if (ParsePlainDecimal(text, &value)) return value;
  if (!ParseFiniteDouble(text, &value)) FailRow(column, "a finite number", NotANumberReason(text, header_[column]));
  return value;
}

double CsvReader::NumberOrEmpty(int column) const {
  return Field(column).empty() ? std::nan("") : Number(column);
}

double CsvReader::NumberIn(int column, const ValueRange& range) const {
  const double value = Number(column);
  if (value < range.lo || value > range.hi) {
    FailRow(column, std::string("a value in ") + range.text, header_[column] + " out of range");
  }
  return value;
}

double CsvReader::NumberOrEmptyIn(int column, const ValueRange& range) const {
  return Field(column).empty() ? std::nan("") : NumberIn(column, range);
}

long CsvReader::Integer(int column) const {
  long value = 0;
  if (!ParseInteger(Field(column), &value)) FailRow(column, "an integer", header_[column] + " not an integer");
  return value;
}

bool InvalidRowOptions::IsValid(std::string* why) const {
  if (!(max_fraction >= 0.0 && max_fraction <= 1.0)) {
    if (why != nullptr) *why = "max_invalid_fraction: expected a share in [0, 1]";
    return false;
  }
  return true;
}

void InvalidRowTally::Add(const CsvRowError& error, int line) {
  if (lines_.empty()) first_error_ = error.what();
  lines_.push_back(line);
  for (Reason& r : reasons_) {
    if (r.text == error.reason()) {
      ++r.count;
      return;
    }
  }
  reasons_.push_back(Reason{error.reason(), 1, line});
}

std::string InvalidRowTally::Summary(long records, const std::string& path) const {
  if (lines_.empty()) return "";
  std::string s = "skipped " + std::to_string(skipped()) + " invalid row" + (skipped() == 1 ? "" : "s") + " of " +
                  std::to_string(records) + " in " + path + ":";
  for (size_t i = 0; i < reasons_.size(); ++i) {
    s += (i ? ", " : " ") + std::to_string(reasons_[i].count) + " \u00d7 " + reasons_[i].text + " (first at line " +
         std::to_string(reasons_[i].first_line) + ")";
  }
  return s;
}

void InvalidRowTally::CheckWithin(const InvalidRowOptions& options, long records, const std::string& path) const {
  if (records <= 0 || static_cast<double>(skipped()) <= options.max_fraction * static_cast<double>(records)) return;
  char share[64];
  std::snprintf(share, sizeof share, "%.1f %%", 100.0 * static_cast<double>(skipped()) / static_cast<double>(records));
  char limit[32];
  std::snprintf(limit, sizeof limit, "%g", options.max_fraction);
  ThrowInputError(path, std::to_string(skipped()) + " of " + std::to_string(records) + " rows are invalid (" + share +
                            "), more than max_invalid_fraction " + limit + " allows; first: " + first_error_);
}

std::string CsvWithAppendedColumns(const std::string& path, const std::vector<std::string>& names, size_t rows,
                                   const std::function<void(size_t row, std::string* out)>& append_fields,
                                   const std::vector<int>& dropped_lines) {
  UWB_CHECK(!names.empty());
  CsvReader csv(path);
  std::string header = csv.header_text();
  for (const std::string& name : names) {
    if (csv.ColumnIndex(name) >= 0) {
      ThrowInputError(path + ":1", "already has a '" + name + "' column; use the file it was added to instead");
    }
    header += "," + name;
  }
  const std::string columns = names.size() == 1 ? "column '" + names[0] + "'" : "columns " + JoinList(names, ", ");
  std::string out = header + "\n";
  size_t row = 0;
  auto next_dropped = dropped_lines.begin();
  auto dropped = [&] {
    while (next_dropped != dropped_lines.end() && *next_dropped < csv.line()) ++next_dropped;
    return next_dropped != dropped_lines.end() && *next_dropped == csv.line();
  };
  while (true) {
    try {
      if (!csv.Next()) break;
    } catch (const CsvRowError&) {
      if (dropped()) continue;  // a record of the wrong field count the reader dropped
      throw;
    }
    if (dropped()) continue;
    if (row >= rows) ThrowInputError(csv.Where(), "more rows than values for " + columns);
    out += csv.record();
    out += ',';
    append_fields(row++, &out);
    out += '\n';
  }
  if (row != rows) ThrowInputError(path, "fewer rows than values for " + columns);
  return out;
}

namespace {

constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};

// value * 10^decimals, or HUGE_VAL where AppendFixed's fast path does not apply.
double ScaledForFixed(double value, int decimals) {
  return decimals >= 0 && decimals <= 9 ? value * kPow10[decimals] : HUGE_VAL;
}

}  // namespace

double RoundFixed(double value, int decimals) {
  if (std::isnan(value)) return value;
  const double scaled = ScaledForFixed(value, decimals);
  if (std::abs(scaled) < 1e15) {
    // q and 10^d are exact doubles, and IEEE division rounds correctly: the double nearest q / 10^d, which
    // is what strtod gives for the digits AppendFixed prints.
    return static_cast<double>(std::llround(scaled)) / kPow10[decimals];
  }
  std::string text;
  AppendFixed(&text, value, decimals);
  return std::strtod(text.c_str(), nullptr);
}

void AppendFixed(std::string* out, double value, int decimals) {
  if (std::isnan(value)) return;
  const double scaled = ScaledForFixed(value, decimals);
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

void AppendShortestFloat(std::string* out, float value) {
  if (std::isnan(value)) return;
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);  // shortest exact round trip
  UWB_CHECK(result.ec == std::errc());
  out->append(buffer, result.ptr - buffer);
}

}  // namespace uwb::core
