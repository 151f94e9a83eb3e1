#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace uwb::core {

std::string InputError::WithoutNul(const std::string& text) {
  if (text.find('\0') == std::string::npos) return text;
  std::string out;
  for (char c : text) {
    if (c == '\0') {
      out += "\\x00";
    } else {
      out += c;
    }
  }
  return out;
}

void ThrowInputError(const std::string& where, const std::string& message) {
  throw InputError(where + ": " + message);
}

void CheckFailed(const char* file, int line, const char* condition, const std::string& message) {
  std::fprintf(stderr, "uwbsim: internal check failed at %s:%d: %s %s\n", file, line, condition, message.c_str());
  std::abort();
}

}  // namespace uwb::core
