#include "io/linktrack_log.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>

#include "core/config_keys.h"
#include "core/error.h"
#include "core/input_file.h"

namespace uwb::io {

using core::ThrowInputError;
using core::WriteFileAtomically;
using core::kNodeFrame2MaxNodes;
using core::LinkTrackRole;
using core::NodeFrame2Node;

namespace {

// Shortest text that reads back as the same double (std::to_chars), for the sidecar.
std::string FormatDouble(double v) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, result.ptr);
  // Keep it a YAML float so that "2" is not read back as an int by a strict reader.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

std::string LinkTrackAnchorsPath(const std::string& frames_path) { return frames_path + ".anchors.yaml"; }

namespace {

std::string WhereMark(const std::string& path, const YAML::Mark& mark) {
  return mark.line >= 0 ? path + ":" + std::to_string(mark.line + 1) : path;
}

std::string Where(const std::string& path, const YAML::Node& node) { return WhereMark(path, node.Mark()); }

}  // namespace

std::vector<Anchor> ReadLinkTrackAnchors(const std::string& yaml_path) {
  core::ThrowIfDirectory(yaml_path);  // yaml-cpp would fail reading it with a stream error
  YAML::Node loaded;
  try {
    loaded = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    ThrowInputError(yaml_path, "cannot open LinkTrack anchor sidecar");
  } catch (const YAML::Exception& e) {
    ThrowInputError(WhereMark(yaml_path, e.mark), "invalid YAML: " + e.msg);
  }
  const YAML::Node& root = loaded;  // const: lookups never insert keys
  std::vector<Anchor> anchors;
  std::set<int> ids;
  try {
    if (!root.IsMap()) ThrowInputError(yaml_path, "expected a map with key 'anchors'");
    core::RefuseDuplicateKeysIn(yaml_path, root);
    core::RefuseUnknownKeysIn(yaml_path, root, "", {"format", "version", "frame", "anchors"});
    if (const YAML::Node format = root["format"]; format && format.as<std::string>() != "uwbsim-linktrack-anchors") {
      ThrowInputError(Where(yaml_path, format), "format: expected 'uwbsim-linktrack-anchors', got '" +
                                                    format.as<std::string>() + "'");
    }
    if (const YAML::Node version = root["version"]; version && version.as<int>() != 1) {
      ThrowInputError(Where(yaml_path, version), "version: expected 1, got " + version.as<std::string>());
    }
    const YAML::Node list = root["anchors"];
    if (!list || !list.IsSequence()) ThrowInputError(yaml_path, "anchors: expected a list of {id, p_WA}");
    for (const YAML::Node& entry : list) {
      const std::string where = Where(yaml_path, entry);
      if (!entry.IsMap()) ThrowInputError(where, "anchors: expected a map {id, p_WA}");
      core::RefuseUnknownKeysIn(yaml_path, entry, "anchors[" + std::to_string(anchors.size()) + "]", {"id", "p_WA"});
      const YAML::Node id = entry["id"];
      const YAML::Node p = entry["p_WA"];
      if (!id) ThrowInputError(where, "anchors: id: missing");
      if (!p || !p.IsSequence() || p.size() != 3) ThrowInputError(where, "anchors: p_WA: expected [x, y, z] in metres");
      Anchor a;
      a.id = id.as<int>();
      if (a.id < 0 || a.id > 255) {
        ThrowInputError(where, "anchors: id: expected 0..255 (a LinkTrack node id), got " + std::to_string(a.id));
      }
      if (!ids.insert(a.id).second) ThrowInputError(where, "anchors: id: duplicate id " + std::to_string(a.id));
      for (int k = 0; k < 3; ++k) {
        a.p_WA[k] = p[k].as<double>();
        if (!std::isfinite(a.p_WA[k])) ThrowInputError(where, "anchors: p_WA: expected finite numbers");
      }
      anchors.push_back(a);
    }
  } catch (const YAML::Exception& e) {
    // Type conversions (a word where a number belongs) land here.
    ThrowInputError(WhereMark(yaml_path, e.mark), "bad value: " + e.msg);
  }
  return anchors;
}

void WriteLinkTrackAnchors(const std::string& yaml_path, const std::vector<Anchor>& anchors) {
  std::vector<Anchor> sorted = anchors;
  std::sort(sorted.begin(), sorted.end(), [](const Anchor& a, const Anchor& b) { return a.id < b.id; });
  std::string s =
      "# Anchor positions for a LinkTrack NodeFrame2 log (frames do not carry them).\n"
      "# p_WA: anchor position in the world frame W (x forward, y left, z up), metres.\n"
      "format: uwbsim-linktrack-anchors\n"
      "version: 1\n"
      "frame: W\n";
  if (sorted.empty()) {
    s += "anchors: []\n";
  } else {
    s += "anchors:\n";
    for (const Anchor& a : sorted) {
      s += "  - {id: " + std::to_string(a.id) + ", p_WA: [" + FormatDouble(a.p_WA.x()) + ", " +
           FormatDouble(a.p_WA.y()) + ", " + FormatDouble(a.p_WA.z()) + "]}\n";
    }
  }
  WriteFileAtomically(yaml_path, s);
}

// ---- Rows -----------------------------------------------------------------------------------------

MeasurementLog NodeFramesToLog(const std::vector<NodeFrame2>& frames, const std::vector<Anchor>& anchors,
                               const std::string& source) {
  std::map<int, Eigen::Vector3d> p_WA;
  for (const Anchor& a : anchors) p_WA[a.id] = a.p_WA;
  MeasurementLog log;
  log.source = source;
  log.columns.t_s = true;
  log.columns.anchor_id = true;
  log.columns.range_m = true;
  log.columns.rx_rssi_dbm = true;
  log.columns.fp_rssi_dbm = true;
  bool all_positions = !anchors.empty();
  // system_time is a u32 of milliseconds: it wraps after 49.7 days. A backward step of more than half
  // the range is a wrap, anything smaller is the clock going back and is kept as is.
  long long wraps = 0;
  std::uint32_t previous = 0;
  bool first = true;
  for (const NodeFrame2& f : frames) {
    if (!first && f.system_time_ms < previous && previous - f.system_time_ms > 0x80000000u) ++wraps;
    first = false;
    previous = f.system_time_ms;
    const double t_s = static_cast<double>(wraps * 0x100000000LL + f.system_time_ms) / 1000.0;
    for (const NodeFrame2Node& n : f.nodes) {
      Measurement m;
      m.t_s = t_s;
      m.anchor_id = n.id;
      m.range_m = n.dis_m;
      m.rx_rssi_dbm = n.rx_rssi_dbm;
      m.fp_rssi_dbm = n.fp_rssi_dbm;
      if (const auto it = p_WA.find(n.id); it != p_WA.end()) {
        m.p_WA = it->second;
      } else {
        all_positions = false;
      }
      log.measurements.push_back(m);
      log.truth.emplace_back();
    }
  }
  log.columns.anchor_position = all_positions && !log.measurements.empty();
  return log;
}

MeasurementLog ReadLinkTrackLog(const std::string& path, NodeFrame2StreamStats* stats) {
  NodeFrame2StreamStats local;
  const std::vector<NodeFrame2> frames = ReadNodeFrame2File(path, &local);
  if (local.bytes_total == 0) ThrowInputError(path, "empty file, expected LinkTrack NodeFrame2 frames");
  std::vector<Anchor> anchors;
  const std::string sidecar = LinkTrackAnchorsPath(path);
  if (std::FILE* probe = std::fopen(sidecar.c_str(), "rb"); probe != nullptr) {
    std::fclose(probe);
    anchors = ReadLinkTrackAnchors(sidecar);
  }
  if (stats != nullptr) *stats = local;
  MeasurementLog log = NodeFramesToLog(frames, anchors, path);
  if (log.measurements.empty()) {
    ThrowInputError(path, "no intact NodeFrame2 frame with a range (" + local.Summary() + "), expected at least one");
  }
  return log;
}

// ---- Writer ---------------------------------------------------------------------------------------

LinkTrackWriter::LinkTrackWriter(const std::string& path, const LinkTrackWriterOptions& options)
    : options_(options), file_(path), sidecar_path_(LinkTrackAnchorsPath(path)) {}

void LinkTrackWriter::SetAnchors(const std::vector<Anchor>& anchors) {
  explicit_anchors_.clear();
  for (const Anchor& a : anchors) {
    if (a.id < 0 || a.id > 255) {
      ThrowInputError(file_.final_path(), "anchor id: expected 0..255 for LinkTrack output, got " + std::to_string(a.id));
    }
    explicit_anchors_[a.id] = a.p_WA;
  }
}

void LinkTrackWriter::WriteTick(double t_s, const Eigen::Vector3d& p_WT_reported, const std::vector<Measurement>& measurements) {
  if (!std::isfinite(t_s) || t_s < 0.0) {
    ThrowInputError(file_.final_path(), "t_s: expected a finite time >= 0 s, got " + std::to_string(t_s));
  }
  if (measurements.size() > kNodeFrame2MaxNodes) {
    ThrowInputError(file_.final_path(), "a NodeFrame2 frame holds at most 255 anchors, got " +
                                            std::to_string(measurements.size()));
  }
  // The module's clocks are u32 milliseconds; fmod keeps the wrap the reader undoes.
  const auto time_ms = static_cast<std::uint32_t>(std::fmod(std::round(t_s * 1000.0), 4294967296.0));
  NodeFrame2 f;
  f.role = static_cast<std::uint8_t>(LinkTrackRole::kTag);
  f.id = options_.tag_id;
  f.system_time_ms = time_ms;
  f.local_time_ms = time_ms;
  f.voltage_v = options_.voltage_v;
  f.pos_3d_m = p_WT_reported.unaryExpr([](double v) { return std::isnan(v) ? 0.0 : v; });
  f.quaternion = {1.0f, 0.0f, 0.0f, 0.0f};
  for (const Measurement& m : measurements) {
    if (m.anchor_id < 0 || m.anchor_id > 255) {
      ThrowInputError(file_.final_path(), "anchor_id: expected 0..255 for LinkTrack output, got " +
                                              std::to_string(m.anchor_id));
    }
    if (!std::isfinite(m.range_m)) continue;  // not heard
    NodeFrame2Node n;
    n.role = static_cast<std::uint8_t>(LinkTrackRole::kAnchor);
    n.id = static_cast<std::uint8_t>(m.anchor_id);
    n.dis_m = m.range_m;
    n.fp_rssi_dbm = m.fp_rssi_dbm;
    n.rx_rssi_dbm = m.rx_rssi_dbm;
    n.system_time_ms = time_ms;
    f.nodes.push_back(n);
    if (m.p_WA.allFinite()) seen_anchors_.emplace(m.anchor_id, m.p_WA);
  }
  file_.Write(EncodeNodeFrame2(f));
  ++frames_;
  nodes_ += static_cast<long>(f.nodes.size());
}

void LinkTrackWriter::Commit() {
  file_.Commit();
  if (!options_.write_sidecar) return;
  std::map<int, Eigen::Vector3d> all = seen_anchors_;
  for (const auto& [id, p] : explicit_anchors_) all[id] = p;
  std::vector<Anchor> anchors;
  for (const auto& [id, p] : all) anchors.push_back(Anchor{id, p});
  WriteLinkTrackAnchors(sidecar_path_, anchors);
}

}  // namespace uwb::io
