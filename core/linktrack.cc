#include "core/linktrack.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "core/input_file.h"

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
  ThrowIfNotRegularFile(path);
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
  if (!IsRegularFile(path)) return false;
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return false;
  unsigned char head[2] = {0, 0};
  const std::size_t n = std::fread(head, 1, 2, file);
  std::fclose(file);
  return n == 2 && head[0] == kNodeFrame2Header0 && head[1] == kNodeFrame2Header1;
}

}  // namespace uwb::core
