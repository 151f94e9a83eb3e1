#pragma once
// Splitting a job list into N independent shards (`--shard K/N`), for `dataset` and, later, the
// experiment, stress and layout-check sweeps. Job i (0-based, in the job list's fixed order) belongs to
// shard (i mod N) + 1: round-robin, so every shard gets a similar mix of scenes, and the assignment
// depends only on i and N, never on the host or on timing.
#include <cstddef>
#include <string>

namespace uwb::pipeline {

struct ShardSpec {
  int index = 1;  // K, 1-based
  int count = 1;  // N; 1 = the whole job list (no sharding)

  bool whole() const { return count == 1; }
  // True when job `job` (0-based) belongs to this shard.
  bool Contains(size_t job) const { return static_cast<int>(job % static_cast<size_t>(count)) == index - 1; }
  // "K/N".
  std::string ToString() const;
};

// Parses "K/N" with 1 <= K <= N <= 100000. Throws core::InputError "shard: expected K/N with
// 1 <= K <= N, got '<text>'" (the CLI maps the field to --shard).
ShardSpec ParseShard(const std::string& text);

}  // namespace uwb::pipeline
