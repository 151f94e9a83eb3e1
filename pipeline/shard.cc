#include "pipeline/shard.h"

#include "core/error.h"
#include "core/text.h"

namespace uwb::pipeline {

std::string ShardSpec::ToString() const { return std::to_string(index) + "/" + std::to_string(count); }

ShardSpec ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  long k = 0, n = 0;
  if (slash == std::string::npos || !core::ParseInteger(std::string_view(text).substr(0, slash), &k) ||
      !core::ParseInteger(std::string_view(text).substr(slash + 1), &n) || k < 1 || n < 1 || k > n || n > 100000) {
    core::ThrowInputError("shard", "expected K/N with 1 <= K <= N (e.g. 2/3), got '" + text + "'");
  }
  ShardSpec s;
  s.index = static_cast<int>(k);
  s.count = static_cast<int>(n);
  return s;
}

}  // namespace uwb::pipeline
