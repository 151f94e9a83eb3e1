#include "io/run_metadata.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::io {
namespace {

RunMetadata Sample() {
  RunMetadata m;
  m.uwbsim_version = "0.1.0";
  m.scene = "corridor";
  m.scene_source = "corridor";
  m.layout = "9";
  m.trajectory = "test";
  m.seed = 18446744073709551615ULL;  // the largest seed survives
  m.duration_s = 12.5;
  m.rate_hz = 50.0;
  m.tick_count = 625;
  m.t0_s = 0.25;
  m.sets = {{"nlos_bias_scale", "2"}, {"material.concrete.relative_permittivity", "6"}};
  m.robot_urdf = "robots/diff_drive.urdf";
  m.tag_link = "uwb_tag";
  m.tag_z_m = 0.8375;
  m.data_format = "csv";
  m.randomized = true;
  m.escort = true;
  m.people = 2;
  m.anchor_position_error_m = 0.35;
  m.randomization = {{"fp_slope", 1.0123456789012345}, {"anchor_offset.3", -0.0215}};
  m.data = core::FileDigest{81234, std::string(64, 'a')};
  return m;
}

TEST(RunMetadata, RoundTripsEveryField) {
  const std::string path = testing::MakeTempDir() + "/run.csv.meta.json";
  WriteRunMetadata(path, Sample());
  const RunMetadata m = ReadRunMetadata(path);
  EXPECT_EQ(m.uwbsim_version, "0.1.0");
  EXPECT_EQ(m.scene, "corridor");
  EXPECT_EQ(m.scene_source, "corridor");
  EXPECT_EQ(m.layout, "9");
  EXPECT_EQ(m.trajectory, "test");
  EXPECT_EQ(m.seed, 18446744073709551615ULL);
  EXPECT_DOUBLE_EQ(m.duration_s, 12.5);
  EXPECT_DOUBLE_EQ(m.rate_hz, 50.0);
  ASSERT_TRUE(m.tick_count.has_value());
  EXPECT_EQ(*m.tick_count, 625);
  EXPECT_EQ(m.t0_s, 0.25);
  ASSERT_EQ(m.sets.size(), 2u);
  EXPECT_EQ(m.sets[1].first, "material.concrete.relative_permittivity");
  EXPECT_EQ(m.sets[1].second, "6");
  EXPECT_EQ(m.robot_urdf, "robots/diff_drive.urdf");
  EXPECT_EQ(m.tag_link, "uwb_tag");
  EXPECT_DOUBLE_EQ(m.tag_z_m, 0.8375);
  EXPECT_EQ(m.data_format, "csv");
  EXPECT_TRUE(m.randomized);
  EXPECT_TRUE(m.escort);
  ASSERT_EQ(m.randomization.size(), 2u);
  EXPECT_EQ(m.randomization[0].first, "fp_slope");
  EXPECT_EQ(m.randomization[0].second, 1.0123456789012345);  // exactly: shortest round-trip numbers
  EXPECT_EQ(m.randomization[1].first, "anchor_offset.3");
  EXPECT_EQ(m.randomization[1].second, -0.0215);
  EXPECT_EQ(m.people, 2);
  EXPECT_EQ(m.anchor_position_error_m, 0.35);
}

TEST(RunMetadata, SidecarWithoutRandomizationReadsAsNotRandomized) {
  std::string text = FormatRunMetadata(Sample());
  const size_t at = text.find(",\n  \"randomization\"");
  ASSERT_NE(at, std::string::npos);
  text = text.substr(0, at) + "\n}\n";
  const std::string path = testing::MakeTempDir() + "/old.meta.json";
  testing::WriteFile(path, text);
  const RunMetadata m = ReadRunMetadata(path);
  EXPECT_FALSE(m.randomized);
  EXPECT_FALSE(m.escort);
  EXPECT_TRUE(m.randomization.empty());
  EXPECT_EQ(m.people, -1);  // all the scene's people
  EXPECT_EQ(m.anchor_position_error_m, 0.0);
  EXPECT_EQ(m.data_format, "csv");
}

TEST(RunMetadata, SidecarWithoutTheTickScheduleLoadsWithoutOne) {
  // A sidecar written before the tick schedule existed: no t0_s, no tick_count.
  std::string text = FormatRunMetadata(Sample());
  for (const std::string key : {"\"t0_s\": 0.25,\n  ", "\"tick_count\": 625,\n  "}) {
    const size_t at = text.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    text.erase(at, key.size());
  }
  ASSERT_EQ(text.find("tick"), std::string::npos) << text;
  const std::string path = testing::MakeTempDir() + "/old.meta.json";
  testing::WriteFile(path, text);
  const RunMetadata m = ReadRunMetadata(path);
  EXPECT_FALSE(m.tick_count.has_value());
  EXPECT_DOUBLE_EQ(m.rate_hz, 50.0);
  EXPECT_DOUBLE_EQ(m.tag_z_m, 0.8375);
  // And a metadata without a schedule writes none.
  RunMetadata none = Sample();
  none.tick_count.reset();
  EXPECT_EQ(FormatRunMetadata(none).find("tick_count"), std::string::npos);
  EXPECT_EQ(FormatRunMetadata(none).find("t0_s"), std::string::npos);
}

TEST(RunMetadata, SameMetadataGivesSameBytes) {
  EXPECT_EQ(FormatRunMetadata(Sample()), FormatRunMetadata(Sample()));
  RunMetadata other = Sample();
  other.tag_z_m = 0.9;
  EXPECT_NE(FormatRunMetadata(other), FormatRunMetadata(Sample()));
}

TEST(RunMetadata, SidecarSitsBesideTheDataAndIsOptional) {
  const std::string dir = testing::MakeTempDir();
  EXPECT_EQ(RunMetadataPath(dir + "/a.csv"), dir + "/a.csv.meta.json");
  EXPECT_FALSE(ReadRunMetadataFor(dir + "/a.csv").has_value());
  WriteRunMetadata(RunMetadataPath(dir + "/a.csv"), Sample());
  ASSERT_TRUE(ReadRunMetadataFor(dir + "/a.csv").has_value());
  EXPECT_EQ(ReadRunMetadataFor(dir + "/a.csv")->layout, "9");
}

TEST(RunMetadata, BadSidecarNamesTheFileAndField) {
  const std::string good = FormatRunMetadata(Sample());
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  const std::vector<std::pair<std::string, std::string>> table = {
      {"{not json", "expected JSON run metadata"},
      {"[1, 2]", "expected a JSON object"},
      {replace("\"uwbsim-run-metadata\"", "\"something-else\""), "field 'format'"},
      {replace("\"version\": 1", "\"version\": 2"), "field 'version'"},
      {replace("\"tag_z_m\": 0.8375", "\"tag_z_m\": \"high\""), "field 'tag_z_m': expected a finite number"},
      {replace("\"tag_z_m\": 0.8375", "\"tag_z_m\": 1e308"), "field 'tag_z_m': expected a height in [-1e5, 1e5] m"},
      {replace("\"layout\": \"9\",", ""), "field 'layout'"},
      {replace("\"seed\": 18446744073709551615", "\"seed\": -1"), "field 'seed'"},
      {replace("\"key\": \"nlos_bias_scale\"", "\"key\": 3"), "sets[0]"},
      {replace("\"enabled\": true", "\"enabled\": 1"), "field 'randomization.enabled'"},
      {replace("\"escort\": true", "\"escort\": \"yes\""), "field 'escort'"},
      {replace("\"tick_count\": 625", "\"tick_count\": -1"), "field 'tick_count': expected an integer >= 0"},
      {replace("\"tick_count\": 625", "\"tick_count\": 62.5"), "field 'tick_count': expected an integer >= 0"},
      {replace("\"t0_s\": 0.25,", ""), "field 't0_s'"},
      {replace("\"t0_s\": 0.25", "\"t0_s\": \"soon\""), "field 't0_s': expected a finite number"},
      {replace("\"people\": 2", "\"people\": 1.5"), "field 'people'"},
      {replace("\"anchor_position_error_m\": 0.35", "\"anchor_position_error_m\": -1"), "field 'anchor_position_error_m'"},
      {replace("\"value\": -0.0215", "\"value\": \"small\""), "randomization.draws[1]"},
      {replace("\"draws\": [", "\"draws\": 5, \"x\": ["), "field 'randomization.draws'"},
      {replace("\"data_bytes\": 81234", "\"data_bytes\": -4"), "field 'data_bytes'"},
      {replace("\"data_bytes\": 81234,", ""), "field 'data_bytes'"},
      {replace(std::string(64, 'a'), std::string(63, 'a') + "A"), "field 'data_sha256': expected 64 lowercase hex digits"},
  };
  const std::string dir = testing::MakeTempDir();
  for (size_t i = 0; i < table.size(); ++i) {
    const std::string path = dir + "/bad" + std::to_string(i) + ".meta.json";
    testing::WriteFile(path, table[i].first);
    try {
      ReadRunMetadata(path);
      ADD_FAILURE() << "row " << i << " accepted";
    } catch (const core::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(table[i].second), std::string::npos) << "row " << i << ": " << what;
    }
  }
}

TEST(RunMetadata, RoundTripsTheDataDigest) {
  const std::string path = testing::MakeTempDir() + "/run.csv.meta.json";
  WriteRunMetadata(path, Sample());
  const RunMetadata m = ReadRunMetadata(path);
  ASSERT_TRUE(m.data.has_value());
  EXPECT_EQ(m.data->bytes, 81234u);
  EXPECT_EQ(m.data->sha256, std::string(64, 'a'));
  RunMetadata none = Sample();
  none.data.reset();
  EXPECT_EQ(FormatRunMetadata(none).find("data_sha256"), std::string::npos);
  EXPECT_FALSE(ParseRunMetadata(FormatRunMetadata(none), "none").data.has_value());
}

TEST(RunMetadata, TheDataMatchesOnlyAtItsExactSizeAndSha256) {
  const std::string dir = testing::MakeTempDir();
  const std::string data = dir + "/a.csv";
  testing::WriteFile(data, "t_s,range_m\n0.0,1.5\n");
  // SetRunMetadataFor records the file as it is now, never the digest `meta` was read with.
  SetRunMetadataFor(data, Sample());
  const RunMetadata m = ReadRunMetadata(RunMetadataPath(data));
  ASSERT_TRUE(m.data.has_value());
  EXPECT_EQ(m.data->bytes, 20u);
  EXPECT_TRUE(DataMatchesRunMetadata(m, data));
  testing::WriteFile(data, "t_s,range_m\n0.0,1.6\n");  // same size, one byte changed
  EXPECT_FALSE(DataMatchesRunMetadata(m, data));
  testing::WriteFile(data, "t_s,range_m\n0.0,1.5");  // truncated
  EXPECT_FALSE(DataMatchesRunMetadata(m, data));
  EXPECT_FALSE(DataMatchesRunMetadata(m, dir + "/missing.csv"));
  RunMetadata none = m;
  none.data.reset();
  testing::WriteFile(data, "t_s,range_m\n0.0,1.5\n");
  EXPECT_FALSE(DataMatchesRunMetadata(none, data)) << "a sidecar without a digest vouches for nothing";
}

}  // namespace
}  // namespace uwb::io
