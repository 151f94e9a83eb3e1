// libFuzzer target: the MCAP reader (io::ParseMcap) on the bytes in memory, then the bag as a measurement
// log (io::Ros2BagLogOf: the NodeFrame2 schema compiled from the bag's own text, CDR decoded by it, the
// pose, labels and /tf_static messages). A finding is a crash, a sanitizer report, an exception other than
// core::InputError, or stats that disagree with what was returned.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "io/mcap.h"
#include "io/ros2_bag.h"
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
    std::string note;
    const uwb::core::MeasurementLog log = uwb::io::Ros2BagLogOf(file, "fuzz.mcap", {}, &note);
    if (log.measurements.size() != log.truth.size() || log.measurements.empty()) {
      std::fprintf(stderr, "finding: a log of %zu rows with %zu truth rows\n", log.measurements.size(), log.truth.size());
      std::abort();
    }
  });
}
