// LinkTrack logs as files (io/linktrack_log.h): the anchor sidecar, frames to rows, the writer.
#include "io/linktrack_log.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/testing/linktrack_golden.h"
#include "tests/testing/testing.h"

namespace uwb::io {
namespace {

using core::InputError;
using core::kNaN;
using core::NodeFrame2StreamStats;
using testing::Garbage;
using testing::GoldenValues;
using testing::SyntheticFrame;
using core::NodeFrame2;
using core::NodeFrame2Node;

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

TEST(LinkTrackLog, GarbageFileIsAnInputErrorCarryingTheSkipCount) {
  const std::string path = testing::MakeTempDir() + "/garbage.bin";
  std::mt19937 rng(3);
  testing::WriteFile(path, Garbage(&rng, 4096));
  NodeFrame2StreamStats stats;
  try {
    ReadLinkTrackLog(path, &stats);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path + ": no intact NodeFrame2 frame with a range (0 frames read, ", 0), 0u) << what;
    EXPECT_NE(what.find("4096 of 4096 bytes skipped), expected at least one"), std::string::npos) << what;
  }
  EXPECT_EQ(stats.frames_read, 0);
  EXPECT_EQ(stats.bytes_skipped, 4096);
}

TEST(LinkTrackLog, DirectoryIsAnInputErrorSayingSo) {
  const std::string dir = testing::MakeTempDir();
  try {
    ReadLinkTrackLog(dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), (dir + ": is a directory, expected a file").c_str());
  }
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
      {"anchors:\n  - {id: 1, p_WA: [0, .nan, 0]}\n", ":2: anchors: p_WA: expected values in [-1e5, 1e5] m, got .nan"},
      {"anchors:\n  - {id: 1, p_WA: [0, 1e6, 0]}\n", ":2: anchors: p_WA: expected values in [-1e5, 1e5] m, got 1e6"},
      {"anchors:\n  - &a {id: 1, p_WA: [0, 0, 0]}\n", ":2: YAML anchor '&a' is not supported"},
      {"anchors:\n  - {id: !!int 1, p_WA: [0, 0, 0]}\n", ":2: YAML tag 'tag:yaml.org,2002:int' is not supported"},
      {"anchors: []\n---\nanchors: []\n", ":2: a second YAML document (after '---'), expected one document per file"},
      {"anchors:\n  - {id: 300, p_WA: [0, 0, 0]}\n", "0..255"},
      {"anchors:\n  - {id: 1, p_WA: [0, 0, 0]}\n  - {id: 1, p_WA: [1, 0, 0]}\n", "duplicate"},
      {"anchors: [\n", "invalid YAML"},
      {"format: uwbsim-linktrack-anchors\nformat: other\nanchors: []\n", ":2: duplicate key 'format' (first at line 1)"},
      {"anchors: []\nformta: x\n", ":2: unknown key 'formta' in the top level; expected one of: format, version, frame, anchors"},
      {"anchors:\n  - {id: 1, p_WA: [0, 0, 0], pos: 1}\n", ":2: unknown key 'pos' in anchors[0]; expected one of: id, p_WA"},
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
}  // namespace uwb::io
