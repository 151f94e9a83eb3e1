#include "core/linktrack.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/testing/linktrack_golden.h"
#include "tests/testing/testing.h"

namespace uwb::core {
namespace {

using testing::FromHex;
using testing::Golden;
using testing::Garbage;
using testing::GoldenValues;
using testing::SyntheticFrame;

// The golden frame and its decoded values: tests/testing/linktrack_golden.h.

void ExpectSameFrame(const NodeFrame2& a, const NodeFrame2& b) {
  EXPECT_EQ(EncodeNodeFrame2(a), EncodeNodeFrame2(b));
  EXPECT_EQ(a.system_time_ms, b.system_time_ms);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    EXPECT_EQ(a.nodes[i].id, b.nodes[i].id);
    EXPECT_DOUBLE_EQ(a.nodes[i].dis_m, b.nodes[i].dis_m);
  }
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

}  // namespace
}  // namespace uwb::core
