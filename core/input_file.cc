#include "core/input_file.h"

#include <sys/stat.h>

#include <fstream>

#include "core/error.h"

namespace uwb::core {

void ThrowIfNotRegularFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return;
  if (S_ISDIR(st.st_mode)) ThrowInputError(path, "is a directory, expected a file");
  ThrowInputError(path, "is not a regular file (a device, FIFO or socket), expected a file");
}

bool IsRegularFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string ReadConfigFile(const std::string& path, const std::string& missing) {
  ThrowIfNotRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowInputError(path, missing);
  std::string bytes;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    bytes.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > kMaxConfigFileBytes) {
      ThrowInputError(path, "larger than 64 MiB, the limit for a YAML, JSON or URDF input file");
    }
  }
  if (in.bad()) ThrowInputError(path, "read failed");
  return bytes;
}

}  // namespace uwb::core
