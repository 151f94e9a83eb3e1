// A run as a ROS 2 bag (io/ros2_bag.h): written by Ros2BagWriter, read back by ReadRos2BagLog, ours
// and "real" ones (no truth, no anchors, another package or topic), and the damage rule.
#include "io/ros2_bag.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/linktrack_log.h"
#include "io/mcap.h"
#include "io/ros2_messages.h"
#include "tests/testing/testing.h"

namespace uwb::io {
namespace {

using core::Condition;
using core::GroundTruth;
using core::Measurement;

const std::vector<core::Anchor> kAnchors = {{0, {0.0, 0.0, 2.5}}, {1, {8.0, 0.0, 2.5}}, {2, {8.0, 6.0, 2.5}},
                                            {3, {0.0, 6.0, 2.5}}};

struct Tick {
  double t_s;
  std::vector<Measurement> rows;
  std::vector<GroundTruth> truth;
  Eigen::Vector3d p_WT;
  double yaw_rad;
};

// Ticks of a tag moving along x at 1 m/s, anchors 0..3 heard (anchor 3 NLOS, condition hard).
std::vector<Tick> Ticks(int count) {
  std::vector<Tick> ticks;
  for (int k = 0; k < count; ++k) {
    Tick t;
    t.t_s = 0.02 * k;
    t.p_WT = {1.0 + t.t_s, 2.0, 0.8};
    t.yaw_rad = 0.3;
    for (const core::Anchor& a : kAnchors) {
      Measurement m;
      m.t_s = t.t_s;
      m.anchor_id = a.id;
      const double d = (a.p_WA - t.p_WT).norm();
      m.range_m = std::round((d + (a.id == 3 ? 0.731 : 0.012)) * 1000.0) / 1000.0;
      m.rx_rssi_dbm = -80.5 - a.id;
      m.fp_rssi_dbm = a.id == 3 ? -95.0 : -82.0;
      m.p_WA = a.p_WA;
      GroundTruth g;
      g.los = a.id == 3 ? 0 : 1;
      g.condition = a.id == 3 ? Condition::kNlosHard : Condition::kLos;
      g.true_range_m = d;
      g.p_WT = t.p_WT;
      g.tag_yaw_rad = t.yaw_rad;
      t.rows.push_back(m);
      t.truth.push_back(g);
    }
    ticks.push_back(t);
  }
  return ticks;
}

void WriteBag(const std::string& path, const Ros2BagWriterOptions& options, int ticks = 50, bool anchors = true) {
  Ros2BagWriter writer(path, options);
  if (anchors) writer.SetAnchors(kAnchors);
  for (const Tick& t : Ticks(ticks)) writer.WriteTick(t.t_s, {0.0, 0.0, 0.0}, t.rows, t.truth, t.p_WT, t.yaw_rad);
  writer.Commit();
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Ros2Bag, RoundTripGivesTheRowsTruthAndAnchorsBack) {
  const std::string dir = testing::MakeTempDir();
  Ros2BagWriterOptions options;
  options.epoch_ns = 1700000000ull * 1000000000ull;
  WriteBag(dir + "/run.mcap", options);
  std::string note;
  const core::MeasurementLog log = ReadRos2BagLog(dir + "/run.mcap", {}, &note);
  const std::vector<Tick> ticks = Ticks(50);
  ASSERT_EQ(log.measurements.size(), 50u * 4u);
  EXPECT_TRUE(log.columns.anchor_position);
  EXPECT_TRUE(log.columns.los);
  EXPECT_TRUE(log.columns.tag_position);
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    const Measurement& want = ticks[i / 4].rows[i % 4];
    const Measurement& got = log.measurements[i];
    EXPECT_NEAR(got.t_s, want.t_s, 1e-9) << "times are relative to the bag's epoch";
    EXPECT_EQ(got.anchor_id, want.anchor_id);
    EXPECT_EQ(got.range_m, want.range_m) << "a 1 mm range comes back as the same double";
    EXPECT_EQ(got.rx_rssi_dbm, want.rx_rssi_dbm);
    EXPECT_EQ(got.fp_rssi_dbm, want.fp_rssi_dbm);
    EXPECT_EQ(got.p_WA, want.p_WA);
    const GroundTruth& g = log.truth[i];
    EXPECT_EQ(g.los, ticks[i / 4].truth[i % 4].los);
    EXPECT_EQ(g.condition, ticks[i / 4].truth[i % 4].condition);
    EXPECT_DOUBLE_EQ(g.true_range_m, ticks[i / 4].truth[i % 4].true_range_m);
    EXPECT_NEAR((g.p_WT - ticks[i / 4].p_WT).norm(), 0.0, 1e-12);
    EXPECT_NEAR(g.tag_yaw_rad, 0.3, 1e-12);
  }
  EXPECT_NE(note.find("50 NodeFrame2 messages on /nlink_linktrack_nodeframe2, 200 ranges, with ground truth"),
            std::string::npos)
      << note;
}

TEST(Ros2Bag, SameRunGivesTheSameBytes) {
  const std::string dir = testing::MakeTempDir();
  WriteBag(dir + "/a.mcap", {});
  WriteBag(dir + "/b.mcap", {});
  EXPECT_EQ(testing::ReadFile(dir + "/a.mcap"), testing::ReadFile(dir + "/b.mcap"));
}

TEST(Ros2Bag, EveryMessageIsStampedAtTheEpochPlusTheSimulatedTime) {
  const std::string dir = testing::MakeTempDir();
  Ros2BagWriterOptions options;
  options.epoch_ns = 1234567890123456789ull;
  WriteBag(dir + "/run.mcap", options, 10);
  const McapFile bag = ReadMcap(dir + "/run.mcap");
  EXPECT_EQ(bag.profile, "ros2");
  ASSERT_EQ(bag.messages.size(), 10u * 3u + 1u);  // NodeFrame2, pose, labels per tick; one /tf_static
  for (const McapMessage& m : bag.messages) {
    EXPECT_EQ(m.log_time_ns, m.publish_time_ns);
    EXPECT_GE(m.log_time_ns, options.epoch_ns);
    const uint64_t offset_ns = m.log_time_ns - options.epoch_ns;
    EXPECT_EQ(offset_ns % 20000000ull, 0u) << "a 50 Hz tick";
    const McapChannel& channel = bag.channels.at(m.channel_id);
    if (channel.topic == "/uwb/ground_truth") {
      ros2::PoseStamped pose;
      ASSERT_TRUE(ros2::Decode(m.data.data(), m.data.size(), &pose, nullptr));
      EXPECT_EQ(ros2::TimeToNs(pose.header.stamp), m.log_time_ns);
      EXPECT_EQ(pose.header.frame_id, "map");
    }
    if (channel.topic == "/tf_static") {
      ros2::TfMessage tf;
      ASSERT_TRUE(ros2::Decode(m.data.data(), m.data.size(), &tf, nullptr));
      ASSERT_EQ(tf.transforms.size(), 4u);
      EXPECT_EQ(tf.transforms[2].child_frame_id, "uwb_anchor_2");
      EXPECT_EQ(tf.transforms[2].translation[0], 8.0);
      EXPECT_NE(channel.metadata.at("offered_qos_profiles").find("durability: 1"), std::string::npos)
          << "/tf_static is transient local, as rosbag2 records it";
    }
  }
}

TEST(Ros2Bag, RenamedTopicsAndPackageAreFoundAgain) {
  const std::string dir = testing::MakeTempDir();
  Ros2BagWriterOptions options;
  options.ros_msg_package = "nlink_parser";
  options.topics.nodeframe = "/robot1/uwb/nodeframe2";
  options.topics.ground_truth = "/robot1/truth";
  WriteBag(dir + "/run.mcap", options, 5);
  const McapFile bag = ReadMcap(dir + "/run.mcap");
  bool found = false;
  for (const auto& [id, schema] : bag.schemas) found = found || schema.name == "nlink_parser/msg/LinktrackNodeframe2";
  EXPECT_TRUE(found);
  const core::MeasurementLog log = ReadRos2BagLog(dir + "/run.mcap");
  EXPECT_EQ(log.measurements.size(), 20u);
  EXPECT_TRUE(log.columns.tag_position) << "the truth topic is found through the bag's metadata";
  BagReadOptions wrong;
  wrong.topic = "/robot2/uwb";
  const std::string error = ErrorOf([&] { ReadRos2BagLog(dir + "/run.mcap", wrong); });
  EXPECT_NE(error.find("no topic /robot2/uwb; the bag has: /robot1/uwb/nodeframe2"), std::string::npos) << error;
}

TEST(Ros2Bag, ARequestedTopicOfAnotherTypeIsRefused) {
  const std::string dir = testing::MakeTempDir();
  WriteBag(dir + "/run.mcap", {}, 5);
  BagReadOptions options;
  options.topic = "/uwb/ground_truth";
  const std::string error = ErrorOf([&] { ReadRos2BagLog(dir + "/run.mcap", options); });
  EXPECT_NE(error.find("topic /uwb/ground_truth: schema geometry_msgs/msg/PoseStamped is not a LinktrackNodeframe2"),
            std::string::npos)
      << error;
}

// A real robot's bag: only the driver's topic, no /tf_static, no truth. Positions come from --anchors.
TEST(Ros2Bag, ARealBagHasNoTruthAndTakesAnchorsFromAFile) {
  const std::string dir = testing::MakeTempDir();
  {
    McapWriter w(dir + "/real.mcap");
    const uint16_t schema =
        w.AddSchema(ros2::NodeFrame2SchemaName(), "ros2msg", ros2::NodeFrame2Definition());
    const uint16_t channel = w.AddChannel(schema, "/nlink_linktrack_nodeframe2", "cdr");
    std::vector<uint8_t> bytes;
    for (int k = 0; k < 3; ++k) {
      ros2::LinktrackNodeframe2 f;
      f.role = 2;
      for (int id = 0; id < 4; ++id) f.nodes.push_back({1, static_cast<uint8_t>(id), 3.5f + id, -85.0f, -80.5f});
      ros2::Encode(f, &bytes);
      w.WriteMessage(channel, k, 1700000000000000000ull + k * 20000000ull, 0, bytes.data(), bytes.size());
    }
    w.Commit();
  }
  const core::MeasurementLog bare = ReadRos2BagLog(dir + "/real.mcap");
  ASSERT_EQ(bare.measurements.size(), 12u);
  EXPECT_FALSE(bare.columns.anchor_position);
  EXPECT_FALSE(bare.columns.los);
  EXPECT_NEAR(bare.measurements[4].t_s, 1700000000.02, 1e-6) << "a real bag's times stay since the Unix epoch";
  EXPECT_EQ(bare.measurements[5].range_m, 4.5);
  WriteLinkTrackAnchors(dir + "/anchors.yaml", kAnchors);
  BagReadOptions options;
  options.anchors_path = dir + "/anchors.yaml";
  const core::MeasurementLog placed = ReadRos2BagLog(dir + "/real.mcap", options);
  EXPECT_TRUE(placed.columns.anchor_position);
  EXPECT_EQ(placed.measurements[6].p_WA, kAnchors[2].p_WA);
}

// The damage rule: damage before any intact message is an error; after intact messages, the intact ones
// are read and the rest counted.
TEST(Ros2Bag, DamageAfterIntactMessagesKeepsThemAndSaysWhatWasSkipped) {
  const std::string dir = testing::MakeTempDir();
  Ros2BagWriterOptions options;
  options.compression = McapCompression::kZstd;
  options.chunk_size_bytes = 16 * 1024;
  WriteBag(dir + "/run.mcap", options, 400);
  const std::string bytes = testing::ReadFile(dir + "/run.mcap");
  testing::WriteFile(dir + "/cut.mcap", bytes.substr(0, bytes.size() / 2));
  std::string note;
  const core::MeasurementLog log = ReadRos2BagLog(dir + "/cut.mcap", {}, &note);
  EXPECT_GT(log.measurements.size(), 0u);
  EXPECT_LT(log.measurements.size(), 400u * 4u);
  EXPECT_NE(note.find("truncated tail"), std::string::npos) << note;

  testing::WriteFile(dir + "/head.mcap", bytes.substr(0, 20));
  const std::string error = ErrorOf([&] { ReadRos2BagLog(dir + "/head.mcap"); });
  EXPECT_NE(error.find(dir + "/head.mcap"), std::string::npos) << error;
  testing::WriteFile(dir + "/notbag.mcap", "t_s,anchor_id\n0,1\n");
  EXPECT_NE(ErrorOf([&] { ReadRos2BagLog(dir + "/notbag.mcap"); }).find("bad magic"), std::string::npos);
}

TEST(Ros2Bag, BadOptionsAreRefusedNamingTheField) {
  Ros2BagWriterOptions o;
  std::string why;
  o.ros_msg_package = "Nlink-Parser";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("ros_msg_package"), std::string::npos) << why;
  o = {};
  o.topics.labels = "uwb/labels";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("labels topic: expected a ROS 2 topic name starting with '/'"), std::string::npos) << why;
  o = {};
  o.topics.ground_truth = o.topics.nodeframe;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("distinct"), std::string::npos) << why;
  o = {};
  o.topics.nodeframe = "/uwb/9lives";
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  EXPECT_TRUE(o.IsValid(&why)) << why;
}

TEST(Ros2Bag, NothingUnderTheFinalNameBeforeCommit) {
  const std::string dir = testing::MakeTempDir();
  {
    Ros2BagWriter writer(dir + "/run.mcap", {});
    const Tick t = Ticks(1)[0];
    writer.WriteTick(t.t_s, t.p_WT, t.rows, t.truth, t.p_WT, t.yaw_rad);
    EXPECT_FALSE(testing::FileExists(dir + "/run.mcap"));
  }
  EXPECT_FALSE(testing::FileExists(dir + "/run.mcap")) << "a writer destroyed without Commit leaves nothing";
}

TEST(Ros2Bag, BagInfoListsTopicsTypesAndCounts) {
  const std::string dir = testing::MakeTempDir();
  WriteBag(dir + "/run.mcap", {}, 7);
  const std::string info = FormatBagInfo(dir + "/run.mcap");
  EXPECT_NE(info.find("messages:  22"), std::string::npos) << info;
  EXPECT_NE(info.find("/nlink_linktrack_nodeframe2"), std::string::npos) << info;
  EXPECT_NE(info.find("nlink_parser_ros2_interfaces/msg/LinktrackNodeframe2"), std::string::npos) << info;
  EXPECT_NE(info.find("uwbsim_msgs/msg/RangeLabels"), std::string::npos) << info;
  EXPECT_NE(info.find("       7 msgs"), std::string::npos) << info;
}

}  // namespace
}  // namespace uwb::io

namespace uwb::io {
namespace {

// Other driver ports' layouts: a header first and a unix timestamp (nooploop's newer master, Porofly's
// ROS 2 port), or the ROS 1 names fpRssi/rxRssi. The bag embeds its own definition; the reader follows it.
const char* kHeaderFirstDefinition =
    "std_msgs/Header header\nint64 unix_timestamp\nuint8 role\nuint8 id\nuint32 local_time\nuint32 system_time\n"
    "float32 voltage\nfloat32[3] pos_3d\nfloat32[3] eop_3d\nfloat32[3] vel_3d\nfloat32[3] angle_3d\n"
    "float32[4] quaternion\nfloat32[3] imu_gyro_3d\nfloat32[3] imu_acc_3d\nLinktrackNode2[] nodes\n"
    "================================================================================\n"
    "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
    "================================================================================\n"
    "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"
    "================================================================================\n"
    "MSG: nlink_parser/LinktrackNode2\nuint8 role\nuint8 id\nfloat32 dis\nfloat32 fpRssi\nfloat32 rxRssi\n";

// CDR little-endian of one such message with `nodes` nodes (node k: id k, dis 2 + k, fp -90, rx -85.5).
std::vector<uint8_t> HeaderFirstMessage(int nodes) {
  std::vector<uint8_t> b = {0, 1, 0, 0};
  auto align = [&](size_t n) {
    while ((b.size() - 4) % n != 0) b.push_back(0);
  };
  auto put = [&](const void* p, size_t n) {
    align(n);
    const auto* bytes = static_cast<const uint8_t*>(p);
    b.insert(b.end(), bytes, bytes + n);
  };
  const int32_t sec = 1700000000;
  const uint32_t nanosec = 5, frame_id_length = 4;
  put(&sec, 4);
  put(&nanosec, 4);
  put(&frame_id_length, 4);
  b.insert(b.end(), {'u', 'w', 'b', 0});
  const int64_t unix_ms = 1700000000000;
  put(&unix_ms, 8);
  const uint8_t role = 2, id = 7;
  put(&role, 1);
  put(&id, 1);
  const uint32_t times[2] = {10, 20};
  put(&times[0], 4);
  put(&times[1], 4);
  const float zero = 0.0f;
  for (int k = 0; k < 1 + 3 * 4 + 4 + 3 + 3; ++k) put(&zero, 4);  // voltage .. imu_acc_3d
  const uint32_t count = static_cast<uint32_t>(nodes);
  put(&count, 4);
  for (int k = 0; k < nodes; ++k) {
    const uint8_t node_role = 1, node_id = static_cast<uint8_t>(k);
    const float values[3] = {2.0f + k, -90.0f, -85.5f};
    put(&node_role, 1);
    put(&node_id, 1);
    for (const float& v : values) put(&v, 4);
  }
  return b;
}

TEST(Ros2Bag, AnotherPortsLayoutIsReadByItsOwnSchema) {
  const std::string dir = testing::MakeTempDir();
  {
    McapWriter w(dir + "/port.mcap");
    const uint16_t schema = w.AddSchema("nlink_parser/msg/LinktrackNodeframe2", "ros2msg", kHeaderFirstDefinition);
    const uint16_t channel = w.AddChannel(schema, "/nlink_linktrack_nodeframe2", "cdr");
    for (int k = 0; k < 2; ++k) {
      const std::vector<uint8_t> bytes = HeaderFirstMessage(3);
      w.WriteMessage(channel, k, 1700000000000000000ull + k * 20000000ull, 0, bytes.data(), bytes.size());
    }
    w.Commit();
  }
  std::string note;
  const core::MeasurementLog log = ReadRos2BagLog(dir + "/port.mcap", {}, &note);
  ASSERT_EQ(log.measurements.size(), 6u) << note;
  EXPECT_EQ(log.measurements[4].anchor_id, 1);
  EXPECT_EQ(log.measurements[4].range_m, 3.0);
  EXPECT_EQ(log.measurements[4].fp_rssi_dbm, -90.0);
  EXPECT_EQ(log.measurements[4].rx_rssi_dbm, -85.5);
}

TEST(Ros2Bag, ASchemaWithoutNodesIsRefusedSayingWhatIsMissing) {
  const std::string dir = testing::MakeTempDir();
  {
    McapWriter w(dir + "/odd.mcap");
    const uint16_t schema =
        w.AddSchema("vendor/msg/LinktrackNodeframe2", "ros2msg", "uint8 id\nRange[] ranges\n====\nMSG: vendor/Range\nfloat32 d\n");
    const uint16_t channel = w.AddChannel(schema, "/nlink_linktrack_nodeframe2", "cdr");
    const std::vector<uint8_t> bytes = {0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0};
    w.WriteMessage(channel, 0, 1, 1, bytes.data(), bytes.size());
    w.Commit();
  }
  const std::string error = ErrorOf([&] { ReadRos2BagLog(dir + "/odd.mcap"); });
  EXPECT_NE(error.find("no array of nodes with fields id, dis, fp_rssi and rx_rssi"), std::string::npos) << error;
}

}  // namespace
}  // namespace uwb::io
