// libFuzzer target: the dataset recipe (io::ParseRecipe).
#include <cstdint>
#include <string>

#include "io/recipe.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return uwb::fuzz::RunOneInput([&] { uwb::io::ParseRecipe(text, "fuzz.yaml", "."); });
}
