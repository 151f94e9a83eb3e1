#pragma once
// Nooploop LinkTrack NodeFrame2: the binary frame a LinkTrack tag reports (../shared/specs/linktrack-nodeframe2.md).
// Encoding and decoding of one frame, and a resynchronising stream reader that skips and counts bad
// bytes: plain bytes, no library. The anchor sidecar YAML, frames-to-rows conversion and the writer used
// by `uwbsim generate --format linktrack` are in io/linktrack_log.h. See core/README.md.
//
// Bytes are carried in std::string (as core::AtomicFile and file reads use them); every byte is a char
// whose unsigned value is the wire byte.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/measurement.h"

namespace uwb::core {

// Wire constants of NodeFrame2.
inline constexpr std::uint8_t kNodeFrame2Header0 = 0x55;
inline constexpr std::uint8_t kNodeFrame2Header1 = 0x04;
inline constexpr std::size_t kNodeFrame2FixedBytes = 119;  // header .. valid_node_count
inline constexpr std::size_t kNodeFrame2NodeBytes = 13;
inline constexpr std::size_t kNodeFrame2MaxNodes = 255;  // valid_node_count is a u8
inline constexpr std::size_t kNodeFrame2MinBytes = kNodeFrame2FixedBytes + 1;  // no nodes, checksum
inline constexpr std::size_t kNodeFrame2MaxBytes =
    kNodeFrame2FixedBytes + kNodeFrame2MaxNodes * kNodeFrame2NodeBytes + 1;

// LinkTrack role values.
enum class LinkTrackRole : std::uint8_t { kNode = 0, kAnchor = 1, kTag = 2, kConsole = 3 };

// One node (an anchor the tag heard) of a NodeFrame2. Values are in SI units after the wire scaling;
// the wire resolution is 1 mm for dis_m and 0.5 dB for the powers.
struct NodeFrame2Node {
  std::uint8_t role = static_cast<std::uint8_t>(LinkTrackRole::kAnchor);
  std::uint8_t id = 0;
  double dis_m = 0.0;            // int24 / 1000; range -8388.608 .. 8388.607 m
  double fp_rssi_dbm = 0.0;      // u8 / (-2); range -127.5 .. 0 dBm
  double rx_rssi_dbm = 0.0;      // u8 / (-2); range -127.5 .. 0 dBm
  std::uint32_t system_time_ms = 0;  // system time of this node's range, ms (as the module sends it)
  std::array<std::uint8_t, 2> reserved{};  // kept so that a decoded frame re-encodes byte-exactly
};

// One NodeFrame2 frame, every field of the spec. Scaled fields are in SI units (metres, m/s, degrees,
// volts); float32 fields stay float so they round-trip bit-exactly. Encode() rounds each scaled field
// to the nearest wire step and saturates it to the wire range (NaN encodes as 0).
struct NodeFrame2 {
  std::uint8_t role = static_cast<std::uint8_t>(LinkTrackRole::kTag);
  std::uint8_t id = 0;
  std::uint32_t system_time_ms = 0;  // network-synchronised system time, ms (wraps after 2^32 ms)
  std::uint32_t local_time_ms = 0;   // the module's own clock since power-on, ms
  double voltage_v = 0.0;            // u16 / 1000, V
  Eigen::Vector3d pos_3d_m = Eigen::Vector3d::Zero();     // tag position as the module reports it, int24/1000
  Eigen::Vector3d eop_3d_m = Eigen::Vector3d::Zero();     // position error estimate, u8/100 (0 .. 2.55 m)
  Eigen::Vector3d vel_3d_mps = Eigen::Vector3d::Zero();   // velocity, int24/10000, m/s
  Eigen::Vector3d angle_3d_deg = Eigen::Vector3d::Zero(); // attitude angles, int16/100, degrees
  std::array<float, 4> quaternion{};   // in wire order (Nooploop documents w, x, y, z)
  std::array<float, 3> imu_gyro_3d{};  // as sent by the module
  std::array<float, 3> imu_acc_3d{};   // as sent by the module
  std::vector<NodeFrame2Node> nodes;   // at most kNodeFrame2MaxNodes
  // Reserved bytes in wire order (after vel_3d, after imu_acc_3d, after quaternion, after local_time).
  std::array<std::uint8_t, 9> reserved_after_vel{};
  std::array<std::uint8_t, 12> reserved_after_acc{};
  std::array<std::uint8_t, 4> reserved_after_quaternion{};
  std::array<std::uint8_t, 10> reserved_after_local_time{};
};

// Encodes one frame: header, length = 119 + 13·nodes + 1, fields, checksum (low 8 bits of the byte sum).
// Throws InputError when the frame has more than kNodeFrame2MaxNodes nodes.
std::string EncodeNodeFrame2(const NodeFrame2& frame);

// Outcome of decoding the bytes at a position: a value, not an error (streams hold bad frames).
enum class NodeFrame2Status {
  kOk = 0,
  kBadHeader,    // the bytes do not start with 0x55 0x04
  kBadLength,    // frame_length out of [kNodeFrame2MinBytes, kNodeFrame2MaxBytes] or != 120 + 13·node count
  kTruncated,    // fewer bytes than the header / frame_length needs
  kBadChecksum,  // checksum byte does not match
};
// "ok", "bad header", "bad length", "truncated", "bad checksum".
const char* NodeFrame2StatusName(NodeFrame2Status status);

// Decodes the frame at the start of `bytes` (bytes after the frame are ignored). On kOk fills *frame
// and, when non-null, *frame_length with the frame's byte count; otherwise *frame is unspecified.
// Safe on any input.
NodeFrame2Status DecodeNodeFrame2(std::string_view bytes, NodeFrame2* frame,
                                  std::size_t* frame_length = nullptr);

// What a stream reader saw. Every byte of the stream is either in a frame read or skipped:
// bytes_total == bytes_in_frames + bytes_skipped once the stream is finished.
struct NodeFrame2StreamStats {
  long frames_read = 0;
  long frames_rejected = 0;  // header candidates (0x55 0x04) that failed validation; the sum of:
  long bad_length = 0;
  long bad_checksum = 0;
  long truncated = 0;        // a frame cut off by the end of the stream
  long bytes_total = 0;      // bytes fed so far
  long bytes_in_frames = 0;  // bytes of the frames read
  long bytes_skipped = 0;    // garbage between frames and bytes of rejected frames

  // One line: "N frames read, M rejected (a bad length, b bad checksum, c truncated), K of T bytes skipped".
  std::string Summary() const;
};

// Finds NodeFrame2 frames in a byte stream fed in pieces of any size. It looks for the header
// 0x55 0x04, validates length and checksum, returns good frames, and on a bad or partial frame skips
// one byte and resynchronises on the next header. Memory is bounded by the largest frame plus the
// pieces not yet consumed. Never crashes on any input.
class NodeFrame2StreamReader {
 public:
  // Appends bytes of the stream.
  void Append(std::string_view bytes);
  // Declares the end of the stream, so that a trailing partial frame is counted as truncated.
  void Finish();
  // Next good frame; false when more bytes are needed (or, after Finish(), the stream is exhausted).
  bool Next(NodeFrame2* frame);
  const NodeFrame2StreamStats& stats() const { return stats_; }

 private:
  void Skip(std::size_t n);
  std::string buffer_;
  std::size_t pos_ = 0;
  bool finished_ = false;
  NodeFrame2StreamStats stats_;
};

// Decodes a whole buffer. *stats (optional) receives the counts.
std::vector<NodeFrame2> DecodeNodeFrame2Stream(std::string_view bytes, NodeFrame2StreamStats* stats = nullptr);

// Reads a whole file of frames, streaming it in chunks. Throws InputError naming the file when it cannot
// be read. An empty file gives no frames (callers decide whether that is an error).
std::vector<NodeFrame2> ReadNodeFrame2File(const std::string& path, NodeFrame2StreamStats* stats = nullptr);

// True when the file's first two bytes are the NodeFrame2 header (false when it cannot be read).
bool LooksLikeNodeFrame2File(const std::string& path);

}  // namespace uwb::core
