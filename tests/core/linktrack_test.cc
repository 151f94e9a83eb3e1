#include "core/linktrack.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::core {
namespace {

// The golden frame of ../shared/specs/linktrack-nodeframe2.md, byte for byte as a real tag sent it.
const char* const kGoldenHex =
    "55 04 ac 00 02 01 ba 66 1d 00 06 09 ff de 0a 00 df ff ff e8 03 00"
    "fa ff ff 1a 00 00 00 00 00 c0 12 00 00 00 00 00 00 00 27 ac e2 3c"
    "56 ed 1c 3c d2 70 3b bd 32 57 66 3e 3b cb 1b 41 93 70 61 bd 25 b2"
    "6b 41 a1 22 6c 41 da da 6b 41 6d 23 e9 23 70 dd db f7 30 3f 5f d6"
    "31 3f ba 81 1e 3e 47 69 e2 bd 91 9b 40 40 c5 23 00 00 40 40 5c d5"
    "1c 00 00 00 1d 00 6d 13 04 01 00 6b 0c 00 b1 9f a6 66 1d 00 16 45"
    "01 01 ac 15 00 b4 a1 a6 66 1d 00 d3 01 01 02 48 1a 00 ca 9f a6 66"
    "1d 00 38 ba 01 03 2b 12 00 c6 a0 a6 66 1d 00 64 40 25";

std::string FromHex(const std::string& hex) {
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

std::string Golden() { return FromHex(kGoldenHex); }

// The golden frame built from the spec's decoded values. The float32 fields are given with 9 significant
// digits (the spec rounds them further), which is enough to name each float exactly; reserved bytes are
// the frame's own.
NodeFrame2 GoldenValues() {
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
NodeFrame2 SyntheticFrame(int seed, int node_count) {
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

void ExpectSameFrame(const NodeFrame2& a, const NodeFrame2& b) {
  EXPECT_EQ(EncodeNodeFrame2(a), EncodeNodeFrame2(b));
  EXPECT_EQ(a.system_time_ms, b.system_time_ms);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    EXPECT_EQ(a.nodes[i].id, b.nodes[i].id);
    EXPECT_DOUBLE_EQ(a.nodes[i].dis_m, b.nodes[i].dis_m);
  }
}

std::string Garbage(std::mt19937* rng, int n) {
  std::string s;
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < n; ++i) s.push_back(static_cast<char>(byte(*rng)));
  return s;
}

TEST(LinkTrackNodeFrame2, GoldenFrameDecodesToTheSpecValues) {
  const std::string golden = Golden();
  ASSERT_EQ(golden.size(), 172u);
  NodeFrame2 f;
  std::size_t length = 0;
  ASSERT_EQ(DecodeNodeFrame2(golden, &f, &length), NodeFrame2Status::kOk);
  EXPECT_EQ(length, 172u);
  EXPECT_EQ(f.role, 2);  // tag
  EXPECT_EQ(f.id, 1);
  EXPECT_EQ(f.system_time_ms, 1926842u);
  EXPECT_EQ(f.local_time_ms, 9157u);
  EXPECT_DOUBLE_EQ(f.voltage_v, 4.973);
  EXPECT_DOUBLE_EQ(f.pos_3d_m.x(), 2.782);
  EXPECT_DOUBLE_EQ(f.pos_3d_m.y(), -0.033);
  EXPECT_DOUBLE_EQ(f.pos_3d_m.z(), 1.0);
  EXPECT_DOUBLE_EQ(f.vel_3d_mps.x(), -0.0006);
  EXPECT_DOUBLE_EQ(f.vel_3d_mps.y(), 0.0026);
  EXPECT_DOUBLE_EQ(f.vel_3d_mps.z(), 0.0);
  EXPECT_DOUBLE_EQ(f.eop_3d_m.x(), 0.06);
  EXPECT_DOUBLE_EQ(f.eop_3d_m.y(), 0.09);
  EXPECT_DOUBLE_EQ(f.eop_3d_m.z(), 2.55);
  EXPECT_DOUBLE_EQ(f.angle_3d_deg.x(), 90.69);
  EXPECT_DOUBLE_EQ(f.angle_3d_deg.y(), 91.93);
  EXPECT_DOUBLE_EQ(f.angle_3d_deg.z(), -88.48);
  // The spec prints the float32 fields rounded; each must agree to the digits printed.
  const double gyro[3] = {0.02767, 0.00958, -0.04576};
  const double acc[3] = {0.224942, 9.73712, -0.05504};
  const double acc_tol[3] = {5e-7, 5e-6, 5e-6};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(f.imu_gyro_3d[k], gyro[k], 5e-6) << k;
    EXPECT_NEAR(f.imu_acc_3d[k], acc[k], acc_tol[k]) << k;
  }
  const double q[4] = {0.691282, 0.694677, 0.154792, -0.110552};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(f.quaternion[k], q[k], 5e-7) << k;

  ASSERT_EQ(f.nodes.size(), 4u);
  const double dis[4] = {3.179, 5.548, 6.728, 4.651};
  const double fp[4] = {-88.5, -90.0, -101.0, -99.0};
  const double rx[4] = {-79.5, -80.5, -79.5, -80.0};
  const double rssd[4] = {9.0, 9.5, 21.5, 19.0};  // the spec's RSSD line
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(f.nodes[i].role, 1) << i;  // anchor
    EXPECT_EQ(f.nodes[i].id, i) << i;
    EXPECT_DOUBLE_EQ(f.nodes[i].dis_m, dis[i]) << i;
    EXPECT_DOUBLE_EQ(f.nodes[i].fp_rssi_dbm, fp[i]) << i;
    EXPECT_DOUBLE_EQ(f.nodes[i].rx_rssi_dbm, rx[i]) << i;
    EXPECT_DOUBLE_EQ(f.nodes[i].rx_rssi_dbm - f.nodes[i].fp_rssi_dbm, rssd[i]) << i;
    EXPECT_EQ(f.nodes[i].system_time_ms, 1926822u) << i;
  }
}

TEST(LinkTrackNodeFrame2, EncodingTheSpecValuesGivesTheGoldenBytes) {
  EXPECT_EQ(EncodeNodeFrame2(GoldenValues()), Golden());
}

TEST(LinkTrackNodeFrame2, DecodedGoldenFrameReencodesByteExactly) {
  NodeFrame2 f;
  ASSERT_EQ(DecodeNodeFrame2(Golden(), &f), NodeFrame2Status::kOk);
  EXPECT_EQ(EncodeNodeFrame2(f), Golden());
}

TEST(LinkTrackNodeFrame2, EncodeWritesLengthAndChecksum) {
  for (int nodes : {0, 1, 7, 255}) {
    const std::string bytes = EncodeNodeFrame2(SyntheticFrame(3, nodes));
    ASSERT_EQ(bytes.size(), 119u + 13u * nodes + 1u) << nodes;
    EXPECT_EQ(static_cast<std::uint8_t>(bytes[0]), 0x55);
    EXPECT_EQ(static_cast<std::uint8_t>(bytes[1]), 0x04);
    EXPECT_EQ(static_cast<std::uint8_t>(bytes[2]) | (static_cast<std::uint8_t>(bytes[3]) << 8), bytes.size());
    unsigned sum = 0;
    for (std::size_t i = 0; i + 1 < bytes.size(); ++i) sum += static_cast<std::uint8_t>(bytes[i]);
    EXPECT_EQ(sum & 0xFFu, static_cast<std::uint8_t>(bytes.back())) << nodes;
    NodeFrame2 back;
    ASSERT_EQ(DecodeNodeFrame2(bytes, &back), NodeFrame2Status::kOk) << nodes;
    ExpectSameFrame(back, SyntheticFrame(3, nodes));
  }
}

TEST(LinkTrackNodeFrame2, EncodeQuantizesAndSaturates) {
  NodeFrame2 f;
  NodeFrame2Node n;
  n.dis_m = 3.1794;         // -> 3.179
  n.fp_rssi_dbm = -88.3;    // -> -88.5
  n.rx_rssi_dbm = -200.0;   // below the u8 floor -> -127.5
  f.nodes = {n, n};
  f.nodes[1].dis_m = 1e12;  // saturates at the int24 maximum
  f.nodes[1].fp_rssi_dbm = 3.0;   // above 0 dBm -> 0
  f.nodes[1].rx_rssi_dbm = kNaN;  // unknown power -> the floor
  f.pos_3d_m = {kNaN, -1e9, 0.0005};
  NodeFrame2 back;
  ASSERT_EQ(DecodeNodeFrame2(EncodeNodeFrame2(f), &back), NodeFrame2Status::kOk);
  EXPECT_DOUBLE_EQ(back.nodes[0].dis_m, 3.179);
  EXPECT_DOUBLE_EQ(back.nodes[0].fp_rssi_dbm, -88.5);
  EXPECT_DOUBLE_EQ(back.nodes[0].rx_rssi_dbm, -127.5);
  EXPECT_DOUBLE_EQ(back.nodes[1].dis_m, 8388.607);
  EXPECT_DOUBLE_EQ(back.nodes[1].fp_rssi_dbm, 0.0);
  EXPECT_DOUBLE_EQ(back.nodes[1].rx_rssi_dbm, -127.5);
  EXPECT_DOUBLE_EQ(back.pos_3d_m.x(), 0.0);
  EXPECT_DOUBLE_EQ(back.pos_3d_m.y(), -8388.608);
  EXPECT_DOUBLE_EQ(back.pos_3d_m.z(), 0.001);  // round half away from zero
}

TEST(LinkTrackNodeFrame2, EncodeRejectsMoreThan255Nodes) {
  NodeFrame2 f = SyntheticFrame(0, 255);
  f.nodes.push_back(f.nodes.back());
  EXPECT_THROW(EncodeNodeFrame2(f), InputError);
}

// Table: a malformed single frame and the status it must give.
TEST(LinkTrackNodeFrame2, DecodeReportsWhatIsWrongWithABadFrame) {
  const std::string good = Golden();
  auto with = [&](std::size_t i, unsigned value) {
    std::string s = good;
    s[i] = static_cast<char>(value);
    return s;
  };
  struct Row {
    const char* name;
    std::string bytes;
    NodeFrame2Status status;
  };
  const Row rows[] = {
      {"empty", "", NodeFrame2Status::kTruncated},
      {"header only", good.substr(0, 2), NodeFrame2Status::kTruncated},
      {"cut short", good.substr(0, 171), NodeFrame2Status::kTruncated},
      {"first header byte", with(0, 0x54), NodeFrame2Status::kBadHeader},
      {"second header byte", with(1, 0x05), NodeFrame2Status::kBadHeader},
      {"a lone wrong byte", std::string(1, '\x01'), NodeFrame2Status::kBadHeader},
      {"length below the fixed part", with(2, 100), NodeFrame2Status::kBadLength},
      {"length above the maximum", with(3, 0x20), NodeFrame2Status::kBadLength},
      {"length not 120 + 13n", with(2, 0xad), NodeFrame2Status::kBadLength},
      {"length disagrees with node count", with(118, 3), NodeFrame2Status::kBadLength},
      {"payload byte changed", with(50, 0x00), NodeFrame2Status::kBadChecksum},
      {"checksum byte changed", with(171, 0x26), NodeFrame2Status::kBadChecksum},
  };
  for (const Row& row : rows) {
    NodeFrame2 f;
    EXPECT_EQ(DecodeNodeFrame2(row.bytes, &f), row.status)
        << row.name << ": got " << NodeFrame2StatusName(DecodeNodeFrame2(row.bytes, &f));
  }
}

TEST(LinkTrackNodeFrame2Stream, RoundTripsEveryIntactFrameAndCountsTheRest) {
  std::mt19937 rng(42);
  std::vector<NodeFrame2> intact;
  std::string stream;
  long garbage_bytes = 0;
  auto add_good = [&](const NodeFrame2& f) {
    intact.push_back(f);
    stream += EncodeNodeFrame2(f);
  };
  auto add_garbage = [&](int n) {
    std::string g = Garbage(&rng, n);
    // Keep garbage free of 0x55 so that it cannot start a header: the counts below stay exact.
    for (char& c : g) {
      if (static_cast<std::uint8_t>(c) == 0x55) c = 0x56;
    }
    stream += g;
    garbage_bytes += n;
  };
  add_garbage(17);  // leading garbage
  add_good(SyntheticFrame(1, 4));
  add_good(SyntheticFrame(2, 0));
  std::string corrupted = EncodeNodeFrame2(SyntheticFrame(3, 5));
  corrupted[60] = static_cast<char>(corrupted[60] ^ 0x10);  // -> bad checksum
  stream += corrupted;
  add_good(SyntheticFrame(4, 3));
  add_garbage(33);
  stream += EncodeNodeFrame2(SyntheticFrame(5, 6)).substr(0, 90);  // truncated, then the next header
  add_good(SyntheticFrame(6, 2));
  std::string bad_length = EncodeNodeFrame2(SyntheticFrame(7, 2));
  bad_length[2] = static_cast<char>(0xff);  // 0x..ff is not 120 + 13n
  stream += bad_length;
  add_good(SyntheticFrame(8, 8));
  add_garbage(5);
  add_good(GoldenValues());
  const std::string tail = EncodeNodeFrame2(SyntheticFrame(9, 1)).substr(0, 40);  // cut off by the end
  stream += tail;

  NodeFrame2StreamStats stats;
  const std::vector<NodeFrame2> frames = DecodeNodeFrame2Stream(stream, &stats);
  ASSERT_EQ(frames.size(), intact.size());
  for (std::size_t i = 0; i < frames.size(); ++i) ExpectSameFrame(frames[i], intact[i]);
  EXPECT_EQ(stats.frames_read, static_cast<long>(intact.size()));
  EXPECT_EQ(stats.frames_rejected, 4);
  EXPECT_EQ(stats.bad_checksum, 1);  // the corrupted frame
  // The bad length, and the frame cut short: its node-count byte falls inside the next frame and
  // disagrees with its length, so it is rejected without waiting for 198 bytes.
  EXPECT_EQ(stats.bad_length, 2);
  EXPECT_EQ(stats.truncated, 1);  // the tail
  EXPECT_EQ(stats.bytes_total, static_cast<long>(stream.size()));
  EXPECT_EQ(stats.bytes_in_frames + stats.bytes_skipped, stats.bytes_total);
  EXPECT_EQ(stats.bytes_skipped,
            garbage_bytes + static_cast<long>(corrupted.size() + 90 + bad_length.size() + tail.size()));

  // Fed in random pieces, the reader finds the same frames and counts.
  NodeFrame2StreamReader reader;
  std::vector<NodeFrame2> pieced;
  NodeFrame2 f;
  std::uniform_int_distribution<std::size_t> piece(1, 300);
  for (std::size_t pos = 0; pos < stream.size();) {
    const std::size_t n = std::min(piece(rng), stream.size() - pos);
    reader.Append(std::string_view(stream).substr(pos, n));
    pos += n;
    while (reader.Next(&f)) pieced.push_back(f);
  }
  reader.Finish();
  while (reader.Next(&f)) pieced.push_back(f);
  ASSERT_EQ(pieced.size(), intact.size());
  for (std::size_t i = 0; i < pieced.size(); ++i) ExpectSameFrame(pieced[i], intact[i]);
  EXPECT_EQ(reader.stats().frames_rejected, stats.frames_rejected);
  EXPECT_EQ(reader.stats().bytes_skipped, stats.bytes_skipped);
}

TEST(LinkTrackNodeFrame2Stream, PureGarbageGivesNoFramesAndCountsEverySkippedByte) {
  std::mt19937 rng(7);
  std::string garbage = Garbage(&rng, 100000);
  // Plant header candidates too, so that rejection is exercised and not only the header search.
  for (std::size_t i = 0; i + 4 < garbage.size(); i += 997) {
    garbage[i] = 0x55;
    garbage[i + 1] = 0x04;
  }
  NodeFrame2StreamStats stats;
  EXPECT_TRUE(DecodeNodeFrame2Stream(garbage, &stats).empty());
  EXPECT_EQ(stats.frames_read, 0);
  EXPECT_GE(stats.frames_rejected, 100);
  EXPECT_EQ(stats.bytes_skipped, 100000);
  EXPECT_EQ(stats.bytes_total, 100000);
  EXPECT_NE(stats.Summary().find("0 frames read"), std::string::npos) << stats.Summary();
}

TEST(LinkTrackNodeFrame2Stream, RandomAndMutatedInputNeverCrashes) {
  std::mt19937 rng(2026);
  std::string valid;
  for (int i = 0; i < 20; ++i) valid += EncodeNodeFrame2(SyntheticFrame(i, i % 9));
  std::uniform_int_distribution<int> byte(0, 255);
  for (int round = 0; round < 300; ++round) {
    std::string input;
    if (round % 3 == 0) {
      input = Garbage(&rng, std::uniform_int_distribution<int>(0, 5000)(rng));
    } else {
      // Valid frames with flipped, inserted and deleted bytes: the hard case for resynchronisation.
      input = valid;
      const int edits = std::uniform_int_distribution<int>(1, 40)(rng);
      for (int e = 0; e < edits && !input.empty(); ++e) {
        const std::size_t at = std::uniform_int_distribution<std::size_t>(0, input.size() - 1)(rng);
        switch (byte(rng) % 3) {
          case 0: input[at] = static_cast<char>(byte(rng)); break;
          case 1: input.insert(at, 1, static_cast<char>(byte(rng))); break;
          default: input.erase(at, 1); break;
        }
      }
    }
    NodeFrame2StreamStats stats;
    const std::vector<NodeFrame2> frames = DecodeNodeFrame2Stream(input, &stats);
    ASSERT_EQ(stats.bytes_in_frames + stats.bytes_skipped, static_cast<long>(input.size())) << round;
    ASSERT_EQ(stats.frames_read, static_cast<long>(frames.size())) << round;
    ASSERT_EQ(stats.frames_rejected, stats.bad_length + stats.bad_checksum + stats.truncated) << round;
    for (const NodeFrame2& f : frames) {
      // Anything accepted is a well-formed frame that re-encodes to a frame that decodes.
      NodeFrame2 back;
      ASSERT_EQ(DecodeNodeFrame2(EncodeNodeFrame2(f), &back), NodeFrame2Status::kOk) << round;
    }
    if (round % 3 != 0) {
      EXPECT_GE(frames.size(), 1u) << round;  // at most 40 edits in 20 frames
    }
    // Fed in random pieces, the reader reaches the same frames and counts as in one piece.
    NodeFrame2StreamReader reader;
    long pieced = 0;
    NodeFrame2 f;
    for (std::size_t pos = 0; pos < input.size();) {
      const std::size_t n = std::min<std::size_t>(1 + rng() % 700, input.size() - pos);
      reader.Append(std::string_view(input).substr(pos, n));
      pos += n;
      while (reader.Next(&f)) ++pieced;
    }
    reader.Finish();
    while (reader.Next(&f)) ++pieced;
    ASSERT_EQ(pieced, stats.frames_read) << round;
    ASSERT_EQ(reader.stats().frames_rejected, stats.frames_rejected) << round;
    ASSERT_EQ(reader.stats().bytes_skipped, stats.bytes_skipped) << round;
  }
}

TEST(LinkTrackRows, EachNodeBecomesOneMeasurementAtTheFrameSystemTime) {
  std::vector<Anchor> anchors = {{0, {0.0, 0.0, 2.5}}, {1, {5.0, 0.0, 2.5}}, {2, {5.0, 5.0, 2.5}},
                                 {3, {0.0, 5.0, 2.5}}};
  const MeasurementLog log = NodeFramesToLog({GoldenValues()}, anchors, "golden.bin");
  ASSERT_EQ(log.measurements.size(), 4u);
  ASSERT_EQ(log.truth.size(), 4u);
  EXPECT_EQ(log.source, "golden.bin");
  EXPECT_TRUE(log.columns.anchor_position);
  EXPECT_FALSE(log.columns.los);
  const Measurement& m = log.measurements[2];
  EXPECT_DOUBLE_EQ(m.t_s, 1926.842);
  EXPECT_EQ(m.anchor_id, 2);
  EXPECT_DOUBLE_EQ(m.range_m, 6.728);
  EXPECT_DOUBLE_EQ(m.fp_rssi_dbm, -101.0);
  EXPECT_DOUBLE_EQ(m.rx_rssi_dbm, -79.5);
  EXPECT_DOUBLE_EQ(m.rssd_db(), 21.5);
  EXPECT_EQ(m.p_WA, Eigen::Vector3d(5.0, 5.0, 2.5));
  EXPECT_EQ(log.truth[2].los, -1);

  anchors.pop_back();  // anchor 3 unknown: its row has no position, so the column is not complete
  const MeasurementLog partial = NodeFramesToLog({GoldenValues()}, anchors, "golden.bin");
  EXPECT_FALSE(partial.columns.anchor_position);
  EXPECT_TRUE(partial.measurements[3].p_WA.hasNaN());
}

TEST(LinkTrackRows, SystemTimeWrapAroundKeepsTimeIncreasing) {
  NodeFrame2 a = SyntheticFrame(0, 1);
  NodeFrame2 b = a;
  a.system_time_ms = 0xFFFFFF00u;
  b.system_time_ms = 0x00000010u;  // 0x110 ms later, after the u32 wrap
  const MeasurementLog log = NodeFramesToLog({a, b}, {}, "wrap.bin");
  ASSERT_EQ(log.measurements.size(), 2u);
  EXPECT_NEAR(log.measurements[1].t_s - log.measurements[0].t_s, 0.272, 1e-9);
}

TEST(LinkTrackWriter, WritesOneFramePerTickAndReadsBackQuantizedRows) {
  const std::string dir = testing::MakeTempDir();
  const std::string path = dir + "/run.bin";
  {
    LinkTrackWriter writer(path);
    writer.SetAnchors({{1, {0.0, 0.0, 2.5}}, {2, {6.0, 0.0, 2.5}}, {9, {3.0, 4.0, 2.0}}});
    Measurement m1;
    m1.anchor_id = 1;
    m1.range_m = 3.17949;      // -> 3.179
    m1.fp_rssi_dbm = -88.26;   // -> -88.5
    m1.rx_rssi_dbm = -79.74;   // -> -79.5
    Measurement m2 = m1;
    m2.anchor_id = 2;
    m2.range_m = 5.5481;
    Measurement lost = m1;
    lost.anchor_id = 9;
    lost.range_m = kNaN;  // not heard: no node
    writer.WriteTick(0.0, {1.0, 2.0, 0.3}, {m1, m2});
    writer.WriteTick(0.1, {1.1, 2.0, 0.3}, {m1, lost});
    writer.WriteTick(0.2, {1.2, 2.0, 0.3}, {});
    EXPECT_FALSE(testing::FileExists(path)) << "visible before Commit";
    writer.Commit();
    EXPECT_EQ(writer.frames_written(), 3);
    EXPECT_EQ(writer.nodes_written(), 3);
    EXPECT_EQ(writer.sidecar_path(), path + ".anchors.yaml");
  }
  NodeFrame2StreamStats stats;
  const std::vector<NodeFrame2> frames = ReadNodeFrame2File(path, &stats);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(stats.bytes_skipped, 0);
  EXPECT_EQ(frames[1].system_time_ms, 100u);
  EXPECT_EQ(frames[0].role, 2);
  EXPECT_DOUBLE_EQ(frames[1].pos_3d_m.x(), 1.1);
  EXPECT_EQ(frames[2].nodes.size(), 0u);

  const MeasurementLog log = ReadLinkTrackLog(path, &stats);
  ASSERT_EQ(log.measurements.size(), 3u);
  EXPECT_EQ(stats.frames_read, 3);
  EXPECT_TRUE(log.columns.anchor_position);
  EXPECT_DOUBLE_EQ(log.measurements[0].range_m, 3.179);
  EXPECT_DOUBLE_EQ(log.measurements[0].fp_rssi_dbm, -88.5);
  EXPECT_DOUBLE_EQ(log.measurements[0].rx_rssi_dbm, -79.5);
  EXPECT_DOUBLE_EQ(log.measurements[1].range_m, 5.548);
  EXPECT_EQ(log.measurements[1].p_WA, Eigen::Vector3d(6.0, 0.0, 2.5));
  EXPECT_DOUBLE_EQ(log.measurements[2].t_s, 0.1);
  EXPECT_EQ(log.measurements[2].anchor_id, 1);

  const std::vector<Anchor> sidecar = ReadLinkTrackAnchors(path + ".anchors.yaml");
  ASSERT_EQ(sidecar.size(), 3u);  // anchor 9 was never heard but is in the layout
  EXPECT_EQ(sidecar[2].id, 9);
  EXPECT_EQ(sidecar[2].p_WA, Eigen::Vector3d(3.0, 4.0, 2.0));
}

TEST(LinkTrackWriter, TakesAnchorPositionsFromMeasurementsWhenNotGiven) {
  const std::string path = testing::MakeTempDir() + "/seen.bin";
  LinkTrackWriter writer(path);
  Measurement m;
  m.anchor_id = 4;
  m.range_m = 2.0;
  m.rx_rssi_dbm = -80.0;
  m.fp_rssi_dbm = -82.0;
  m.p_WA = {0.1, 0.2, 2.7};
  writer.WriteTick(1.5, {0.0, 0.0, 0.0}, {m});
  writer.Commit();
  const std::vector<Anchor> anchors = ReadLinkTrackAnchors(LinkTrackAnchorsPath(path));
  ASSERT_EQ(anchors.size(), 1u);
  EXPECT_EQ(anchors[0].id, 4);
  EXPECT_EQ(anchors[0].p_WA, Eigen::Vector3d(0.1, 0.2, 2.7));  // shortest round-trip text
}

TEST(LinkTrackWriter, RejectsWhatTheFormatCannotCarry) {
  const std::string path = testing::MakeTempDir() + "/bad.bin";
  LinkTrackWriter writer(path);
  Measurement m;
  m.anchor_id = 256;
  m.range_m = 1.0;
  EXPECT_THROW(writer.WriteTick(0.0, Eigen::Vector3d::Zero(), {m}), InputError);
  EXPECT_THROW(writer.WriteTick(-1.0, Eigen::Vector3d::Zero(), {}), InputError);
  EXPECT_THROW(writer.WriteTick(kNaN, Eigen::Vector3d::Zero(), {}), InputError);
  EXPECT_THROW(writer.SetAnchors({{-3, Eigen::Vector3d::Zero()}}), InputError);
}

TEST(LinkTrackLog, EmptyFileIsAnErrorNamingTheFile) {
  const std::string path = testing::MakeTempDir() + "/empty.bin";
  testing::WriteFile(path, "");
  try {
    ReadLinkTrackLog(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadLinkTrackLog(path + ".missing"), InputError);
}

TEST(LinkTrackLog, GarbageFileGivesAnEmptyLogAndTheSkipCount) {
  const std::string path = testing::MakeTempDir() + "/garbage.bin";
  std::mt19937 rng(3);
  testing::WriteFile(path, Garbage(&rng, 4096));
  NodeFrame2StreamStats stats;
  const MeasurementLog log = ReadLinkTrackLog(path, &stats);
  EXPECT_TRUE(log.measurements.empty());
  EXPECT_TRUE(log.truth.empty());
  EXPECT_EQ(stats.frames_read, 0);
  EXPECT_EQ(stats.bytes_skipped, 4096);
}

// Table: a malformed sidecar and a piece of the message it must produce.
TEST(LinkTrackAnchors, BadSidecarRaisesInputErrorNamingFileAndField) {
  struct Row {
    const char* yaml;
    const char* message;
  };
  const Row rows[] = {
      {"", "expected a map"},
      {"anchors: 3\n", "anchors: expected a list"},
      {"format: other\nanchors: []\n", "format"},
      {"version: 2\nanchors: []\n", "version: expected 1"},
      {"anchors:\n  - {p_WA: [0, 0, 0]}\n", "id: missing"},
      {"anchors:\n  - {id: 1, p_WA: [0, 0]}\n", "p_WA: expected [x, y, z]"},
      {"anchors:\n  - {id: 1, p_WA: [0, zero, 0]}\n", ":2"},
      {"anchors:\n  - {id: 1, p_WA: [0, .nan, 0]}\n", "finite"},
      {"anchors:\n  - {id: 300, p_WA: [0, 0, 0]}\n", "0..255"},
      {"anchors:\n  - {id: 1, p_WA: [0, 0, 0]}\n  - {id: 1, p_WA: [1, 0, 0]}\n", "duplicate"},
      {"anchors: [\n", "invalid YAML"},
  };
  const std::string dir = testing::MakeTempDir();
  int i = 0;
  for (const Row& row : rows) {
    const std::string path = dir + "/s" + std::to_string(i++) + ".yaml";
    testing::WriteFile(path, row.yaml);
    try {
      ReadLinkTrackAnchors(path);
      ADD_FAILURE() << "no error for: " << row.yaml;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(row.message), std::string::npos) << "expected '" << row.message << "' in: " << what;
    }
  }
}

TEST(LinkTrackAnchors, RoundTripKeepsEveryBit) {
  const std::string path = testing::MakeTempDir() + "/a.yaml";
  const std::vector<Anchor> anchors = {{3, {0.1, -2.0 / 3.0, 1e-9}}, {0, {12.0, 0.0, -0.0}}};
  WriteLinkTrackAnchors(path, anchors);
  const std::vector<Anchor> back = ReadLinkTrackAnchors(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].id, 0);  // sorted by id
  EXPECT_EQ(back[0].p_WA, anchors[1].p_WA);
  EXPECT_EQ(back[1].p_WA, anchors[0].p_WA);
}

}  // namespace
}  // namespace uwb::core
