#pragma once
// Splitting and parsing short text values: comma lists in options and fields of small file formats.
// The one splitter of uwbsim (the CSV reader's field split is core/csv.h's own, for speed).
#include <string>
#include <string_view>
#include <vector>

namespace uwb::core {

// Splits `text` at every `separator`: "a,b,,c" -> {"a", "b", "", "c"}; "" -> {""}. No trimming.
std::vector<std::string> SplitList(std::string_view text, char separator = ',');

// Parses the whole of `text` as a finite double (no leading/trailing spaces; a leading '+' is allowed).
// Returns false (leaving *value untouched) otherwise, e.g. for "", "1.5x", "nan", "inf", "1e999".
bool ParseFiniteDouble(std::string_view text, double* value);

// Parses the whole of `text` as a base-10 integer that fits a long. Returns false otherwise.
bool ParseInteger(std::string_view text, long* value);

// The length (2..4) of the well-formed multi-byte UTF-8 sequence that starts at text[i], or 0 (an ASCII
// byte, a stray continuation byte, an overlong or truncated sequence).
size_t Utf8SequenceLength(std::string_view text, size_t i);

// Whether `text` is well-formed UTF-8 (ASCII included).
bool IsUtf8(std::string_view text);

// "a,b,c" from {"a", "b", "c"}.
std::string JoinList(const std::vector<std::string>& items, std::string_view separator = ",");

// "a, b or c" from {"a", "b", "c"} ("a or b", "a"): the choices an error message says it expected.
std::string JoinAlternatives(const std::vector<std::string>& items);

// `value` as printf's "%.<digits>g" prints it ("nan", "inf", "1e+06"): numbers in messages and key=value text.
std::string FormatG(double value, int digits);

}  // namespace uwb::core
