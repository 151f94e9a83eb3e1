// libFuzzer target: the model file (model::Classifier::Deserialize, what Classifier::Load runs on the bytes).
#include <cstdint>
#include <string>

#include "model/classifier.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  return uwb::fuzz::RunOneInput([&] { uwb::model::Classifier::Deserialize(bytes, "fuzz.model"); });
}
