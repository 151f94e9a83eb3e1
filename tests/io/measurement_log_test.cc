#include "io/measurement_log.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/linktrack.h"
#include "io/linktrack_log.h"
#include "tests/testing/linktrack_golden.h"
#include "tests/testing/testing.h"

namespace uwb::io {
namespace {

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
