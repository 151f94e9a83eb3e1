#include "io/run_metadata.h"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/measurement_csv.h"
#include "io/ros2_bag.h"

namespace uwb::io {
namespace {

constexpr const char* kFormat = "uwbsim-run-metadata";
constexpr int kVersion = 1;

using Json = nlohmann::ordered_json;

[[noreturn]] void Bad(const std::string& path, const std::string& field, const std::string& expected) {
  core::ThrowInputError(path, "field '" + field + "': expected " + expected);
}

const Json& Field(const Json& j, const std::string& path, const std::string& key) {
  const auto it = j.find(key);
  if (it == j.end()) Bad(path, key, "to be present (missing required field)");
  return *it;
}

std::string String(const Json& j, const std::string& path, const std::string& key) {
  const Json& v = Field(j, path, key);
  if (!v.is_string()) Bad(path, key, "a string");
  return v.get<std::string>();
}

double Number(const Json& j, const std::string& path, const std::string& key) {
  const Json& v = Field(j, path, key);
  if (!v.is_number() || !std::isfinite(v.get<double>())) Bad(path, key, "a finite number");
  return v.get<double>();
}

}  // namespace

std::string RunMetadataPath(const std::string& data_path) { return data_path + ".meta.json"; }

std::string FormatRunMetadata(const RunMetadata& m) {
  Json sets = Json::array();
  for (const auto& [key, value] : m.sets) sets.push_back(Json{{"key", key}, {"value", value}});
  Json j = {{"format", kFormat},
                  {"version", kVersion},
                  {"uwbsim_version", m.uwbsim_version},
                  {"scene", m.scene},
                  {"scene_source", m.scene_source},
                  {"layout", m.layout},
                  {"trajectory", m.trajectory},
                  {"seed", m.seed},
                  {"duration_s", m.duration_s},
                  {"rate_hz", m.rate_hz}};
  if (m.tick_count) {
    j["t0_s"] = m.t0_s;
    j["tick_count"] = *m.tick_count;
  }
  j["sets"] = sets;
  j["robot_urdf"] = m.robot_urdf;
  j["tag_link"] = m.tag_link;
  j["tag_z_m"] = m.tag_z_m;
  j["data_format"] = m.data_format;
  Json draws = Json::array();
  for (const auto& [key, value] : m.randomization) draws.push_back(Json{{"key", key}, {"value", value}});
  j["randomization"] = Json{{"enabled", m.randomized}, {"draws", draws}};
  j["escort"] = m.escort;
  j["people"] = m.people;
  j["anchor_position_error_m"] = m.anchor_position_error_m;
  if (m.data) {
    j["data_bytes"] = m.data->bytes;
    j["data_sha256"] = m.data->sha256;
  }
  return j.dump(2) + "\n";
}

void WriteRunMetadata(const std::string& path, const RunMetadata& meta) {
  core::WriteFileAtomically(path, FormatRunMetadata(meta));
}

RunMetadata ReadRunMetadata(const std::string& path) {
  const std::string text = core::ReadConfigFile(path, "cannot open the run metadata sidecar");
  return ParseRunMetadata(text, path);
}

RunMetadata ParseRunMetadata(const std::string& text, const std::string& path) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    core::ThrowInputError(path, std::string("expected JSON run metadata: ") + e.what());
  }
  if (!j.is_object()) core::ThrowInputError(path, "expected a JSON object of run metadata");
  if (String(j, path, "format") != kFormat) Bad(path, "format", std::string("'") + kFormat + "'");
  const Json& version = Field(j, path, "version");
  if (!version.is_number_integer() || version.get<long>() != kVersion) Bad(path, "version", "1");
  RunMetadata m;
  m.uwbsim_version = String(j, path, "uwbsim_version");
  m.scene = String(j, path, "scene");
  m.scene_source = String(j, path, "scene_source");
  m.layout = String(j, path, "layout");
  m.trajectory = String(j, path, "trajectory");
  const Json& seed = Field(j, path, "seed");
  if (!seed.is_number_unsigned()) Bad(path, "seed", "an unsigned integer");
  m.seed = seed.get<unsigned long long>();
  m.duration_s = Number(j, path, "duration_s");
  m.rate_hz = Number(j, path, "rate_hz");
  const auto ticks = j.find("tick_count");
  if (ticks != j.end()) {
    if (!ticks->is_number_integer() || ticks->get<long long>() < 0) Bad(path, "tick_count", "an integer >= 0");
    m.tick_count = ticks->get<long>();
    m.t0_s = Number(j, path, "t0_s");
  }
  const Json& sets = Field(j, path, "sets");
  if (!sets.is_array()) Bad(path, "sets", "an array of {key, value}");
  for (size_t i = 0; i < sets.size(); ++i) {
    const std::string where = "sets[" + std::to_string(i) + "]";
    if (!sets[i].is_object()) Bad(path, where, "an object {key, value}");
    m.sets.emplace_back(String(sets[i], path + ": " + where, "key"), String(sets[i], path + ": " + where, "value"));
  }
  m.robot_urdf = String(j, path, "robot_urdf");
  m.tag_link = String(j, path, "tag_link");
  m.tag_z_m = Number(j, path, "tag_z_m");
  if (!(m.tag_z_m >= core::kCoordinateRange.lo && m.tag_z_m <= core::kCoordinateRange.hi)) {
    Bad(path, "tag_z_m", std::string("a height in ") + core::kCoordinateRange.text);
  }
  m.data_format = String(j, path, "data_format");
  const auto r = j.find("randomization");
  if (r != j.end()) {
    if (!r->is_object()) Bad(path, "randomization", "an object {enabled, draws}");
    const Json& enabled = Field(*r, path + ": randomization", "enabled");
    if (!enabled.is_boolean()) Bad(path, "randomization.enabled", "true or false");
    m.randomized = enabled.get<bool>();
    const Json& draws = Field(*r, path + ": randomization", "draws");
    if (!draws.is_array()) Bad(path, "randomization.draws", "an array of {key, value}");
    for (size_t i = 0; i < draws.size(); ++i) {
      const std::string where = path + ": randomization.draws[" + std::to_string(i) + "]";
      if (!draws[i].is_object()) Bad(path, "randomization.draws[" + std::to_string(i) + "]", "an object {key, value}");
      m.randomization.emplace_back(String(draws[i], where, "key"), Number(draws[i], where, "value"));
    }
  }
  const auto escort = j.find("escort");
  if (escort != j.end()) {
    if (!escort->is_boolean()) Bad(path, "escort", "true or false");
    m.escort = escort->get<bool>();
  }
  const auto people = j.find("people");
  if (people != j.end()) {
    if (!people->is_number_integer() || people->get<long>() < -1) Bad(path, "people", "an integer >= -1");
    m.people = people->get<int>();
  }
  if (j.contains("anchor_position_error_m")) {
    m.anchor_position_error_m = Number(j, path, "anchor_position_error_m");
    if (m.anchor_position_error_m < 0.0) Bad(path, "anchor_position_error_m", "a distance >= 0 m");
  }
  if (j.contains("data_bytes") || j.contains("data_sha256")) {
    const Json& bytes = Field(j, path, "data_bytes");
    if (!bytes.is_number_unsigned()) Bad(path, "data_bytes", "the data file's size, an unsigned integer");
    const std::string sha256 = String(j, path, "data_sha256");
    if (!core::IsSha256Hex(sha256)) Bad(path, "data_sha256", "64 lowercase hex digits (the data file's SHA-256)");
    m.data = core::FileDigest{bytes.get<uint64_t>(), sha256};
  }
  return m;
}

bool DataMatchesRunMetadata(const RunMetadata& meta, const std::string& data_path) {
  if (!meta.data) return false;
  struct stat st {};
  if (::stat(data_path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) ||
      static_cast<uint64_t>(st.st_size) != meta.data->bytes) {
    return false;  // the size first: a truncated file is found without reading it
  }
  try {
    return core::DigestFile(data_path) == *meta.data;
  } catch (const core::InputError&) {
    return false;
  }
}

bool CanHaveRunMetadata(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode);
}

void SetRunMetadataFor(const std::string& data_path, const std::optional<RunMetadata>& meta) {
  if (!CanHaveRunMetadata(data_path)) return;
  const std::string path = RunMetadataPath(data_path);
  if (meta) {
    RunMetadata vouched = *meta;
    vouched.data = core::DigestFile(data_path);
    WriteRunMetadata(path, vouched);
    return;
  }
  if (std::remove(path.c_str()) != 0 && errno != ENOENT) {
    core::ThrowInputError(path, std::string("cannot remove the stale run metadata: ") + std::strerror(errno));
  }
}

std::optional<RunMetadata> ReadRunMetadataFor(const std::string& data_path) {
  const std::string path = RunMetadataPath(data_path);
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) return ReadRunMetadata(path);
  if (!IsMcapFile(data_path)) return std::nullopt;
  // A bag of ours carries its metadata inside, so it still describes itself when moved without the sidecar.
  const std::optional<std::string> json = BagRunMetadataJson(data_path);
  if (!json) return std::nullopt;
  return ParseRunMetadata(*json, data_path + ": metadata uwbsim.run_metadata_json");
}

}  // namespace uwb::io
