#include "io/measurement_log.h"

#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "core/measurement_csv.h"
#include "core/linktrack.h"
#include "io/linktrack_log.h"
#include "tests/testing/linktrack_golden.h"
#include "tests/testing/testing.h"

namespace uwb::io {
namespace {

using testing::Frame;
using testing::MixedStream;
using testing::RandomBytes;

TEST(LoadMeasurementLog, BinFileIsDecodedAsNodeFrame2WithSidecarAnchors) {
  const std::string path = testing::MakeTempDir() + "/log.bin";
  testing::WriteFile(path, MixedStream());
  WriteLinkTrackAnchors(LinkTrackAnchorsPath(path),
                              {{0, {0, 0, 2}}, {1, {4, 0, 2}}, {2, {4, 4, 2}}, {3, {0, 4, 2}}});
  const core::MeasurementLog log = LoadMeasurementLog(path);
  ASSERT_EQ(log.measurements.size(), 10u);
  EXPECT_EQ(log.truth.size(), 10u);
  EXPECT_TRUE(log.columns.anchor_position);
  EXPECT_DOUBLE_EQ(log.measurements[0].t_s, 0.1);
  EXPECT_DOUBLE_EQ(log.measurements[4].t_s, 0.3);  // the broken frame at 0.2 s was skipped
  EXPECT_DOUBLE_EQ(log.measurements[9].range_m, 2.5);
  EXPECT_EQ(log.measurements[2].p_WA, Eigen::Vector3d(4, 4, 2));
}

TEST(LoadMeasurementLog, HeaderBytesMakeAFrameFileWhateverItsName) {
  const std::string path = testing::MakeTempDir() + "/capture.dat";
  testing::WriteFile(path, core::EncodeNodeFrame2(Frame(5, 3)));
  EXPECT_TRUE(IsLinkTrackFile(path));
  EXPECT_EQ(LoadMeasurementLog(path).measurements.size(), 3u);
}

TEST(LoadMeasurementLog, GarbageBinIsAnInputErrorLikeAnEmptyCsv) {
  const std::string path = testing::MakeTempDir() + "/garbage.bin";
  testing::WriteFile(path, RandomBytes(1, 2000));
  try {
    LoadMeasurementLog(path);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": no intact NodeFrame2 frame with a range (", 0), 0u) << e.what();
  }
}

TEST(LoadMeasurementLog, DirectoryIsAnInputErrorSayingSo) {
  const std::string dir = testing::MakeTempDir();
  try {
    LoadMeasurementLog(dir);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), (dir + ": is a directory, expected a file").c_str());
  }
}

TEST(LoadMeasurementLog, EmptyBinIsAnInputErrorNamingTheFile) {
  const std::string path = testing::MakeTempDir() + "/empty.bin";
  testing::WriteFile(path, "");
  try {
    LoadMeasurementLog(path);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(LoadMeasurementLog, CsvIsStillReadAsAMeasurementCsv) {
  const std::string path = testing::MakeTempDir() + "/m.csv";
  testing::WriteFile(path, "t_s,anchor_id,range_m\n0.5,3,2.25\n");
  EXPECT_FALSE(IsLinkTrackFile(path));
  const core::MeasurementLog log = LoadMeasurementLog(path);
  ASSERT_EQ(log.measurements.size(), 1u);
  EXPECT_DOUBLE_EQ(log.measurements[0].range_m, 2.25);
}


TEST(LoadMeasurementLog, ReadsACsvByDefaultAndAStreamByNameOrHeader) {
  const std::string dir = testing::MakeTempDir();
  testing::WriteFile(dir + "/m.csv", "t_s,anchor_id,range_m\n0.0,1,2.5\n");
  std::string note = "untouched";
  const core::MeasurementLog csv = LoadMeasurementLog(dir + "/m.csv", &note);
  EXPECT_EQ(csv.measurements.size(), 1u);
  EXPECT_EQ(note, "untouched");  // no note for a CSV

  // The golden frame under a name without .bin is still recognised by its first two bytes.
  testing::WriteFile(dir + "/frames.dat", testing::Golden());
  EXPECT_TRUE(IsLinkTrackFile(dir + "/frames.dat"));
  const core::MeasurementLog frames = LoadMeasurementLog(dir + "/frames.dat", &note);
  EXPECT_EQ(frames.measurements.size(), 4u);
  EXPECT_NE(note.find("frames.dat: LinkTrack NodeFrame2:"), std::string::npos) << note;
  EXPECT_NE(note.find("; 4 rows"), std::string::npos) << note;
}

TEST(LoadMeasurementLog, EmptyCsvIsAnErrorNamingTheFile) {
  const std::string path = testing::MakeTempDir() + "/empty.csv";
  testing::WriteFile(path, "t_s,range_m\n");
  try {
    LoadMeasurementLog(path);
    FAIL() << "no rows accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uwb::io
