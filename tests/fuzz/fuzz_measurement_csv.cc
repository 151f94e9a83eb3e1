// libFuzzer target: the measurement CSV reader (core::ReadMeasurementCsv), which takes a path.
#include <cstdint>

#include "core/measurement_csv.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = uwb::fuzz::InputFile(data, size, ".csv");
  return uwb::fuzz::RunOneInput([&] { uwb::core::ReadMeasurementCsv(path); });
}
