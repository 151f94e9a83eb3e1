#include "pipeline/generate.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/measurement_csv.h"
#include "io/run_metadata.h"
#include "tests/testing/testing.h"

namespace uwb::pipeline {
namespace {

GenerateOptions Short(const std::string& out) {
  GenerateOptions o;
  o.scene = "corridor";
  o.layout = "5";
  o.trajectory = "test";
  o.duration_s = 2.0;
  o.seed = 4;
  o.sets = {{"nlos_bias_scale", "1.5"}};
  o.out = out;
  return o;
}

TEST(Generate, WritesTheRunMetadataBesideTheCsv) {
  const std::string dir = testing::MakeTempDir();
  const GenerateReport report = Generate(Short(dir + "/run.csv"));
  EXPECT_EQ(report.metadata_path, dir + "/run.csv.meta.json");
  const io::RunMetadata m = io::ReadRunMetadata(dir + "/run.csv.meta.json");
  EXPECT_EQ(m.scene, "corridor");
  EXPECT_EQ(m.scene_source, "corridor");
  EXPECT_EQ(m.layout, "5");
  EXPECT_EQ(m.trajectory, "test");
  EXPECT_EQ(m.seed, 4u);
  EXPECT_DOUBLE_EQ(m.duration_s, 2.0);
  EXPECT_DOUBLE_EQ(m.rate_hz, 50.0);
  ASSERT_EQ(m.sets.size(), 1u);
  EXPECT_EQ(m.sets[0].first, "nlos_bias_scale");
  EXPECT_EQ(m.sets[0].second, "1.5");
  EXPECT_EQ(m.robot_urdf, "robots/diff_drive.urdf");
  EXPECT_EQ(m.tag_link, "uwb_tag");
  EXPECT_EQ(m.data_format, "csv");
  EXPECT_EQ(m.uwbsim_version, std::string(Version()));
  // The recorded height is the height every row's true tag position has (a ground robot).
  const core::MeasurementLog log = core::ReadMeasurementCsv(dir + "/run.csv");
  ASSERT_FALSE(log.truth.empty());
  for (const core::GroundTruth& g : log.truth) EXPECT_NEAR(g.p_WT.z(), m.tag_z_m, 1e-4);
  EXPECT_GT(m.tag_z_m, 0.5);  // the mast tag of robots/diff_drive.urdf, not the floor
}

TEST(Generate, SameSeedGivesTheSameBytesInDataAndMetadata) {
  const std::string a = testing::MakeTempDir(), b = testing::MakeTempDir();
  Generate(Short(a + "/run.csv"));
  Generate(Short(b + "/run.csv"));
  EXPECT_EQ(testing::ReadFile(a + "/run.csv"), testing::ReadFile(b + "/run.csv"));
  EXPECT_EQ(testing::ReadFile(a + "/run.csv.meta.json"), testing::ReadFile(b + "/run.csv.meta.json"));
  GenerateOptions other = Short(b + "/other.csv");
  other.seed = 5;
  Generate(other);
  EXPECT_NE(testing::ReadFile(a + "/run.csv"), testing::ReadFile(b + "/other.csv"));
}

TEST(Generate, LinkTrackRunGetsMetadataToo) {
  const std::string dir = testing::MakeTempDir();
  GenerateOptions o = Short(dir + "/run.bin");
  o.format = DataFormat::kLinkTrack;
  Generate(o);
  EXPECT_EQ(io::ReadRunMetadata(dir + "/run.bin.meta.json").data_format, "linktrack");
  EXPECT_TRUE(testing::FileExists(dir + "/run.bin.anchors.yaml"));
}

TEST(Generate, BadSetNamesTheKeyWithoutCliWords) {
  GenerateOptions o = Short(testing::MakeTempDir() + "/run.csv");
  o.sets = {{"no_such_key", "1"}};
  try {
    Generate(o);
    FAIL() << "unknown key accepted";
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("set no_such_key=1", 0), 0u) << what;
    EXPECT_EQ(what.find("--"), std::string::npos) << "libraries name fields, not flags: " << what;
  }
  // Numbers are whole decimal fields, as everywhere else (core::ParseFiniteDouble): no hex, no spaces.
  o.sets = {{"material.concrete.reflection_loss_db", "0x8"}};
  EXPECT_THROW(Generate(o), core::InputError);
  o.sets = {{"material.concrete.reflection_loss_db", " 8"}};
  EXPECT_THROW(Generate(o), core::InputError);
  EXPECT_THROW(ParseSet("novalue"), core::InputError);
  EXPECT_EQ(ParseSet("a=b=c").second, "b=c");
}

}  // namespace
}  // namespace uwb::pipeline
