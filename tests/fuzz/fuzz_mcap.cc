// libFuzzer target: the MCAP reader (io::ParseMcap) on the bytes in memory. A finding is a crash, a sanitizer
// report, an exception other than core::InputError, or stats that disagree with what was returned.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "io/mcap.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return uwb::fuzz::RunOneInput([&] {
    const uwb::io::McapFile file = uwb::io::ParseMcap(data, size, "fuzz.mcap");
    const uwb::io::McapReadStats& stats = file.stats;
    if (stats.messages != static_cast<long>(file.messages.size()) || stats.truncated_tail_bytes > static_cast<long>(size) ||
        (stats.summary_used && !stats.summary_problem.empty())) {
      std::fprintf(stderr, "finding: stats disagree with the result: %s\n", stats.Summary().c_str());
      std::abort();
    }
  });
}
