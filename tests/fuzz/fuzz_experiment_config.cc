// libFuzzer target: the experiment config (io::ParseExperimentConfig).
#include <cstdint>
#include <string>

#include "io/experiment_config.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return uwb::fuzz::RunOneInput([&] { uwb::io::ParseExperimentConfig(text, "fuzz.yaml"); });
}
