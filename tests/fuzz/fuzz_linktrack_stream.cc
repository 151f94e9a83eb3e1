// libFuzzer target: the LinkTrack NodeFrame2 stream decoder (core::DecodeNodeFrame2Stream). It throws
// nothing; a finding is a crash, a sanitizer report, or a byte neither in a frame nor skipped.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "core/linktrack.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return uwb::fuzz::RunOneInput([&] {
    uwb::core::NodeFrame2StreamStats stats;
    uwb::core::DecodeNodeFrame2Stream(std::string_view(reinterpret_cast<const char*>(data), size), &stats);
    if (stats.bytes_total != static_cast<long>(size) || stats.bytes_in_frames + stats.bytes_skipped != stats.bytes_total) {
      std::fprintf(stderr, "finding: byte accounting broken: %s\n", stats.Summary().c_str());
      std::abort();
    }
  });
}
