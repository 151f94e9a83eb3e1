#include "pipeline/generate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/error.h"
#include "core/linktrack.h"
#include "core/measurement_csv.h"
#include "core/sha256.h"
#include "io/run_metadata.h"
#include "sim/channel_model.h"
#include "sim/scene.h"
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
  // The sidecar vouches for the CSV's bytes (resume and merge check them).
  ASSERT_TRUE(m.data.has_value());
  EXPECT_EQ(*m.data, core::DigestFile(dir + "/run.csv"));
  EXPECT_TRUE(io::DataMatchesRunMetadata(m, dir + "/run.csv"));
  // The generator's tick schedule: 2 s at 50 Hz is ticks 0 .. 99 at k / 50 s.
  ASSERT_TRUE(m.tick_count.has_value());
  EXPECT_EQ(*m.tick_count, 100);
  EXPECT_EQ(m.t0_s, 0.0);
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

TEST(Generate, RandomizedRunRecordsItsDrawsWithinTheirRangesAndRepeatsBySeed) {
  const std::string a = testing::MakeTempDir(), b = testing::MakeTempDir();
  GenerateOptions o = Short(a + "/run.csv");
  o.randomize = true;
  Generate(o);
  o.out = b + "/run.csv";
  Generate(o);
  EXPECT_EQ(testing::ReadFile(a + "/run.csv"), testing::ReadFile(b + "/run.csv"));
  EXPECT_EQ(testing::ReadFile(a + "/run.csv.meta.json"), testing::ReadFile(b + "/run.csv.meta.json"));
  const io::RunMetadata m = io::ReadRunMetadata(a + "/run.csv.meta.json");
  EXPECT_TRUE(m.randomized);
  std::map<std::string, double> draws(m.randomization.begin(), m.randomization.end());
  EXPECT_EQ(draws.size(), m.randomization.size());  // each key drawn once
  // Ranges of sim/README.md "Domain randomization" (defaults fp_slope 1.13, sigma_los_m 0.034).
  ASSERT_TRUE(draws.count("fp_slope") && draws.count("mp_slope") && draws.count("mp_richness_db"));
  EXPECT_GE(draws["fp_slope"], 1.13 * 0.75 - 1e-4);
  EXPECT_LE(draws["fp_slope"], 1.13 * 1.12 + 1e-4);
  EXPECT_GE(draws["mp_richness_db"], -3.0);
  EXPECT_LE(draws["mp_richness_db"], 3.0);
  EXPECT_GE(draws["sigma_los_m"], 0.034 * 0.75 - 1e-5);
  EXPECT_LE(draws["sigma_los_m"], 0.034 * 1.5 + 1e-5);
  ASSERT_TRUE(draws.count("material.concrete.attenuation_db_per_m"));
  // Corridor layout 5: anchors 0..4 each get a delay offset and a gain.
  int anchors = 0;
  for (const auto& [key, value] : draws) {
    if (key.rfind("anchor_offset.", 0) == 0) {
      ++anchors;
      EXPECT_LT(std::abs(value), 0.2) << key;
    }
    if (key.rfind("anchor_gain_db.", 0) == 0) {
      EXPECT_LE(std::abs(value), 3.0) << key;
    }
  }
  EXPECT_EQ(anchors, 5);
  // Another seed draws other values; randomization off records none and gives other data.
  GenerateOptions other = o;
  other.seed = 5;
  other.out = b + "/seed5.csv";
  Generate(other);
  EXPECT_NE(io::ReadRunMetadata(b + "/seed5.csv.meta.json").randomization, m.randomization);
  GenerateOptions off = Short(b + "/off.csv");
  Generate(off);
  const io::RunMetadata plain = io::ReadRunMetadata(b + "/off.csv.meta.json");
  EXPECT_FALSE(plain.randomized);
  EXPECT_TRUE(plain.randomization.empty());
  EXPECT_NE(testing::ReadFile(a + "/run.csv"), testing::ReadFile(b + "/off.csv"));
}

TEST(Generate, ExplicitSetWinsOverARandomizedValue) {
  // Every channel key randomization draws, set back to its default, and every material set back to the
  // scene's value: the randomized run is then the plain run.
  const std::string dir = testing::MakeTempDir();
  GenerateOptions r = Short(dir + "/r.csv");
  r.randomize = true;
  Generate(r);
  const io::RunMetadata m = io::ReadRunMetadata(dir + "/r.csv.meta.json");
  GenerateOptions plain = Short(dir + "/plain.csv");
  Generate(plain);
  GenerateOptions undone = r;
  undone.out = dir + "/undone.csv";
  const sim::ChannelOptions defaults;
  const sim::Scene scene = sim::LoadScene("corridor");
  for (const auto& [key, value] : m.randomization) {
    std::string v = "0";
    if (key == "fp_slope") v = "1.13";
    if (key == "mp_slope") v = "1";
    if (key == "sigma_los_m") v = "0.034";
    if (key == "fp_sigma_los_db") v = "5.3";
    if (key == "fp_sigma_nlos_db") v = "6.59";
    if (key.rfind("material.", 0) == 0) {
      const std::string name = key.substr(9, key.find('.', 9) - 9);
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%.17g", scene.materials[scene.MaterialIndex(name)].attenuation_db_per_m);
      v = buffer;
    }
    undone.sets.emplace_back(key, v);
  }
  ASSERT_EQ(defaults.fp_slope, 1.13);
  Generate(undone);
  EXPECT_EQ(testing::ReadFile(dir + "/undone.csv"), testing::ReadFile(dir + "/plain.csv"));
  EXPECT_NE(testing::ReadFile(dir + "/r.csv"), testing::ReadFile(dir + "/plain.csv"));
}

TEST(Generate, EscortIsRecordedAndChangesTheData) {
  const std::string dir = testing::MakeTempDir();
  GenerateOptions alone = Short(dir + "/alone.csv");
  alone.scene = "office";  // the open room: the operator stands between the tag and anchors behind
  alone.layout = "";
  alone.trajectory = "train_los";
  alone.duration_s = 20.0;
  GenerateOptions o = alone;
  o.escort = true;
  o.out = dir + "/escort.csv";
  Generate(o);
  Generate(alone);
  EXPECT_TRUE(io::ReadRunMetadata(dir + "/escort.csv.meta.json").escort);
  EXPECT_FALSE(io::ReadRunMetadata(dir + "/alone.csv.meta.json").escort);
  EXPECT_TRUE(testing::ReadFile(dir + "/escort.csv") != testing::ReadFile(dir + "/alone.csv"));
}

TEST(Generate, DiffractionSetSwitchesTheEdgePathsOff) {
  const std::string dir = testing::MakeTempDir();
  GenerateOptions o = Short(dir + "/with.csv");
  o.scene = "lobby";
  o.layout = "";
  o.duration_s = 20.0;
  Generate(o);
  o.out = dir + "/without.csv";
  o.sets = {{"diffraction", "0"}};
  Generate(o);
  EXPECT_NE(testing::ReadFile(dir + "/with.csv"), testing::ReadFile(dir + "/without.csv"));
  EXPECT_EQ(io::ReadRunMetadata(dir + "/without.csv.meta.json").sets[0].first, "diffraction");
  o.sets = {{"diffraction", "maybe"}};
  EXPECT_THROW(Generate(o), core::InputError);
}

TEST(Generate, LinkTrackRunGetsMetadataToo) {
  const std::string dir = testing::MakeTempDir();
  GenerateOptions o = Short(dir + "/run.bin");
  o.format = DataFormat::kLinkTrack;
  Generate(o);
  EXPECT_EQ(io::ReadRunMetadata(dir + "/run.bin.meta.json").data_format, "linktrack");
  EXPECT_TRUE(testing::FileExists(dir + "/run.bin.anchors.yaml"));
}

// pos_3d is what the tag reports: its own NWLS fix, near the truth but not it; or zeros. The same seed as
// a CSV run gives the truth to compare with, tick by tick.
TEST(Generate, LinkTrackPos3dIsTheTagsOwnFixNeverTheTruth) {
  const std::string dir = testing::MakeTempDir();
  GenerateOptions o = Short(dir + "/run.csv");
  o.duration_s = 4.0;
  Generate(o);
  std::map<long, Eigen::Vector3d> truth_by_ms;
  const core::MeasurementLog csv = core::ReadMeasurementCsv(dir + "/run.csv");
  for (size_t i = 0; i < csv.measurements.size(); ++i) {
    truth_by_ms[std::lround(csv.measurements[i].t_s * 1000.0)] = csv.truth[i].p_WT;
  }
  o.format = DataFormat::kLinkTrack;
  o.out = dir + "/run.bin";
  Generate(o);
  const std::vector<core::NodeFrame2> frames = core::DecodeNodeFrame2Stream(testing::ReadFile(dir + "/run.bin"));
  ASSERT_FALSE(frames.empty());
  long compared = 0, exact = 0;
  std::vector<double> errors_m;
  for (const core::NodeFrame2& f : frames) {
    const auto it = truth_by_ms.find(static_cast<long>(f.system_time_ms));
    if (it == truth_by_ms.end() || f.nodes.size() < 3) continue;
    const double error_m = (f.pos_3d_m - it->second).head<2>().norm();
    errors_m.push_back(error_m);
    exact += error_m < 1e-3;
    ++compared;
  }
  ASSERT_GT(compared, 100);
  EXPECT_LT(exact, compared / 10) << "pos_3d equals the truth on most ticks: it must be the tag's own estimate";
  std::nth_element(errors_m.begin(), errors_m.begin() + errors_m.size() / 2, errors_m.end());
  EXPECT_LT(errors_m[errors_m.size() / 2], 1.0) << "the tag's fix is far from the truth (median error, metres)";
  o.linktrack_pos = TagPositionMode::kZero;
  o.out = dir + "/zero.bin";
  Generate(o);
  for (const core::NodeFrame2& f : core::DecodeNodeFrame2Stream(testing::ReadFile(dir + "/zero.bin"))) {
    ASSERT_EQ(f.pos_3d_m, Eigen::Vector3d::Zero());
  }
}

TEST(Generate, PeopleCountKeepsTheFirstNWalkersAndChangesTheRows) {
  const std::string dir = testing::MakeTempDir();
  GenerateOptions o = Short(dir + "/all.csv");
  o.scene = "lobby";  // three visitors
  o.layout = "";
  o.sets = {};
  o.duration_s = 20.0;
  Generate(o);
  o.people = 0;
  o.out = dir + "/none.csv";
  Generate(o);
  o.people = 3;
  o.out = dir + "/three.csv";
  Generate(o);
  EXPECT_EQ(io::ReadRunMetadata(dir + "/all.csv.meta.json").people, 3);
  EXPECT_EQ(io::ReadRunMetadata(dir + "/none.csv.meta.json").people, 0);
  EXPECT_EQ(testing::ReadFile(dir + "/three.csv"), testing::ReadFile(dir + "/all.csv")) << "3 of 3 is all";
  // Without the visitors, fewer paths are shadowed: fewer NLOS rows than with them.
  auto nlos = [](const std::string& path) {
    long n = 0;
    for (const core::GroundTruth& g : core::ReadMeasurementCsv(path).truth) n += g.los == 0;
    return n;
  };
  EXPECT_NE(testing::ReadFile(dir + "/none.csv"), testing::ReadFile(dir + "/all.csv"));
  EXPECT_LT(nlos(dir + "/none.csv"), nlos(dir + "/all.csv"));
  o.people = 4;
  o.out = dir + "/four.csv";
  try {
    Generate(o);
    FAIL() << "more people than the scene has accepted";
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("people"), std::string::npos) << what;
    EXPECT_NE(what.find("has 3 walking people"), std::string::npos) << what;
  }
  EXPECT_FALSE(testing::FileExists(dir + "/four.csv"));
}

TEST(Generate, AnchorPositionErrorMovesTheWrittenAnchorsByItsMagnitude) {
  const std::string dir = testing::MakeTempDir();
  GenerateOptions o = Short(dir + "/exact.csv");
  Generate(o);
  o.anchor_position_error_m = 0.25;
  o.out = dir + "/surveyed.csv";
  Generate(o);
  EXPECT_EQ(io::ReadRunMetadata(dir + "/surveyed.csv.meta.json").anchor_position_error_m, 0.25);
  EXPECT_EQ(io::ReadRunMetadata(dir + "/exact.csv.meta.json").anchor_position_error_m, 0.0);
  const core::MeasurementLog exact = core::ReadMeasurementCsv(dir + "/exact.csv");
  const core::MeasurementLog surveyed = core::ReadMeasurementCsv(dir + "/surveyed.csv");
  ASSERT_EQ(exact.measurements.size(), surveyed.measurements.size());
  ASSERT_FALSE(exact.measurements.empty());
  std::map<int, Eigen::Vector3d> moved;
  for (size_t i = 0; i < exact.measurements.size(); ++i) {
    const core::Measurement &a = exact.measurements[i], &b = surveyed.measurements[i];
    ASSERT_EQ(a.anchor_id, b.anchor_id);
    EXPECT_EQ(a.range_m, b.range_m) << "the simulation used the true anchors";
    EXPECT_EQ(exact.truth[i].true_range_m, surveyed.truth[i].true_range_m);
    EXPECT_NEAR((b.p_WA - a.p_WA).head<2>().norm(), 0.25, 1.5e-3);  // the CSV's 1 mm
    EXPECT_NEAR(b.p_WA.z(), a.p_WA.z(), 1e-9);
    moved[b.anchor_id] = b.p_WA - a.p_WA;
  }
  EXPECT_GE(moved.size(), 3u);
  o.anchor_position_error_m = -1.0;
  EXPECT_THROW(Generate(o), core::InputError);
}

TEST(Generate, PacketLossDropsAboutTheShareAsked) {
  const std::string dir = testing::MakeTempDir();
  GenerateOptions o = Short(dir + "/none.csv");
  o.duration_s = 20.0;
  o.sets = {};
  const long all = Generate(o).rows;
  o.sets = {{"packet_loss_probability", "0.3"}};
  o.out = dir + "/lossy.csv";
  const long kept = Generate(o).rows;
  ASSERT_GT(all, 2000);
  // Binomial: the kept share's SD is sqrt(0.3 * 0.7 / all) < 0.01; 4 SD.
  EXPECT_NEAR(static_cast<double>(kept) / all, 0.7, 0.04) << kept << " of " << all;
  EXPECT_EQ(io::ReadRunMetadata(dir + "/lossy.csv.meta.json").sets.at(0).first, "packet_loss_probability");
}

// An open 6 x 4 m room with no `materials:` (the library's concrete) and a 1 m path at 0.5 m/s: 2 s to
// its end.
std::string WriteOpenRoom(const std::string& dir, bool loop) {
  const std::string path = dir + "/room.yaml";
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f,
               "name: room\n"
               "walls:\n"
               "  - {from: [0, 0], to: [6, 0], thickness: 0.2, height: 3.0, material: concrete}\n"
               "anchor_layouts:\n"
               "  four: [{id: 1, position: [0.5, 0.5, 2.5]}, {id: 2, position: [5.5, 0.5, 2.5]},\n"
               "         {id: 3, position: [5.5, 3.5, 2.5]}, {id: 4, position: [0.5, 3.5, 2.5]}]\n"
               "trajectories:\n"
               "  line: {waypoints: [[2, 2], [3, 2]], speed: 0.5%s}\n",
               loop ? ", loop: true" : "");
  std::fclose(f);
  return path;
}

TEST(Generate, WarnsWhenTheDurationOutlastsATrajectoryThatDoesNotLoop) {
  const std::string dir = testing::MakeTempDir();
  std::vector<std::string> warnings;
  Messages messages;
  messages.warning = [&](const std::string& text) { warnings.push_back(text); };
  GenerateOptions o;
  o.scene = WriteOpenRoom(dir, /*loop=*/false);
  o.out = dir + "/run.csv";
  o.duration_s = 5.0;
  Generate(o, messages);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("duration_s 5 s outlasts trajectory line, which does not loop (loop: false): it reaches its "
                             "last waypoint (3, 2) at 2.0 s, so the robot stands parked there for the last 3.0 s (60 % of "
                             "the run)"),
            std::string::npos)
      << warnings[0];
  // One lap (duration 0), a duration within the path, or a looping path: no warning.
  for (const auto& [duration_s, loop] : std::vector<std::pair<double, bool>>{{0.0, false}, {1.5, false}, {5.0, true}}) {
    warnings.clear();
    o.scene = WriteOpenRoom(dir, loop);
    o.duration_s = duration_s;
    Generate(o, messages);
    EXPECT_TRUE(warnings.empty()) << duration_s << " s, loop " << loop << ": " << warnings.front();
  }
}

TEST(Generate, CountsTheShareOfTicksWithThreeAnchorsHeardAndThreeInLos) {
  // The office's test lap enters the meeting room, where the partition hides anchors: a mix of ticks.
  const std::string dir = testing::MakeTempDir();
  GenerateOptions o;
  o.scene = "office";
  o.trajectory = "test";
  o.duration_s = 40.0;
  o.out = dir + "/run.csv";
  const GenerateReport report = Generate(o);
  EXPECT_EQ(report.ticks, 2000);
  // Recounted from the rows written, grouped by tick time.
  const core::MeasurementLog log = core::ReadMeasurementCsv(o.out);
  std::map<double, std::pair<int, int>> per_tick;  // t_s -> (heard, LOS)
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    auto& [heard, los] = per_tick[log.measurements[i].t_s];
    ++heard;
    if (log.truth[i].los == 1) ++los;  // the label: condition kLos
  }
  long heard3 = 0, los3 = 0;
  for (const auto& [t, counts] : per_tick) {
    heard3 += counts.first >= 3;
    los3 += counts.second >= 3;
  }
  EXPECT_EQ(report.ticks_3_heard, heard3);
  EXPECT_EQ(report.ticks_3_los, los3);
  EXPECT_GT(report.ticks_3_heard, report.ticks_3_los);  // the meeting room: heard, but not in LOS
  EXPECT_GT(report.ticks_3_los, 0);
  char line[160];
  std::snprintf(line, sizeof line, "ticks with >= 3 anchors heard %ld (%.1f %%), with >= 3 LOS anchors heard %ld (%.1f %%)",
                heard3, 100.0 * heard3 / 2000, los3, 100.0 * los3 / 2000);
  ASSERT_GE(report.summary_lines.size(), 3u);
  EXPECT_EQ(report.summary_lines[2], std::string("  ") + line);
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
