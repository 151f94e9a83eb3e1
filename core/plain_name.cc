#include "core/plain_name.h"

namespace uwb::core {

bool IsPlainName(std::string_view name) {
  if (name.empty() || name.size() > kMaxPlainNameLength || name.front() == '.') return false;
  for (const char c : name) {
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                       c == '-' || c == '.';
    if (!plain) return false;
  }
  return true;
}

std::string PlainNameProblem(std::string_view name) {
  if (IsPlainName(name)) return "";
  const std::string got = name.size() > kMaxPlainNameLength ? std::to_string(name.size()) + " characters"
                                                             : "'" + std::string(name) + "'";
  return "expected a plain name (letters, digits, '_', '-' and '.', not starting with '.', at most " +
         std::to_string(kMaxPlainNameLength) + " characters; it names files), got " + got;
}

}  // namespace uwb::core
