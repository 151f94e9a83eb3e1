#include "core/config_keys.h"

#include <algorithm>
#include <unordered_map>

#include "core/error.h"
#include "core/text.h"

namespace uwb::core {
namespace {

std::string Where(const std::string& source, int line) {
  return line > 0 ? source + ":" + std::to_string(line) : source;
}

}  // namespace

void RefuseUnknownKey(const std::string& source, const ConfigKey& key, const std::string& where,
                      const std::vector<std::string>& known) {
  if (std::find(known.begin(), known.end(), key.name) != known.end()) return;
  ThrowInputError(Where(source, key.line), "unknown key '" + key.name + "' in " + (where.empty() ? "the top level" : where) +
                                               "; expected one of: " + JoinList(known, ", "));
}

void RefuseDuplicateKeys(const std::string& source, const std::vector<ConfigKey>& keys) {
  std::unordered_map<std::string, int> first_line;
  for (const ConfigKey& key : keys) {
    const auto [it, inserted] = first_line.emplace(key.name, key.line);
    if (!inserted) {
      ThrowInputError(Where(source, key.line),
                      "duplicate key '" + key.name + "' (first at line " + std::to_string(it->second) + ")");
    }
  }
}

}  // namespace uwb::core
