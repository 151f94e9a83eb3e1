// libFuzzer target: the LinkTrack log's anchors sidecar (io::ReadLinkTrackAnchors), which takes a path.
#include <cstdint>

#include "io/linktrack_log.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = uwb::fuzz::InputFile(data, size, ".anchors.yaml");
  return uwb::fuzz::RunOneInput([&] { uwb::io::ReadLinkTrackAnchors(path); });
}
