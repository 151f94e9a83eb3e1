// libFuzzer target: the planned-layout (--anchors FILE) and candidate-mounts (--mounts) files, both parsed
// against the built-in office scene (sim::ParseAnchorLayout, sim::ParseMounts).
#include <cstdint>
#include <string>

#include "sim/scene.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const uwb::sim::Scene office = uwb::sim::LoadScene("office");
  const std::string text(reinterpret_cast<const char*>(data), size);
  uwb::fuzz::RunOneInput([&] { uwb::sim::ParseAnchorLayout(text, "fuzz.yaml", office); });
  return uwb::fuzz::RunOneInput([&] { uwb::sim::ParseMounts(text, "fuzz.yaml", office); });
}
