// ROS 2 messages as bytes (io/ros2_messages.h): CDR round trips, golden bytes from an independent
// serializer, malformed buffers, the ros2msg definitions and the NodeFrame2 schema check.
#include "io/ros2_messages.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "tests/testing/testing.h"

namespace uwb::io::ros2 {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes FromHex(const std::string& hex) {
  Bytes out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

std::string ToHex(const Bytes& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::uint8_t b : bytes) {
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out;
}

template <typename Message>
Message DecodeOrFail(const Bytes& bytes) {
  Message m;
  std::string why;
  EXPECT_TRUE(Decode(bytes.data(), bytes.size(), &m, &why)) << why;
  return m;
}

template <typename Message>
Message RoundTrip(const Message& m) {
  Bytes bytes;
  Encode(m, &bytes);
  return DecodeOrFail<Message>(bytes);
}

// ---- The fixed messages of the golden tests: the same values as tests/mcap_js/golden_cdr.mjs ----------

LinktrackNodeframe2 GoldenFrame() {
  LinktrackNodeframe2 m;
  m.role = 2;
  m.id = 7;
  m.local_time = 123456;
  m.system_time = 4000000001u;
  m.voltage = 4.75f;
  m.pos_3d = {1.5f, -2.25f, 0.8f};
  m.eop_3d = {0.01f, 0.02f, 0.04f};
  m.vel_3d = {0.5f, 0.0f, -0.125f};
  m.angle_3d = {0.0f, 0.0f, 90.0f};
  m.quaternion = {0.5f, 0.5f, 0.5f, 0.5f};
  m.imu_gyro_3d = {0.1f, 0.2f, 0.3f};
  m.imu_acc_3d = {0.0f, 0.0f, 9.81f};
  m.nodes = {{1, 3, 4.25f, -81.5f, -78.0f}, {1, 250, 12.125f, -95.25f, -88.5f}};
  return m;
}

PoseStamped GoldenPose() {
  PoseStamped m;
  m.header = {{1700000000, 250000000}, "map"};
  m.position = {1.25, -3.5, 0.8};
  m.orientation_xyzw = {0.0, 0.0, 0.3826834323650898, 0.9238795325112867};
  return m;
}

RangeLabels GoldenLabels() {
  RangeLabels m;
  m.header = {{12, 20000000}, "map"};
  m.labels = {{0, true, 1, 3.217, 3.2}, {9, false, 3, 7.5, 6.875}};
  return m;
}

TfMessage GoldenTf() {
  TfMessage m;
  TransformStamped a;
  a.header.frame_id = "map";
  a.child_frame_id = "anchor_0";
  a.translation = {0.0, 0.0, 2.5};
  TransformStamped b = a;
  b.child_frame_id = "anchor_12";
  b.translation = {10.5, -4.0, 2.25};
  m.transforms = {a, b};
  return m;
}

// Produced once with the real serializer, from io/ros2_messages.cc's definitions:
//   tests/mcap_js/setup.sh /tmp/js &&
//   node /tmp/js/golden_cdr.mjs < defs.json
// where defs.json maps NodeFrame2SchemaName(), PoseStampedSchemaName(), RangeLabelsSchemaName() and
// TfMessageSchemaName() to their *Definition() texts. Node v20.20.2, @foxglove/rosmsg 5.0.5,
// @foxglove/rosmsg2-serialization 3.1.0 (MessageWriter, which writes through @foxglove/cdr 3.5.0).
constexpr const char* kGoldenFrameHex =
    "000100000207000040e2010001286bee000098400000c03f000010c0cdcc4c3f0ad7233c0ad7a33c0ad7233d0000003f"
    "00000000000000be00000000000000000000b4420000003f0000003f0000003f0000003fcdcccc3dcdcc4c3e9a99993e"
    "0000000000000000c3f51c410200000001030000000088400000a3c200009cc201fa0000000042410080bec20000b1c2";
constexpr const char* kGoldenPoseHex =
    "0001000000f1536580b2e60e040000006d617000000000000000f43f0000000000000cc09a9999999999e93f00000000"
    "00000000000000000000000063a9aea6e27dd83f468d32cf6b90ed3f";
constexpr const char* kGoldenLabelsHex =
    "000100000c000000002d3101040000006d617000020000000001010023dbf97e6abc09409a9999999999094009000300"
    "000000000000000000001e400000000000801b40";
constexpr const char* kGoldenTfHex =
    "00010000020000000000000000000000040000006d61700009000000616e63686f725f30000000000000000000000000"
    "000000000000000000000000000000000000044000000000000000000000000000000000000000000000000000000000"
    "0000f03f0000000000000000040000006d6170000a000000616e63686f725f3132000000000000000000254000000000"
    "000010c00000000000000240000000000000000000000000000000000000000000000000000000000000f03f";

// Two messages hold the same values when they encode to the same bytes (floats bit for bit). The golden
// tests pin Encode to an independent serializer, so this compares every field.
template <typename Message>
void ExpectSame(const Message& got, const Message& want) {
  Bytes got_bytes, want_bytes;
  Encode(got, &got_bytes);
  Encode(want, &want_bytes);
  EXPECT_EQ(ToHex(got_bytes), ToHex(want_bytes));
}

// ---- Time ---------------------------------------------------------------------------------------------

TEST(Ros2Time, SplitsNanosecondsIntoSecAndNanosecAndBack) {
  const Time t = TimeFromNs(1700000000250000001ull);
  EXPECT_EQ(t.sec, 1700000000);
  EXPECT_EQ(t.nanosec, 250000001u);
  EXPECT_EQ(TimeToNs(t), 1700000000250000001ull);
  EXPECT_EQ(TimeToNs(TimeFromNs(0)), 0u);
  EXPECT_EQ(TimeFromNs(999999999).sec, 0);
  EXPECT_EQ(TimeFromNs(999999999).nanosec, 999999999u);
}

// ---- Round trips --------------------------------------------------------------------------------------

TEST(Ros2Cdr, NodeFrame2RoundTripsTypicalEmptyAnd255NodeFrames) {
  ExpectSame(RoundTrip(GoldenFrame()), GoldenFrame());

  const LinktrackNodeframe2 empty;
  Bytes bytes;
  Encode(empty, &bytes);
  EXPECT_EQ(bytes.size(), 4u + 108u);  // header, 2 uint8 + pad, 2 uint32, 23 float32, the count 0
  ExpectSame(DecodeOrFail<LinktrackNodeframe2>(bytes), empty);

  LinktrackNodeframe2 full = GoldenFrame();
  full.nodes.clear();
  for (int i = 0; i < 255; ++i) {
    full.nodes.push_back({1, static_cast<std::uint8_t>(i), 0.5f + i, -80.0f - 0.25f * i, -70.0f - 0.125f * i});
  }
  Encode(full, &bytes);
  EXPECT_EQ(bytes.size(), 4u + 108u + 255u * 16u);
  ExpectSame(DecodeOrFail<LinktrackNodeframe2>(bytes), full);
}

TEST(Ros2Cdr, PoseStampedRoundTripsIncludingAnEmptyFrameId) {
  ExpectSame(RoundTrip(GoldenPose()), GoldenPose());
  PoseStamped empty;
  ExpectSame(RoundTrip(empty), empty);
}

TEST(Ros2Cdr, RangeLabelsRoundTripEmptyAndFull) {
  ExpectSame(RoundTrip(GoldenLabels()), GoldenLabels());
  RangeLabels many;
  many.header = {{1, 2}, "a frame id of odd length"};
  for (int i = 0; i < 255; ++i) {
    many.labels.push_back({static_cast<std::uint8_t>(i), i % 2 == 0, static_cast<std::uint8_t>(i % 4), 0.1 * i, 0.1 * i - 0.05});
  }
  ExpectSame(RoundTrip(many), many);
  ExpectSame(RoundTrip(RangeLabels{}), RangeLabels{});
}

TEST(Ros2Cdr, TfMessageRoundTripsEmptyAndFull) {
  ExpectSame(RoundTrip(GoldenTf()), GoldenTf());
  ExpectSame(RoundTrip(TfMessage{}), TfMessage{});
}

TEST(Ros2Cdr, EncodeClearsTheBufferAndReusesItsCapacity) {
  Bytes bytes(10000, 0xab);
  bytes.clear();
  const std::uint8_t* storage = bytes.data();
  const std::size_t capacity = bytes.capacity();
  Encode(GoldenFrame(), &bytes);
  EXPECT_EQ(ToHex(bytes), kGoldenFrameHex);
  Encode(GoldenPose(), &bytes);  // a second message into the same buffer: nothing of the first is left
  EXPECT_EQ(ToHex(bytes), kGoldenPoseHex);
  EXPECT_EQ(bytes.data(), storage);
  EXPECT_EQ(bytes.capacity(), capacity);
}

// ---- Golden bytes from @foxglove/rosmsg2-serialization ------------------------------------------------

TEST(Ros2Cdr, EncodeGivesTheBytesOfTheFoxgloveSerializer) {
  Bytes bytes;
  Encode(GoldenFrame(), &bytes);
  EXPECT_EQ(ToHex(bytes), kGoldenFrameHex);
  Encode(GoldenPose(), &bytes);
  EXPECT_EQ(ToHex(bytes), kGoldenPoseHex);
  Encode(GoldenLabels(), &bytes);
  EXPECT_EQ(ToHex(bytes), kGoldenLabelsHex);
  Encode(GoldenTf(), &bytes);
  EXPECT_EQ(ToHex(bytes), kGoldenTfHex);
}

TEST(Ros2Cdr, DecodeReadsTheBytesOfTheFoxgloveSerializer) {
  const auto frame = DecodeOrFail<LinktrackNodeframe2>(FromHex(kGoldenFrameHex));
  ExpectSame(frame, GoldenFrame());
  ASSERT_EQ(frame.nodes.size(), 2u);
  EXPECT_EQ(frame.system_time, 4000000001u);
  EXPECT_EQ(frame.imu_acc_3d[2], 9.81f);
  EXPECT_EQ(frame.nodes[1].id, 250);
  EXPECT_EQ(frame.nodes[1].dis, 12.125f);
  EXPECT_EQ(frame.nodes[1].rx_rssi, -88.5f);

  const auto pose = DecodeOrFail<PoseStamped>(FromHex(kGoldenPoseHex));
  ExpectSame(pose, GoldenPose());
  EXPECT_EQ(pose.header.stamp.sec, 1700000000);
  EXPECT_EQ(pose.header.frame_id, "map");
  EXPECT_EQ(pose.position[2], 0.8);
  EXPECT_EQ(pose.orientation_xyzw[3], 0.9238795325112867);

  const auto labels = DecodeOrFail<RangeLabels>(FromHex(kGoldenLabelsHex));
  ExpectSame(labels, GoldenLabels());
  ASSERT_EQ(labels.labels.size(), 2u);
  EXPECT_TRUE(labels.labels[0].los);
  EXPECT_EQ(labels.labels[1].condition, 3);
  EXPECT_EQ(labels.labels[1].true_range_m, 6.875);

  const auto tf = DecodeOrFail<TfMessage>(FromHex(kGoldenTfHex));
  ExpectSame(tf, GoldenTf());
  ASSERT_EQ(tf.transforms.size(), 2u);
  EXPECT_EQ(tf.transforms[1].child_frame_id, "anchor_12");
  EXPECT_EQ(tf.transforms[1].translation[0], 10.5);
  EXPECT_EQ(tf.transforms[1].rotation_xyzw[3], 1.0);
}

// The golden pose with every value byte-swapped and the big-endian encapsulation id 00 00.
Bytes BigEndianGoldenPose() {
  Bytes le = FromHex(kGoldenPoseHex);
  Bytes be = le;
  be[1] = 0x00;
  auto swap = [&](std::size_t at, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) be[at + i] = le[at + n - 1 - i];
  };
  swap(4, 4);   // sec
  swap(8, 4);   // nanosec
  swap(12, 4);  // frame_id length; "map\0" at 16..19, the doubles 8-aligned after the header
  for (std::size_t at = 20; at < le.size(); at += 8) swap(at, 8);
  return be;
}

TEST(Ros2Cdr, DecodeAcceptsBigEndianEncapsulation) {
  ExpectSame(DecodeOrFail<PoseStamped>(BigEndianGoldenPose()), GoldenPose());
}

TEST(Ros2Cdr, DecodeIgnoresTrailingPadding) {
  Bytes bytes = FromHex(kGoldenLabelsHex);
  bytes.insert(bytes.end(), {0, 0, 0});
  ExpectSame(DecodeOrFail<RangeLabels>(bytes), GoldenLabels());
}

// ---- Malformed buffers --------------------------------------------------------------------------------

Bytes Patched(const char* hex, std::size_t at, const Bytes& with) {
  Bytes bytes = FromHex(hex);
  std::copy(with.begin(), with.end(), bytes.begin() + at);
  return bytes;
}

Bytes Truncated(const char* hex, std::size_t size) {
  Bytes bytes = FromHex(hex);
  bytes.resize(size);
  return bytes;
}

// Decode as M, the message itself dropped: the table rows below need only the verdict and the reason.
template <typename M>
bool DecodeAs(const Bytes& bytes, std::string* why) {
  M m;
  return Decode(bytes.data(), bytes.size(), &m, why);
}
using DecodeFn = bool (*)(const Bytes&, std::string*);
constexpr DecodeFn kFrame = DecodeAs<LinktrackNodeframe2>;
constexpr DecodeFn kPose = DecodeAs<PoseStamped>;
constexpr DecodeFn kLabels = DecodeAs<RangeLabels>;
constexpr DecodeFn kTf = DecodeAs<TfMessage>;

struct BadBuffer {
  const char* name;
  DecodeFn decode;
  Bytes bytes;
  const char* why;
};

TEST(Ros2Cdr, DecodeRefusesMalformedBuffersNamingTheByte) {
  const BadBuffer rows[] = {
      {"empty", kFrame, {}, "byte 0: 0 bytes, shorter than the 4-byte CDR encapsulation header"},
      {"short header", kPose, {0x00, 0x01, 0x00},
       "byte 0: 3 bytes, shorter than the 4-byte CDR encapsulation header"},
      {"XCDR2 encapsulation", kFrame, Patched(kGoldenFrameHex, 0, {0x00, 0x07}),
       "byte 0: encapsulation 00 07, expected 00 01 (CDR little-endian) or 00 00 (CDR big-endian)"},
      {"parameter-list encapsulation", kTf, Patched(kGoldenTfHex, 0, {0x00, 0x03}),
       "byte 0: encapsulation 00 03, expected 00 01 (CDR little-endian) or 00 00 (CDR big-endian)"},
      {"header only", kFrame, Truncated(kGoldenFrameHex, 4), "byte 4: uint8 past the end (4 bytes)"},
      {"fixed array cut", kFrame, Truncated(kGoldenFrameHex, 50), "byte 48: float32 past the end (50 bytes)"},
      {"node array cut", kFrame, Truncated(kGoldenFrameHex, 128),
       "byte 108: sequence length 2 past the end (128 bytes)"},
      {"last node cut", kFrame, Truncated(kGoldenFrameHex, 143), "byte 140: float32 past the end (143 bytes)"},
      {"absurd node count", kFrame, Patched(kGoldenFrameHex, 108, {0x00, 0x28, 0x6b, 0xee}),
       "byte 108: sequence length 4000000000 past the end (144 bytes)"},
      {"node count one too many", kFrame, Patched(kGoldenFrameHex, 108, {0x03}),
       "byte 108: sequence length 3 past the end (144 bytes)"},
      {"frame_id length past the end", kPose, Patched(kGoldenPoseHex, 12, {0xff, 0xff, 0xff, 0x7f}),
       "byte 12: string length 2147483647 past the end (76 bytes)"},
      {"frame_id length 0", kPose, Patched(kGoldenPoseHex, 12, {0x00}),
       "byte 12: string length 0, expected at least 1 (the terminating NUL)"},
      {"frame_id without its NUL", kPose, Patched(kGoldenPoseHex, 19, {'!'}),
       "byte 12: string of length 4 not NUL-terminated"},
      {"pose cut", kPose, Truncated(kGoldenPoseHex, 70), "byte 68: float64 past the end (70 bytes)"},
      {"bool not 0 or 1", kLabels, Patched(kGoldenLabelsHex, 25, {0x07}),
       "byte 25: bool value 7, expected 0 or 1"},
      {"absurd label count", kLabels, Patched(kGoldenLabelsHex, 20, {0xff, 0xff, 0xff, 0xff}),
       "byte 20: sequence length 4294967295 past the end (68 bytes)"},
      {"absurd transform count", kTf, Patched(kGoldenTfHex, 4, {0x00, 0x00, 0x00, 0x10}),
       "byte 4: sequence length 268435456 past the end (188 bytes)"},
      {"transforms cut", kTf, Truncated(kGoldenTfHex, 30), "byte 4: sequence length 2 past the end (30 bytes)"},
      {"child_frame_id past the end", kTf, Patched(kGoldenTfHex, 24, {0xff, 0xff, 0xff, 0x7f}),
       "byte 24: string length 2147483647 past the end (188 bytes)"},
  };
  for (const BadBuffer& row : rows) {
    std::string why;
    EXPECT_FALSE(row.decode(row.bytes, &why)) << row.name;
    EXPECT_EQ(why, row.why) << row.name;
  }
}

TEST(Ros2Cdr, DecodeRefusesEveryTruncationOfAGoldenMessage) {
  const std::pair<DecodeFn, const char*> goldens[] = {
      {kFrame, kGoldenFrameHex}, {kPose, kGoldenPoseHex}, {kLabels, kGoldenLabelsHex},
      {kTf, kGoldenTfHex}};
  for (const auto& [decode, hex] : goldens) {
    const Bytes full = FromHex(hex);
    for (std::size_t size = 0; size < full.size(); ++size) {
      // A copy of exactly `size` bytes, so that a read past it is a heap overflow the sanitizers see.
      const Bytes prefix(full.begin(), full.begin() + size);
      std::string why;
      EXPECT_FALSE(decode(prefix, &why)) << hex << " cut to " << size;
      EXPECT_EQ(why.rfind("byte ", 0), 0u) << why;
    }
  }
}

TEST(Ros2Cdr, DecodeWithoutAReasonPointerStillRefuses) {
  LinktrackNodeframe2 m;
  const Bytes bytes = Truncated(kGoldenFrameHex, 60);
  EXPECT_FALSE(Decode(bytes.data(), bytes.size(), &m, nullptr));
}

// ---- Definitions --------------------------------------------------------------------------------------

const std::string kDelimiter(80, '=');

// The "MSG: <type>" names of a complete definition's dependency blocks, in order; fails the test when a
// block is not "\n" + 80 '=' + "\nMSG: <type>\n", the form rosbag2 writes.
std::vector<std::string> DependencyNames(const std::string& definition) {
  std::vector<std::string> names;
  const std::string block = "\n" + kDelimiter + "\n";
  for (std::size_t at = definition.find(block); at != std::string::npos; at = definition.find(block, at + 1)) {
    const std::size_t line = at + block.size();
    EXPECT_EQ(definition.compare(line, 5, "MSG: "), 0) << definition.substr(line, 40);
    EXPECT_EQ(definition[at - 1], '\n') << "a blank line precedes each delimiter";
    names.push_back(definition.substr(line + 5, definition.find('\n', line) - line - 5));
  }
  EXPECT_EQ(definition.back(), '\n');
  return names;
}

// The text of one block: the top type's (type "") or that after "MSG: <type>\n", up to the next block.
std::string BlockText(const std::string& definition, const std::string& type) {
  const std::string block = "\n" + kDelimiter + "\n";
  std::size_t start = 0;
  if (!type.empty()) {
    const std::string head = block + "MSG: " + type + "\n";
    const std::size_t at = definition.find(head);
    if (at == std::string::npos) return "(no block " + type + ")";
    start = at + head.size();
  }
  const std::size_t end = definition.find(block, start);
  return definition.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

TEST(Ros2Definitions, SchemaNamesAreTheRos2TypeNames) {
  EXPECT_EQ(NodeFrame2SchemaName(), "nlink_parser_ros2_interfaces/msg/LinktrackNodeframe2");
  EXPECT_EQ(NodeFrame2SchemaName("my_nlink"), "my_nlink/msg/LinktrackNodeframe2");
  EXPECT_EQ(PoseStampedSchemaName(), "geometry_msgs/msg/PoseStamped");
  EXPECT_EQ(RangeLabelsSchemaName(), "uwbsim_msgs/msg/RangeLabels");
  EXPECT_EQ(TfMessageSchemaName(), "tf2_msgs/msg/TFMessage");
}

TEST(Ros2Definitions, DependenciesFollowInRosbag2Order) {
  using Names = std::vector<std::string>;
  EXPECT_EQ(DependencyNames(NodeFrame2Definition()), Names{"nlink_parser_ros2_interfaces/LinktrackNode2"});
  EXPECT_EQ(DependencyNames(NodeFrame2Definition("my_nlink")), Names{"my_nlink/LinktrackNode2"});
  EXPECT_EQ(DependencyNames(PoseStampedDefinition()),
            (Names{"geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion", "std_msgs/Header",
                   "builtin_interfaces/Time"}));
  EXPECT_EQ(DependencyNames(RangeLabelsDefinition()),
            (Names{"std_msgs/Header", "builtin_interfaces/Time", "uwbsim_msgs/RangeLabel"}));
  EXPECT_EQ(DependencyNames(TfMessageDefinition()),
            (Names{"geometry_msgs/TransformStamped", "geometry_msgs/Transform", "geometry_msgs/Quaternion",
                   "geometry_msgs/Vector3", "std_msgs/Header", "builtin_interfaces/Time"}));
  EXPECT_EQ(BlockText(TfMessageDefinition(), ""), "geometry_msgs/TransformStamped[] transforms\n");
  EXPECT_EQ(BlockText(NodeFrame2Definition(), "nlink_parser_ros2_interfaces/LinktrackNode2"),
            "uint8 role\nuint8 id\nfloat32 dis\nfloat32 fp_rssi\nfloat32 rx_rssi\n");
}

TEST(Ros2Definitions, UwbsimMsgsAreTheInterfacePackageFiles) {
  const std::string dir = testing::RepoPath("io/ros2/uwbsim_msgs/msg/");
  EXPECT_EQ(BlockText(RangeLabelsDefinition(), ""), testing::ReadFile(dir + "RangeLabels.msg"));
  EXPECT_EQ(BlockText(RangeLabelsDefinition(), "uwbsim_msgs/RangeLabel"), testing::ReadFile(dir + "RangeLabel.msg"));
}

TEST(Ros2Definitions, RangeLabelConstantsAreCoreConditionValues) {
  const std::string text = BlockText(RangeLabelsDefinition(), "uwbsim_msgs/RangeLabel");
  EXPECT_NE(text.find("uint8 UNKNOWN=0\n"), std::string::npos);
  EXPECT_NE(text.find("uint8 LOS=1\n"), std::string::npos);
  EXPECT_NE(text.find("uint8 NLOS_SOFT=2\n"), std::string::npos);
  EXPECT_NE(text.find("uint8 NLOS_HARD=3\n"), std::string::npos);
}

// ---- IsNodeFrame2Schema -------------------------------------------------------------------------------

TEST(Ros2NodeFrame2Schema, AcceptsOurDefinitionUnderAnyPackage) {
  std::string why;
  EXPECT_TRUE(IsNodeFrame2Schema(NodeFrame2SchemaName(), NodeFrame2Definition(), &why)) << why;
  EXPECT_TRUE(IsNodeFrame2Schema("nlink_parser/msg/LinktrackNodeframe2", NodeFrame2Definition("nlink_parser"), &why))
      << why;
}

TEST(Ros2NodeFrame2Schema, IgnoresCommentsBlankLinesConstantsAndQualifiedTypes) {
  const std::string definition =
      "# LinkTrack NodeFrame2\n\nuint8 ROLE_TAG=2\nuint8 role  # the tag's role\nuint8 id\r\nuint32 local_time\n"
      "uint32 system_time\nfloat32 voltage\nfloat32[3] pos_3d\nfloat32[3] eop_3d\nfloat32[3] vel_3d\n"
      "float32[3] angle_3d\nfloat32[4] quaternion\nfloat32[3] imu_gyro_3d\nfloat32[3] imu_acc_3d\n"
      "vendor_msgs/LinktrackNode2[] nodes\n" + kDelimiter + "\nMSG: vendor_msgs/msg/LinktrackNode2\n"
      "uint8 role\nuint8 id\nfloat32 dis 0.0\n  float32 fp_rssi\nstring NOTE = \"dBm # not a comment\"\n"
      "float32 rx_rssi\n";
  std::string why;
  EXPECT_TRUE(IsNodeFrame2Schema("vendor_msgs/msg/LinktrackNodeframe2", definition, &why)) << why;
}

TEST(Ros2NodeFrame2Schema, RefusesTheRos1FieldNamesNamingTheField) {
  std::string definition = NodeFrame2Definition("nlink_parser");
  definition.replace(definition.find("fp_rssi"), 7, "fpRssi");
  std::string why;
  EXPECT_FALSE(IsNodeFrame2Schema("nlink_parser/msg/LinktrackNodeframe2", definition, &why));
  EXPECT_EQ(why, "LinktrackNode2 field 4: expected float32 fp_rssi, got float32 fpRssi");
}

TEST(Ros2NodeFrame2Schema, RefusesOtherLayoutsWithTheFirstDifference) {
  const std::string ours = NodeFrame2Definition();
  struct Row {
    const char* name;
    std::string schema_name, definition, why;
  };
  const std::string name = NodeFrame2SchemaName();
  const Row rows[] = {
      {"another type", "nlink_parser/msg/LinktrackNodeframe3", ours,
       "schema name nlink_parser/msg/LinktrackNodeframe3 does not end in /msg/LinktrackNodeframe2"},
      {"a header first", name, "std_msgs/Header header\n" + ours,
       "LinktrackNodeframe2 field 1: expected uint8 role, got std_msgs/Header header"},
      {"a wider type", name, std::string(ours).replace(ours.find("uint32 local_time"), 6, "uint64"),
       "LinktrackNodeframe2 field 3: expected uint32 local_time, got uint64 local_time"},
      {"a field more", name, std::string(ours).insert(ours.find("LinktrackNode2[] nodes\n") + 23, "int64 extra\n"),
       "LinktrackNodeframe2 field 14: unexpected int64 extra (expected 13 fields)"},
      {"no node definition", name, BlockText(ours, ""),
       "no \"MSG: <package>/LinktrackNode2\" definition in the schema"},
      {"a node field short", name, std::string(ours).erase(ours.find("float32 rx_rssi\n"), 16),
       "LinktrackNode2 field 5: expected float32 rx_rssi, got none (4 fields)"},
  };
  for (const Row& row : rows) {
    std::string why;
    EXPECT_FALSE(IsNodeFrame2Schema(row.schema_name, row.definition, &why)) << row.name;
    EXPECT_EQ(why, row.why) << row.name;
  }
  EXPECT_FALSE(IsNodeFrame2Schema(name, rows[1].definition, nullptr));
}

}  // namespace
}  // namespace uwb::io::ros2
