#pragma once
// The run sidecar `<out>.meta.json` that `uwbsim generate` writes beside its output, so that the tools
// downstream never have to guess what a run was: the scene, the anchor layout, the trajectory, the seed,
// every --set value, the parameters domain randomization drew, the robot and its tag link, and the tag-link height (the known tag height that 2-D
// localization needs). The CSV itself stays plain, so pandas.read_csv reads it as-is.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/sha256.h"

namespace uwb::io {

struct RunMetadata {
  std::string uwbsim_version;  // e.g. "0.1.0"
  std::string scene;           // the scene's name (its `name:` field), e.g. "office"
  std::string scene_source;    // how it was given: a built-in name, or the YAML path as given
  std::string layout;          // anchor layout name
  std::string trajectory;      // trajectory name
  unsigned long long seed = 0;
  double duration_s = 0.0;     // simulated seconds
  double rate_hz = 0.0;        // tick rate
  // The tick schedule: tick k (0 <= k < tick_count) was simulated at t0_s + k / rate_hz seconds, whether or
  // not any anchor was heard at it, so `localize` can count the ticks that left no row. Absent (nullopt) in
  // sidecars written before it existed: the schedule is then unknown, as for a real log.
  std::optional<long> tick_count;
  double t0_s = 0.0;           // time of the first tick, seconds (with tick_count)
  std::vector<std::pair<std::string, std::string>> sets;  // every --set key=value, in order
  std::string robot_urdf;      // "robots/diff_drive.urdf" for the built-in robot, else the path as given
  std::string tag_link;        // URDF link carrying the tag
  double tag_z_m = 0.0;        // height of the tag link above the floor, W, metres (constant on a ground robot)
  std::string data_format;     // "csv" or "linktrack"
  // Domain randomization (generate --randomize): whether it was on, and every parameter it drew, as the
  // channel / scene key it set and the value applied (before the run's own sets, which win). Empty when off.
  bool randomized = false;
  std::vector<std::pair<std::string, double>> randomization;
  // An operator walked with the robot (generate --escort). Absent in older sidecars: false.
  bool escort = false;
  // Stress knobs (generate --people, --anchor-error): how many of the scene's walking people were
  // simulated (its first N; -1 in older sidecars: all of them), and the survey error of the anchor positions
  // written in the data, metres (the simulation used the true ones; sim::SurveyedAnchors). Absent: -1, 0.
  int people = -1;
  double anchor_position_error_m = 0.0;
  // The data file as it was written, which the sidecar vouches for: its size and SHA-256 (JSON
  // "data_bytes", "data_sha256"). Set by whoever writes the sidecar after the data (generate,
  // SetRunMetadataFor). Absent (nullopt) in sidecars written before it existed and in the copy a bag
  // carries inside itself (written before the bag's last byte); resume and merge then redo or refuse the run.
  std::optional<core::FileDigest> data;
};

// "<data path>.meta.json".
std::string RunMetadataPath(const std::string& data_path);

// The sidecar's JSON text (deterministic: fixed key order, shortest round-trip numbers).
std::string FormatRunMetadata(const RunMetadata& meta);

// Writes FormatRunMetadata atomically. Throws core::InputError when the directory is not writable.
void WriteRunMetadata(const std::string& path, const RunMetadata& meta);

// Parses a sidecar. Throws core::InputError naming the file and the field for invalid JSON, another
// format or version, a missing field or one of the wrong type, or a non-finite number. `randomization`
// may be absent (sidecars written before it existed): not randomized. `tick_count` may be absent too
// (no tick schedule); when present it must be an integer >= 0, with a finite `t0_s` beside it.
RunMetadata ReadRunMetadata(const std::string& path);
// The same for sidecar text held in memory; `path` names it in errors.
RunMetadata ParseRunMetadata(const std::string& text, const std::string& path);

// Keeps a data file's sidecar true to it after `data_path` was (re)written by a command: writes `meta`
// as its sidecar, or, when there is none (the data came from a real log), removes a sidecar left there
// by an earlier run so it cannot describe the new data. Nothing for a device or pipe (/dev/null). The
// sidecar written records the digest of `data_path` as it is now (meta.data is replaced), never the one
// of the file `meta` was read from.
// Throws core::InputError when the sidecar cannot be written or removed.
void SetRunMetadataFor(const std::string& data_path, const std::optional<RunMetadata>& meta);

// True when `meta` records the data's digest and the file at `data_path` has exactly that size and SHA-256
// (a truncated, extended or altered file does not). False, never a throw, for a file that cannot be read.
bool DataMatchesRunMetadata(const RunMetadata& meta, const std::string& data_path);

// True when a sidecar can sit beside `path`: it does not exist yet or is a regular file (not a device,
// pipe or directory).
bool CanHaveRunMetadata(const std::string& path);

// The metadata of a data file: ReadRunMetadata(RunMetadataPath(data_path)) when that file exists; else,
// for a bag of ours (io::BagRunMetadataJson), the copy it carries inside; else nothing (real logs have
// none). Throws as ReadRunMetadata for a sidecar (or embedded copy) that exists but is bad.
std::optional<RunMetadata> ReadRunMetadataFor(const std::string& data_path);

}  // namespace uwb::io
