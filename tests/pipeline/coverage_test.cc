// pipeline::RunCoverage on small grids: the cells sampled and their statistics, layouts side by side, zone
// statistics, the same bytes for the same options (and any thread count), and the refused inputs.
#include "pipeline/coverage.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "tests/pipeline/tiny_model.h"
#include "tests/testing/testing.h"

namespace uwb::pipeline {
namespace {

using testing::ReadFile;

// A 10 x 6 m room of the built-in materials (no materials: table), a concrete wall across its west half, a
// ceiling beam, two zones, and two layouts: four corner anchors, and three anchors crowded in the east.
constexpr const char* kRoom =
    "name: room\n"
    "walls:\n"
    "  - {from: [0, 0], to: [10, 0], thickness: 0.2, height: 3.0, material: concrete}\n"
    "  - {from: [10, 0], to: [10, 6], thickness: 0.2, height: 3.0, material: concrete}\n"
    "  - {from: [10, 6], to: [0, 6], thickness: 0.2, height: 3.0, material: concrete}\n"
    "  - {from: [0, 6], to: [0, 0], thickness: 0.2, height: 3.0, material: concrete}\n"
    "  - {name: inner, from: [0.1, 3.0], to: [5.0, 3.0], thickness: 0.2, height: 3.0, material: concrete}\n"
    "obstacles:\n"  // a beam under the ceiling across the room, above the rays and the robot
    "  - {name: beam, type: box, center: [6.5, 3.0, 2.9], size: [0.3, 5.6, 0.2], material: plasterboard}\n"
    "anchor_layouts:\n"
    "  corners:\n"
    "    - {id: 0, position: [0.5, 0.5, 2.5]}\n"
    "    - {id: 1, position: [9.5, 0.5, 2.5]}\n"
    "    - {id: 2, position: [9.5, 5.5, 2.5]}\n"
    "    - {id: 3, position: [0.5, 5.5, 2.5]}\n"
    "  east:\n"
    "    - {id: 0, position: [9.5, 0.5, 2.5]}\n"
    "    - {id: 1, position: [9.5, 5.5, 2.5]}\n"
    "    - {id: 2, position: [8.0, 3.0, 2.5]}\n"
    "trajectories:\n"
    "  t: {waypoints: [[6, 1.5], [8, 1.5]], speed: 0.5}\n"
    "zones:\n"
    "  - {name: west_north, rect: [[0.2, 3.2], [5.0, 5.8]]}\n"
    "  - {name: east_half, rect: [[5.0, 0.2], [9.8, 5.8]]}\n";

class CoverageTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(uwb::testing::MakeTempDir());
    model_ = new std::string(testing_util::MakeTinyOfficeModel(*dir_));
    uwb::testing::WriteFile(*dir_ + "/room.yaml", kRoom);
  }
  CoverageOptions Options(const std::string& out) const {
    CoverageOptions o;
    o.scene = *dir_ + "/room.yaml";
    o.layouts = {"corners", "east"};
    o.model = *model_;
    o.grid_m = 1.0;
    o.draws = 1;
    o.dwell_s = 0.6;
    o.out = *dir_ + "/" + out;
    return o;
  }
  static std::string* dir_;
  static std::string* model_;
};
std::string* CoverageTest::dir_ = nullptr;
std::string* CoverageTest::model_ = nullptr;

TEST_F(CoverageTest, MapsEveryOpenCellOfEachLayoutWithZoneStatistics) {
  CoverageOptions o = Options("a");
  o.jobs = 1;
  const CoverageReport r = RunCoverage(o);
  EXPECT_EQ(r.nx, 10);
  EXPECT_EQ(r.ny, 6);
  // Cells sit at 0.5, 1.5, ... m, 0.4 m from the nearest wall surface, beyond the robot's radius (0.32 m),
  // and the beam at x = 6.5 m is above the robot (0.81 m): every cell is sampled and the flood fill crosses
  // under the beam (the narrow scene below has none).
  EXPECT_EQ(r.cells_sampled, 60);
  ASSERT_EQ(r.floors.size(), 2u);
  const CoverageStats& corners = r.floors[0];
  const CoverageStats& east = r.floors[1];
  EXPECT_EQ(corners.layout, "corners");
  EXPECT_EQ(corners.cells, r.cells_sampled);
  EXPECT_EQ(corners.ticks, static_cast<long>(r.cells_sampled) * 30);  // 0.6 s at 50 Hz
  EXPECT_GT(corners.heard3, 0.5);
  EXPECT_GT(corners.p_fix, 0.5);
  EXPECT_GT(corners.error_mean_m, 0.0);
  EXPECT_LT(corners.error_mean_m, 2.0);
  EXPECT_GE(corners.hdop_median, 0.7);  // 4 anchors round the tag: HDOP ~ 1
  EXPECT_LT(corners.hdop_median, 3.0);
  // Three anchors crowded in the east hear worse in the west, where the concrete wall shadows them.
  EXPECT_LT(east.p_fix, corners.p_fix);
  ASSERT_EQ(r.zones.size(), 4u);
  EXPECT_EQ(r.zones[0].zone, "west_north");
  EXPECT_EQ(r.zones[3].zone, "east_half");
  EXPECT_GT(r.zones[3].p_fix, r.zones[2].p_fix) << "the east layout serves its own half better than the west";
  for (const CoverageStats& z : r.zones) EXPECT_GT(z.cells, 5) << z.zone;

  const std::string csv = ReadFile(r.csv);
  EXPECT_EQ(csv.rfind("layout,x_m,y_m,heard,los,heard3,los3,hdop,p_fix,error_m,error_p95_m\ncorners,", 0), 0u);
  EXPECT_NE(csv.find("\neast,"), std::string::npos);
  EXPECT_NE(ReadFile(r.zones_csv).find("east,east_half,"), std::string::npos);
  ASSERT_EQ(r.pngs.size(), 5u);
  for (const std::string& png : r.pngs) EXPECT_TRUE(std::filesystem::is_regular_file(png)) << png;
  const nlohmann::json s = nlohmann::json::parse(ReadFile(r.summary_json));
  EXPECT_EQ(s["format"], "uwbsim-coverage");
  EXPECT_EQ(s["floor"][1]["layout"], "east");

  // The same options give the same bytes, with any thread count; another seed does not.
  CoverageOptions again = Options("b");
  again.jobs = 2;
  const CoverageReport b = RunCoverage(again);
  EXPECT_EQ(ReadFile(b.csv), csv);
  EXPECT_EQ(ReadFile(b.summary_json), ReadFile(r.summary_json));
  CoverageOptions other = Options("c");
  other.seed = 2;
  EXPECT_NE(ReadFile(RunCoverage(other).csv), csv);
}

TEST_F(CoverageTest, AnchorsFileIsALayoutBesideTheScenes) {
  uwb::testing::WriteFile(*dir_ + "/plan.yaml",
                          "anchor_layouts:\n  plan:\n    - {id: 0, position: [2, 1, 2.5]}\n"
                          "    - {id: 1, position: [8, 1, 2.5]}\n    - {id: 2, position: [5, 5, 2.5]}\n");
  CoverageOptions o = Options("plan");
  o.layouts = {"corners", *dir_ + "/plan.yaml"};
  const CoverageReport r = RunCoverage(o);
  ASSERT_EQ(r.floors.size(), 2u);
  EXPECT_EQ(r.floors[1].layout, "plan");
}

TEST_F(CoverageTest, RefusesBadInputNamingIt) {
  auto expect_error = [&](CoverageOptions o, const std::string& text) {
    try {
      RunCoverage(o);
      ADD_FAILURE() << "accepted; expected: " << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  CoverageOptions o = Options("bad");
  o.layouts = {"nine"};
  expect_error(o, "'nine' is neither a layout of scene room (corners, east) nor an anchors file");
  o = Options("bad");
  o.grid_m = 0.0;
  expect_error(o, "grid: expected 0.05..10 m");
  o = Options("bad");
  o.layouts = {"corners", "corners"};
  expect_error(o, "layout 'corners' is given twice");
  o = Options("bad");
  o.model = "";
  expect_error(o, "model: expected a model file for wls");
  o = Options("bad");
  o.method = core::Method::kOracle;
  expect_error(o, "oracle needs true labels");
  uwb::testing::WriteFile(*dir_ + "/inside.yaml",
                          "anchor_layouts:\n  inside:\n    - {id: 0, position: [2, 3.0, 2.5]}\n"
                          "    - {id: 1, position: [8, 1, 2.5]}\n    - {id: 2, position: [5, 5, 2.5]}\n");
  o = Options("bad");
  o.layouts = {*dir_ + "/inside.yaml"};
  expect_error(o, "anchor 0 is inside");
  // A room too narrow for the robot anywhere.
  uwb::testing::WriteFile(*dir_ + "/narrow.yaml",
                          "name: narrow\nwalls:\n"
                          "  - {from: [0, 0], to: [4, 0], thickness: 0.2, height: 3.0, material: concrete}\n"
                          "  - {from: [0, 0.5], to: [4, 0.5], thickness: 0.2, height: 3.0, material: concrete}\n"
                          "anchor_layouts:\n  a:\n    - {id: 0, position: [0.5, 0.25, 2.5]}\n"
                          "    - {id: 1, position: [2, 0.25, 2.5]}\n    - {id: 2, position: [3.5, 0.25, 2.5]}\n"
                          "trajectories:\n  t: {waypoints: [[-1, -1], [-2, -1]], speed: 0.5}\n");
  o = Options("bad");
  o.scene = *dir_ + "/narrow.yaml";
  o.layouts = {"a"};
  expect_error(o, "has no cell of 1.00 m where the robot (radius 0.32 m) can stand");
}

}  // namespace
}  // namespace uwb::pipeline
