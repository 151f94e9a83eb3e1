// libFuzzer target: the scene YAML loader (sim::ParseScene), with the built-in material library.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/scene.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<uwb::sim::Material> library = uwb::sim::LoadMaterialLibrary();
  const std::string text(reinterpret_cast<const char*>(data), size);
  return uwb::fuzz::RunOneInput([&] { uwb::sim::ParseScene(text, "fuzz.yaml", library); });
}
