// The worked example scenes/warehouse.yaml (walk-through: scenes/warehouse.md),
// through the CLI: it loads, its racks hide the north wall's anchors from the south aisle (and a copy
// without racks does not), the aisle sweep stays in the aisles, clear of the racks, through all five, and a
// coarse coverage map ranks wall_8 above wall_6 in the middle aisle, finds the south aisle degenerate, and
// finds layout-optimize's 12 anchors solving the aisles wall_8 does not.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "tests/testing/testing.h"

namespace uwb {
namespace {

using WarehouseExample = testing::UwbsimCliTest;

// "heard/no signal" of anchor `id` from generate's "per anchor (heard / no signal): 0:250/0 1:..." line;
// -1 when the anchor is not listed.
long HeardTicks(const std::string& out, int id) {
  const std::string line_key = "per anchor (heard / no signal):";
  const size_t line = out.find(line_key);
  if (line == std::string::npos) return -1;
  const std::string key = " " + std::to_string(id) + ":";
  const size_t at = out.find(key, line + line_key.size() - 1);
  if (at == std::string::npos || out.find('\n', line) < at) return -1;
  return std::strtol(out.c_str() + at + key.size(), nullptr, 10);
}

// The rack rows of scenes/warehouse.yaml: x 2.5 - 21.4, centred on these y, 1.1 m deep.
constexpr double kRackX0 = 2.5, kRackX1 = 21.4, kRackHalfDepth = 0.55;
constexpr double kRackY[] = {4.0, 8.0, 12.0, 16.0};

TEST_F(WarehouseExample, RacksHideTheNorthWallAnchorsFromTheSouthAisle) {
  const std::string scene = testing::RepoPath("scenes/warehouse.yaml");
  std::string out;
  // The first 2 s of the sweep: the robot enters the south aisle at (1.5, 1.8) heading east.
  ASSERT_EQ(Run("generate --scene " + scene + " --duration 2 --seed 1 --out " + dir_ + "/racks.csv", &out), 0) << out;
  EXPECT_NE(out.find("layout wall_6 (6 anchors), trajectory sweep"), std::string::npos) << out;
  EXPECT_GE(HeardTicks(out, 1), 95) << "anchor 1 is on the south aisle's own wall: " << out;
  // Anchors 3 (29.7, 19.7) and 4 (15, 19.7) are 18 - 30 m away behind four rows of racks.
  EXPECT_EQ(HeardTicks(out, 3), 0) << out;
  EXPECT_EQ(HeardTicks(out, 4), 0) << out;

  // The same building without its racks: the north wall is heard from there.
  std::string yaml = testing::ReadFile(scene);
  const size_t from = yaml.find("\nracks:\n");
  const size_t to = yaml.find("\nanchor_layouts:\n");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  ASSERT_LT(from, to);
  yaml.erase(from, to - from);
  testing::WriteFile(dir_ + "/no_racks.yaml", yaml);
  ASSERT_EQ(Run("generate --scene " + dir_ + "/no_racks.yaml --duration 2 --seed 1 --out " + dir_ + "/open.csv", &out), 0)
      << out;
  EXPECT_GT(HeardTicks(out, 4), 90) << out;
}

TEST_F(WarehouseExample, TheSweepDrivesEveryAisleClearOfTheRacks) {
  std::string out;
  // One lap (no --duration) at 5 Hz: the path is the same at any rate.
  ASSERT_EQ(Run("generate --scene " + testing::RepoPath("scenes/warehouse.yaml") + " --rate 5 --seed 1 --out " + dir_ +
                    "/sweep.csv", &out), 0) << out;
  EXPECT_NE(out.find("trajectory sweep, 120.90 s at 5 Hz"), std::string::npos) << out;

  std::istringstream csv(testing::ReadFile(dir_ + "/sweep.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  std::vector<std::string> header;
  {
    std::istringstream fields(line);
    std::string f;
    while (std::getline(fields, f, ',')) header.push_back(f);
  }
  int col_x = -1, col_y = -1;
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "tag_x") col_x = static_cast<int>(i);
    if (header[i] == "tag_y") col_y = static_cast<int>(i);
  }
  ASSERT_GE(col_x, 0);
  ASSERT_GE(col_y, 0);

  // The aisles' lanes (y of the sweep's aisles) and how many rows fall on each.
  const double lane_y[] = {1.8, 6.0, 10.0, 14.0, 18.2};
  int on_lane[5] = {0, 0, 0, 0, 0};
  long rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    std::string v;
    while (std::getline(fields, v, ',')) f.push_back(v);
    ASSERT_GT(f.size(), static_cast<size_t>(std::max(col_x, col_y)));
    const double x = std::stod(f[col_x]), y = std::stod(f[col_y]);
    ++rows;
    // Inside the shell (inner faces at 0.125 and 29.875 / 19.875) by the robot's 0.32 m radius.
    ASSERT_GE(x, 0.125 + 0.32) << line;
    ASSERT_LE(x, 23.5 - 0.06 - 0.32) << "west of the office: " << line;
    ASSERT_GE(y, 0.125 + 0.32) << line;
    ASSERT_LE(y, 19.875 - 0.32) << line;
    // Never over a rack's footprint widened by the robot's radius.
    for (double rack_y : kRackY) {
      const bool over = x > kRackX0 - 0.32 && x < kRackX1 + 0.32 && std::abs(y - rack_y) < kRackHalfDepth + 0.32;
      ASSERT_FALSE(over) << "row at y = " << rack_y << ": " << line;
    }
    // Between the rack ends (x 2.5 - 21.4) the robot is on one of the five lanes.
    if (x > kRackX0 && x < kRackX1) {
      bool on_a_lane = false;
      for (int k = 0; k < 5; ++k) {
        if (std::abs(y - lane_y[k]) < 1e-3) {
          ++on_lane[k];
          on_a_lane = true;
        }
      }
      EXPECT_TRUE(on_a_lane) << line;
    }
  }
  EXPECT_GT(rows, 500) << "at 5 Hz for 121 s, with >= 1 anchor heard most ticks";
  for (int k = 0; k < 5; ++k) EXPECT_GT(on_lane[k], 0) << "lane y = " << lane_y[k];
}

// zones.csv's `column` for `layout` and `zone`; NaN when the row or column is missing.
double ZoneValue(const std::string& zones_csv, const std::string& layout, const std::string& zone,
                 const std::string& column) {
  std::istringstream in(zones_csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::istringstream fields(line);
    std::string f;
    while (std::getline(fields, f, ',')) header.push_back(f);
  }
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    std::string v;
    while (std::getline(fields, v, ',')) f.push_back(v);
    if (f.size() != header.size() || f[0] != layout || f[1] != zone) continue;
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == column) return std::stod(f[i]);
    }
  }
  return std::nan("");
}

// A coarse map (2 m cells, one 0.5 s dwell each) of both layouts, against what the 0.5 m map measured
// (scenes/warehouse.md, section 2): the two anchors wall_8 adds at the ends of the middle aisle and on the
// short walls give more of the middle aisle and of the west cross aisle >= 3 anchors heard than wall_6;
// and the south aisle hears its own wall's three anchors everywhere, yet, those three being on one line,
// far fewer of its ticks give a fix.
TEST_F(WarehouseExample, Wall8HearsMoreOfTheMiddleAisleAndTheSouthAisleIsHeardButDegenerate) {
  const std::string d = dir_;
  std::string out;
  ASSERT_EQ(Run("generate --scene office --trajectory train_los --duration 6 --seed 3 --out " + d + "/los.csv", &out), 0) << out;
  ASSERT_EQ(Run("generate --scene office --trajectory train_nlos --duration 6 --seed 3 --out " + d + "/nlos.csv", &out), 0) << out;
  ASSERT_EQ(Run("train --data " + d + "/los.csv," + d + "/nlos.csv --features rx,fp,rssd,std --hidden 8 --epochs 2 --out " + d +
                    "/m.uwbmodel", &out), 0) << out;
  ASSERT_EQ(Run("coverage --quiet --scene " + testing::RepoPath("scenes/warehouse.yaml") + " --anchors wall_6,wall_8," +
                    testing::RepoPath("scenes/layouts/warehouse_optimized_12.yaml") + " --model " + d +
                    "/m.uwbmodel --grid 2 --draws 1 --dwell 0.5 --out " + d + "/cov", &out), 0) << out;
  const std::string zones = testing::ReadFile(d + "/cov/zones.csv");
  for (const char* zone : {"aisle_2_3", "west_cross_aisle"}) {
    const double six = ZoneValue(zones, "wall_6", zone, "heard3");
    const double eight = ZoneValue(zones, "wall_8", zone, "heard3");
    ASSERT_FALSE(std::isnan(six)) << zone << "\n" << zones;
    ASSERT_FALSE(std::isnan(eight)) << zone << "\n" << zones;
    EXPECT_LT(six + 0.2, eight) << zone << "\n" << zones;
  }
  const double heard = ZoneValue(zones, "wall_6", "south_aisle", "heard3");
  const double p_fix = ZoneValue(zones, "wall_6", "south_aisle", "p_fix");
  EXPECT_GE(heard, 0.95) << zones;
  EXPECT_LT(p_fix, heard - 0.4) << zones;
  // The walk-through's section 4: layout-optimize's 12 anchors (scenes/layouts/warehouse_optimized_12.yaml)
  // solve the aisles that wall_8 leaves unsolved.
  for (const char* zone : {"south_aisle", "aisle_1_2"}) {
    const double eight = ZoneValue(zones, "wall_8", zone, "p_fix");
    const double twelve = ZoneValue(zones, "optimized_12", zone, "p_fix");
    ASSERT_FALSE(std::isnan(twelve)) << zone << "\n" << zones;
    EXPECT_LT(eight + 0.3, twelve) << zone << "\n" << zones;
  }
}

}  // namespace
}  // namespace uwb
