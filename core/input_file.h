#pragma once
// Checks on a path given as an input file, before it is opened, and the bounded read of a config file.
#include <cstddef>
#include <string>

namespace uwb::core {

// Throws InputError "<path>: is a directory, expected a file" for a directory (opening one for reading
// succeeds, and the read then looks like an empty file), and "<path>: is not a regular file (a device, FIFO
// or socket), expected a file" for anything else that is not a regular file after symlinks are followed:
// reading /dev/zero, /dev/urandom or a pipe never ends. Does nothing for a path that cannot be stat'ed (a
// missing file): opening it reports that.
void ThrowIfNotRegularFile(const std::string& path);

// True when `path` is a regular file after symlinks are followed. For probes that peek at a file's first
// bytes (its format): opening a FIFO would block, reading a device tells nothing.
bool IsRegularFile(const std::string& path);

// The most bytes a YAML or JSON input (scene, recipe, experiment config, anchor layout, mounts file, LinkTrack
// sidecar, run metadata, baseline, job state) or a URDF may have: 64 MiB, over 1000x the largest we ship.
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{64} << 20;

// The bytes of a config file, read through ThrowIfNotRegularFile. Throws InputError "<path>: <missing>" when
// it cannot be opened and "<path>: larger than 64 MiB, the limit for a YAML, JSON or URDF input file" past
// kMaxConfigFileBytes (checked on the bytes read, so a file that grows meanwhile is still bounded).
std::string ReadConfigFile(const std::string& path, const std::string& missing = "cannot open the file");

}  // namespace uwb::core
