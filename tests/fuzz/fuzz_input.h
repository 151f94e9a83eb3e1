#pragma once
// Shared by the libFuzzer targets in tests/fuzz/: what counts as a finding, and inputs for readers that
// take a path.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

#include <unistd.h>

#include "core/error.h"

namespace uwb::fuzz {

// Runs `parse` on one input. core::InputError is the expected outcome for bad bytes; any other exception
// is a finding: it is printed and the process aborts, so libFuzzer saves the input. Crashes and sanitizer
// reports are findings on their own.
template <typename Parse>
int RunOneInput(Parse&& parse) {
  try {
    parse();
  } catch (const core::InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "finding: %s escaped the reader: %s\n", typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "finding: a non-std exception escaped the reader\n");
    std::abort();
  }
  return 0;
}

// Writes the input to this process's file "/tmp/uwb_fuzz_<pid><suffix>" (overwritten by each input) and
// returns its path, for the readers that take a path.
inline std::string InputFile(const std::uint8_t* data, std::size_t size, const char* suffix) {
  static const std::string path = "/tmp/uwb_fuzz_" + std::to_string(static_cast<long>(::getpid())) + suffix;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || std::fwrite(data, 1, size, f) != size || std::fclose(f) != 0) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

}  // namespace uwb::fuzz
