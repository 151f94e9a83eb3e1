#pragma once
// The LinkTrack NodeFrame2 golden frame of ../shared/specs/linktrack-nodeframe2.md (bytes and decoded
// values), a synthetic frame and random bytes, shared by the codec tests (tests/core) and the log tests (tests/io).
#include <array>
#include <cstdint>
#include <random>
#include <string>

#include "core/linktrack.h"

namespace uwb::testing {

using core::NodeFrame2;
using core::NodeFrame2Node;

// The golden frame of ../shared/specs/linktrack-nodeframe2.md, byte for byte as a real tag sent it.
inline const char* const kGoldenHex =
    "55 04 ac 00 02 01 ba 66 1d 00 06 09 ff de 0a 00 df ff ff e8 03 00"
    "fa ff ff 1a 00 00 00 00 00 c0 12 00 00 00 00 00 00 00 27 ac e2 3c"
    "56 ed 1c 3c d2 70 3b bd 32 57 66 3e 3b cb 1b 41 93 70 61 bd 25 b2"
    "6b 41 a1 22 6c 41 da da 6b 41 6d 23 e9 23 70 dd db f7 30 3f 5f d6"
    "31 3f ba 81 1e 3e 47 69 e2 bd 91 9b 40 40 c5 23 00 00 40 40 5c d5"
    "1c 00 00 00 1d 00 6d 13 04 01 00 6b 0c 00 b1 9f a6 66 1d 00 16 45"
    "01 01 ac 15 00 b4 a1 a6 66 1d 00 d3 01 01 02 48 1a 00 ca 9f a6 66"
    "1d 00 38 ba 01 03 2b 12 00 c6 a0 a6 66 1d 00 64 40 25";

inline std::string FromHex(const std::string& hex) {
  std::string out;
  int nibbles = 0;
  unsigned value = 0;
  for (char c : hex) {
    int v = -1;
    if (c >= '0' && c <= '9') v = c - '0';
    if (c >= 'a' && c <= 'f') v = c - 'a' + 10;
    if (v < 0) continue;
    value = value * 16 + static_cast<unsigned>(v);
    if (++nibbles == 2) {
      out.push_back(static_cast<char>(value));
      nibbles = 0;
      value = 0;
    }
  }
  return out;
}

inline std::string Golden() { return FromHex(kGoldenHex); }

// The golden frame built from the spec's decoded values. The float32 fields are given with 9 significant
// digits (the spec rounds them further), which is enough to name each float exactly; reserved bytes are
// the frame's own.
inline NodeFrame2 GoldenValues() {
  NodeFrame2 f;
  f.role = 2;
  f.id = 1;
  f.system_time_ms = 1926842;
  f.local_time_ms = 9157;
  f.voltage_v = 4.973;
  f.pos_3d_m = {2.782, -0.033, 1.0};
  f.vel_3d_mps = {-0.0006, 0.0026, 0.0};
  f.eop_3d_m = {0.06, 0.09, 2.55};
  f.angle_3d_deg = {90.69, 91.93, -88.48};
  f.imu_gyro_3d = {0.0276699793f, 0.00957806967f, -0.0457618907f};
  f.imu_acc_3d = {0.224941999f, 9.73711681f, -0.0550389998f};
  f.quaternion = {0.691281974f, 0.694677293f, 0.154791743f, -0.110552363f};
  f.reserved_after_vel = {0xc0, 0x12, 0, 0, 0, 0, 0, 0, 0};
  f.reserved_after_acc = {0x25, 0xb2, 0x6b, 0x41, 0xa1, 0x22, 0x6c, 0x41, 0xda, 0xda, 0x6b, 0x41};
  f.reserved_after_quaternion = {0x91, 0x9b, 0x40, 0x40};
  f.reserved_after_local_time = {0x40, 0x40, 0x5c, 0xd5, 0x1c, 0x00, 0x00, 0x00, 0x1d, 0x00};
  const double dis[4] = {3.179, 5.548, 6.728, 4.651};
  const double fp[4] = {-88.5, -90.0, -101.0, -99.0};
  const double rx[4] = {-79.5, -80.5, -79.5, -80.0};
  const std::array<std::uint8_t, 2> reserved[4] = {{0x16, 0x45}, {0xd3, 0x01}, {0x38, 0xba}, {0x64, 0x40}};
  for (int i = 0; i < 4; ++i) {
    NodeFrame2Node n;
    n.role = 1;
    n.id = static_cast<std::uint8_t>(i);
    n.dis_m = dis[i];
    n.fp_rssi_dbm = fp[i];
    n.rx_rssi_dbm = rx[i];
    n.system_time_ms = 1926822;
    n.reserved = reserved[i];
    f.nodes.push_back(n);
  }
  return f;
}

// A synthetic frame whose bytes differ with `seed`. Ids and times are chosen so no 0x55 0x04 pair
// appears inside the frame, which keeps the stream tests' rejection counts exact.
inline NodeFrame2 SyntheticFrame(int seed, int node_count) {
  NodeFrame2 f;
  f.id = 7;
  f.system_time_ms = 1000u + 100u * static_cast<std::uint32_t>(seed);
  f.local_time_ms = f.system_time_ms;
  f.voltage_v = 4.9;
  f.pos_3d_m = {1.0 + 0.01 * seed, -2.0, 0.3};
  f.quaternion = {1.0f, 0.0f, 0.0f, 0.0f};
  for (int i = 0; i < node_count; ++i) {
    NodeFrame2Node n;
    n.id = static_cast<std::uint8_t>(i + 1);
    n.dis_m = 2.0 + 0.123 * i + 0.001 * seed;
    n.fp_rssi_dbm = -80.0 - 0.5 * i - seed % 3;
    n.rx_rssi_dbm = -78.0 - 0.5 * i;
    n.system_time_ms = f.system_time_ms;
    f.nodes.push_back(n);
  }
  return f;
}

inline std::string Garbage(std::mt19937* rng, int n) {
  std::string s;
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < n; ++i) s.push_back(static_cast<char>(byte(*rng)));
  return s;
}

// A small frame: node_count nodes with ids 0.., ranges 1.5 m + id, at time_ms.
inline core::NodeFrame2 Frame(std::uint32_t time_ms, int node_count) {
  core::NodeFrame2 f;
  f.system_time_ms = time_ms;
  f.local_time_ms = time_ms;
  for (int i = 0; i < node_count; ++i) {
    core::NodeFrame2Node n;
    n.id = static_cast<std::uint8_t>(i);
    n.dis_m = 1.5 + i;
    n.fp_rssi_dbm = -90.0 + i;
    n.rx_rssi_dbm = -80.5;
    f.nodes.push_back(n);
  }
  return f;
}

inline std::string RandomBytes(unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::string s;
  for (int i = 0; i < n; ++i) s.push_back(static_cast<char>(rng() & 0xFF));
  return s;
}

// Three good frames (4 + 4 + 2 nodes), one frame with a broken checksum, and garbage.
inline std::string MixedStream() {
  std::string broken = core::EncodeNodeFrame2(Frame(200, 3));
  broken[20] = static_cast<char>(broken[20] ^ 0x01);
  std::string s = "\x01\x02\x03";
  s += core::EncodeNodeFrame2(Frame(100, 4));
  s += broken;
  s += core::EncodeNodeFrame2(Frame(300, 4));
  s += "noise";
  s += core::EncodeNodeFrame2(Frame(400, 2));
  return s;
}

}  // namespace uwb::testing
