#include "core/linktrack.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

#include "core/error.h"

namespace uwb::core {
namespace {

// Byte offsets inside the fixed part, from the spec's table.
constexpr std::size_t kOffLength = 2;
constexpr std::size_t kOffNodeCount = kNodeFrame2FixedBytes - 1;  // 118

std::uint8_t Byte(std::string_view bytes, std::size_t i) { return static_cast<std::uint8_t>(bytes[i]); }

// Round x·scale to the nearest integer and saturate it to [lo, hi]. NaN maps to 0. Clamping before the
// cast keeps huge values from overflowing the integer conversion (undefined behaviour).
long long Quantize(double x, double scale, long long lo, long long hi) {
  const double v = std::round(x * scale);
  if (std::isnan(v)) return 0;
  if (v <= static_cast<double>(lo)) return lo;
  if (v >= static_cast<double>(hi)) return hi;
  return static_cast<long long>(v);
}

class ByteWriter {
 public:
  explicit ByteWriter(std::string* out) : out_(out) {}
  void U8(std::uint32_t v) { out_->push_back(static_cast<char>(v & 0xFFu)); }
  void U16(std::uint32_t v) {
    U8(v);
    U8(v >> 8);
  }
  void U24(std::uint32_t v) {
    U16(v);
    U8(v >> 16);
  }
  void U32(std::uint32_t v) {
    U16(v);
    U16(v >> 16);
  }
  void Int24(long long v) { U24(static_cast<std::uint32_t>(v) & 0xFFFFFFu); }
  void Int16(long long v) { U16(static_cast<std::uint32_t>(v) & 0xFFFFu); }
  void F32(float f) {
    std::uint32_t u = 0;
    std::memcpy(&u, &f, sizeof u);
    U32(u);
  }
  template <std::size_t N>
  void Raw(const std::array<std::uint8_t, N>& a) {
    for (std::uint8_t b : a) U8(b);
  }

 private:
  std::string* out_;
};

// Reads from a buffer whose length the caller has already validated.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::size_t pos) : bytes_(bytes), pos_(pos) {}
  std::uint32_t U8() { return Byte(bytes_, pos_++); }
  std::uint32_t U16() {
    const std::uint32_t lo = U8();
    return lo | (U8() << 8);
  }
  std::uint32_t U24() {
    const std::uint32_t lo = U16();
    return lo | (U8() << 16);
  }
  std::uint32_t U32() {
    const std::uint32_t lo = U16();
    return lo | (U16() << 16);
  }
  // Two's complement, sign-extended without shifting into the sign bit.
  long Int24() {
    const std::uint32_t u = U24();
    return (u & 0x800000u) != 0 ? static_cast<long>(u) - 0x1000000L : static_cast<long>(u);
  }
  long Int16() {
    const std::uint32_t u = U16();
    return (u & 0x8000u) != 0 ? static_cast<long>(u) - 0x10000L : static_cast<long>(u);
  }
  float F32() {
    const std::uint32_t u = U32();
    float f = 0.0f;
    std::memcpy(&f, &u, sizeof f);
    return f;
  }
  template <std::size_t N>
  void Raw(std::array<std::uint8_t, N>* a) {
    for (std::uint8_t& b : *a) b = static_cast<std::uint8_t>(U8());
  }
  std::size_t pos() const { return pos_; }

 private:
  std::string_view bytes_;
  std::size_t pos_;
};

std::uint8_t Checksum(std::string_view bytes) {
  unsigned sum = 0;
  for (char c : bytes) sum += static_cast<std::uint8_t>(c);
  return static_cast<std::uint8_t>(sum & 0xFFu);
}

std::size_t FrameLengthFor(std::size_t node_count) {
  return kNodeFrame2FixedBytes + kNodeFrame2NodeBytes * node_count + 1;
}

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

// ---- One frame ------------------------------------------------------------------------------------

std::string EncodeNodeFrame2(const NodeFrame2& f) {
  if (f.nodes.size() > kNodeFrame2MaxNodes) {
    ThrowInputError("LinkTrack NodeFrame2", "valid_node_count: expected at most 255 nodes, got " +
                                                std::to_string(f.nodes.size()));
  }
  const std::size_t length = FrameLengthFor(f.nodes.size());
  std::string out;
  out.reserve(length);
  ByteWriter w(&out);
  w.U8(kNodeFrame2Header0);
  w.U8(kNodeFrame2Header1);
  w.U16(static_cast<std::uint32_t>(length));
  w.U8(f.role);
  w.U8(f.id);
  w.U32(f.system_time_ms);
  for (int k = 0; k < 3; ++k) w.U8(static_cast<std::uint32_t>(Quantize(f.eop_3d_m[k], 100.0, 0, 255)));
  for (int k = 0; k < 3; ++k) w.Int24(Quantize(f.pos_3d_m[k], 1000.0, -0x800000, 0x7FFFFF));
  for (int k = 0; k < 3; ++k) w.Int24(Quantize(f.vel_3d_mps[k], 10000.0, -0x800000, 0x7FFFFF));
  w.Raw(f.reserved_after_vel);
  for (float v : f.imu_gyro_3d) w.F32(v);
  for (float v : f.imu_acc_3d) w.F32(v);
  w.Raw(f.reserved_after_acc);
  for (int k = 0; k < 3; ++k) w.Int16(Quantize(f.angle_3d_deg[k], 100.0, -0x8000, 0x7FFF));
  for (float v : f.quaternion) w.F32(v);
  w.Raw(f.reserved_after_quaternion);
  w.U32(f.local_time_ms);
  w.Raw(f.reserved_after_local_time);
  w.U16(static_cast<std::uint32_t>(Quantize(f.voltage_v, 1000.0, 0, 0xFFFF)));
  w.U8(static_cast<std::uint32_t>(f.nodes.size()));
  for (const NodeFrame2Node& n : f.nodes) {
    w.U8(n.role);
    w.U8(n.id);
    w.Int24(Quantize(n.dis_m, 1000.0, -0x800000, 0x7FFFFF));
    // The wire stores -2·dBm as a u8: 0 .. 255 is 0 .. -127.5 dBm. NaN would quantize to 0 (= 0 dBm,
    // the strongest possible power); the floor is the honest value for a power nobody measured.
    w.U8(std::isnan(n.fp_rssi_dbm) ? 255u : static_cast<std::uint32_t>(Quantize(n.fp_rssi_dbm, -2.0, 0, 255)));
    w.U8(std::isnan(n.rx_rssi_dbm) ? 255u : static_cast<std::uint32_t>(Quantize(n.rx_rssi_dbm, -2.0, 0, 255)));
    w.U32(n.system_time_ms);
    w.Raw(n.reserved);
  }
  w.U8(Checksum(out));
  UWB_CHECK(out.size() == length);
  return out;
}

const char* NodeFrame2StatusName(NodeFrame2Status status) {
  switch (status) {
    case NodeFrame2Status::kOk: return "ok";
    case NodeFrame2Status::kBadHeader: return "bad header";
    case NodeFrame2Status::kBadLength: return "bad length";
    case NodeFrame2Status::kTruncated: return "truncated";
    case NodeFrame2Status::kBadChecksum: return "bad checksum";
  }
  return "unknown";
}

NodeFrame2Status DecodeNodeFrame2(std::string_view bytes, NodeFrame2* frame, std::size_t* frame_length) {
  const std::size_t size = bytes.size();
  // Header bytes that are present must match, even when the rest is missing.
  if (size >= 1 && Byte(bytes, 0) != kNodeFrame2Header0) return NodeFrame2Status::kBadHeader;
  if (size >= 2 && Byte(bytes, 1) != kNodeFrame2Header1) return NodeFrame2Status::kBadHeader;
  if (size < kOffLength + 2) return NodeFrame2Status::kTruncated;
  const std::size_t length = Byte(bytes, kOffLength) | (static_cast<std::size_t>(Byte(bytes, kOffLength + 1)) << 8);
  if (length < kNodeFrame2MinBytes || length > kNodeFrame2MaxBytes ||
      (length - kNodeFrame2MinBytes) % kNodeFrame2NodeBytes != 0) {
    return NodeFrame2Status::kBadLength;
  }
  // The node count is checked as soon as it is there, so a stream reader need not wait for a frame
  // whose length already disagrees with it.
  if (size > kOffNodeCount && FrameLengthFor(Byte(bytes, kOffNodeCount)) != length) {
    return NodeFrame2Status::kBadLength;
  }
  if (size < length) return NodeFrame2Status::kTruncated;
  if (Checksum(bytes.substr(0, length - 1)) != Byte(bytes, length - 1)) return NodeFrame2Status::kBadChecksum;

  NodeFrame2& f = *frame;
  ByteReader r(bytes, 4);
  f.role = static_cast<std::uint8_t>(r.U8());
  f.id = static_cast<std::uint8_t>(r.U8());
  f.system_time_ms = r.U32();
  for (int k = 0; k < 3; ++k) f.eop_3d_m[k] = r.U8() / 100.0;
  for (int k = 0; k < 3; ++k) f.pos_3d_m[k] = r.Int24() / 1000.0;
  for (int k = 0; k < 3; ++k) f.vel_3d_mps[k] = r.Int24() / 10000.0;
  r.Raw(&f.reserved_after_vel);
  for (float& v : f.imu_gyro_3d) v = r.F32();
  for (float& v : f.imu_acc_3d) v = r.F32();
  r.Raw(&f.reserved_after_acc);
  for (int k = 0; k < 3; ++k) f.angle_3d_deg[k] = r.Int16() / 100.0;
  for (float& v : f.quaternion) v = r.F32();
  r.Raw(&f.reserved_after_quaternion);
  f.local_time_ms = r.U32();
  r.Raw(&f.reserved_after_local_time);
  f.voltage_v = r.U16() / 1000.0;
  const std::size_t node_count = r.U8();
  f.nodes.assign(node_count, NodeFrame2Node{});
  for (NodeFrame2Node& n : f.nodes) {
    n.role = static_cast<std::uint8_t>(r.U8());
    n.id = static_cast<std::uint8_t>(r.U8());
    n.dis_m = r.Int24() / 1000.0;
    n.fp_rssi_dbm = r.U8() / -2.0;
    n.rx_rssi_dbm = r.U8() / -2.0;
    n.system_time_ms = r.U32();
    r.Raw(&n.reserved);
  }
  UWB_CHECK(r.pos() == length - 1);
  if (frame_length != nullptr) *frame_length = length;
  return NodeFrame2Status::kOk;
}

// ---- Streams --------------------------------------------------------------------------------------

std::string NodeFrame2StreamStats::Summary() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%ld frames read, %ld rejected (%ld bad length, %ld bad checksum, %ld truncated), "
                "%ld of %ld bytes skipped",
                frames_read, frames_rejected, bad_length, bad_checksum, truncated, bytes_skipped, bytes_total);
  return buf;
}

void NodeFrame2StreamReader::Append(std::string_view bytes) {
  UWB_CHECK_MSG(!finished_, "Append after Finish");
  // Drop consumed bytes first so the buffer stays near one frame plus the new piece.
  if (pos_ > 0 && pos_ >= buffer_.size() / 2) {
    buffer_.erase(0, pos_);
    pos_ = 0;
  }
  buffer_.append(bytes.data(), bytes.size());
  stats_.bytes_total += static_cast<long>(bytes.size());
}

void NodeFrame2StreamReader::Finish() { finished_ = true; }

void NodeFrame2StreamReader::Skip(std::size_t n) {
  pos_ += n;
  stats_.bytes_skipped += static_cast<long>(n);
}

bool NodeFrame2StreamReader::Next(NodeFrame2* frame) {
  while (pos_ < buffer_.size()) {
    const std::string_view rest = std::string_view(buffer_).substr(pos_);
    // Garbage up to the next header candidate.
    std::size_t start = 0;
    while (start + 1 < rest.size() &&
           !(Byte(rest, start) == kNodeFrame2Header0 && Byte(rest, start + 1) == kNodeFrame2Header1)) {
      ++start;
    }
    if (start + 1 >= rest.size()) {
      // No full header in sight. A last 0x55 may be the first half of one: keep it unless the stream ended.
      const bool keep_last = !finished_ && Byte(rest, rest.size() - 1) == kNodeFrame2Header0;
      Skip(keep_last ? rest.size() - 1 : rest.size());
      return false;
    }
    Skip(start);
    std::size_t length = 0;
    const NodeFrame2Status status = DecodeNodeFrame2(rest.substr(start), frame, &length);
    switch (status) {
      case NodeFrame2Status::kOk:
        pos_ += length;
        ++stats_.frames_read;
        stats_.bytes_in_frames += static_cast<long>(length);
        return true;
      case NodeFrame2Status::kTruncated:
        if (!finished_) return false;  // wait for the rest of the frame
        ++stats_.truncated;
        break;
      case NodeFrame2Status::kBadLength:
        ++stats_.bad_length;
        break;
      case NodeFrame2Status::kBadChecksum:
        ++stats_.bad_checksum;
        break;
      case NodeFrame2Status::kBadHeader:
        UWB_CHECK_MSG(false, "header was just matched");
        break;
    }
    // A rejected candidate may hide a real frame inside it (a frame cut short and followed by the next
    // one): step over the header byte only and search again.
    ++stats_.frames_rejected;
    Skip(1);
  }
  return false;
}

std::vector<NodeFrame2> DecodeNodeFrame2Stream(std::string_view bytes, NodeFrame2StreamStats* stats) {
  NodeFrame2StreamReader reader;
  reader.Append(bytes);
  reader.Finish();
  std::vector<NodeFrame2> frames;
  NodeFrame2 frame;
  while (reader.Next(&frame)) frames.push_back(frame);
  if (stats != nullptr) *stats = reader.stats();
  return frames;
}

std::vector<NodeFrame2> ReadNodeFrame2File(const std::string& path, NodeFrame2StreamStats* stats) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) ThrowInputError(path, std::string("cannot open: ") + std::strerror(errno));
  NodeFrame2StreamReader reader;
  std::vector<NodeFrame2> frames;
  NodeFrame2 frame;
  std::string chunk(1 << 16, '\0');
  bool failed = false;
  for (;;) {
    const std::size_t n = std::fread(chunk.data(), 1, chunk.size(), file);
    if (n > 0) {
      reader.Append(std::string_view(chunk.data(), n));
      while (reader.Next(&frame)) frames.push_back(frame);
    }
    if (n < chunk.size()) {
      failed = std::ferror(file) != 0;
      break;
    }
  }
  std::fclose(file);
  if (failed) ThrowInputError(path, "read failed");
  reader.Finish();
  while (reader.Next(&frame)) frames.push_back(frame);
  if (stats != nullptr) *stats = reader.stats();
  return frames;
}

bool LooksLikeNodeFrame2File(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return false;
  unsigned char head[2] = {0, 0};
  const std::size_t n = std::fread(head, 1, 2, file);
  std::fclose(file);
  return n == 2 && head[0] == kNodeFrame2Header0 && head[1] == kNodeFrame2Header1;
}

// ---- Sidecar --------------------------------------------------------------------------------------

std::string LinkTrackAnchorsPath(const std::string& frames_path) { return frames_path + ".anchors.yaml"; }

namespace {

std::string WhereMark(const std::string& path, const YAML::Mark& mark) {
  return mark.line >= 0 ? path + ":" + std::to_string(mark.line + 1) : path;
}

std::string Where(const std::string& path, const YAML::Node& node) { return WhereMark(path, node.Mark()); }

}  // namespace

std::vector<Anchor> ReadLinkTrackAnchors(const std::string& yaml_path) {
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
  return NodeFramesToLog(frames, anchors, path);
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

void LinkTrackWriter::WriteTick(double t_s, const Eigen::Vector3d& p_WT, const std::vector<Measurement>& measurements) {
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
  f.pos_3d_m = p_WT.unaryExpr([](double v) { return std::isnan(v) ? 0.0 : v; });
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

}  // namespace uwb::core
