// Coverage of the built-in anchor layouts on their `test` trajectories (issue 10, item 4). The robot's
// tag height is known, so it localizes in 2-D and a tick has a fix when >= 3 anchors are heard. Two
// measures per layout, over one whole lap at 50 Hz (so every point of the trajectory counts):
//  - heard: ticks with >= 3 ranges out of the default channel model, what the localizer gets;
//  - in sight: ticks with >= 3 anchors whose straight path to the tag crosses no wall or obstacle other
//    than light glazing or partitions (at most kLightLossDb of material loss; people and the robot, which
//    move, are left to the heard measure). This is geometry only, so a layout that passes keeps its
//    coverage whatever the channel model does with blocked paths (diffraction, material spreads).
#include <gtest/gtest.h>

#include <cstdio>
#include <ostream>
#include <string>

#include "sim/channel_model.h"
#include "sim/generator.h"
#include "sim/robot.h"
#include "sim/scene.h"
#include "sim/world.h"

namespace uwb::sim {
namespace {

constexpr int kFixAnchors2d = 3;
constexpr double kMinCoverage = 0.98;
// Through-material loss of a light path, dB: the corridor's fire door (3 cm of glass) takes 0.45 dB and
// 12 cm of plasterboard 3.7 dB, while 15 cm of concrete takes 14.6 dB (scenes/README.md's material table).
// A path this light is within a few dB of LOS: at the corridor's longest range (about 40 m, first path
// near -99 dBm against the -118.5 dBm detection floor) it keeps over 13 dB of margin.
constexpr double kLightLossDb = 6.0;

struct BuiltInLayout {
  const char* scene;
  const char* layout;
  // The corridor's layouts exist to cover their scene. The office, lobby and apartment hide anchors behind walls on
  // purpose (their trajectories record NLOS), and the workshop and the boiler room behind metal machinery and plant,
  // so they are held to the heard measure only.
  bool in_sight_required;
};

void PrintTo(const BuiltInLayout& l, std::ostream* os) { *os << l.scene << " layout " << l.layout; }

struct Coverage {
  long ticks = 0;
  long heard_fix = 0;     // ticks with >= kFixAnchors2d ranges
  long in_sight_fix = 0;  // ticks with >= kFixAnchors2d anchors in sight
  double heard() const { return static_cast<double>(heard_fix) / static_cast<double>(ticks); }
  double in_sight() const { return static_cast<double>(in_sight_fix) / static_cast<double>(ticks); }
};

bool InSight(const Scene& scene, const World& world, const Eigen::Vector3d& p_WT, const Eigen::Vector3d& p_WA) {
  double loss_db = 0.0;
  for (const Crossing& c : world.CastDirect(p_WT, p_WA).crossings) {
    if (c.dynamic) continue;
    if (c.material_index < 0 || c.material_index >= static_cast<int>(scene.materials.size())) return false;
    loss_db += scene.materials[c.material_index].attenuation_db_per_m * c.thickness_m;
  }
  return loss_db <= kLightLossDb;
}

// One lap of `scene`'s test trajectory with anchor layout `layout`, the default channel and robot.
Coverage MeasureCoverage(const Scene& scene, const std::string& layout) {
  const RobotModel robot = LoadRobot(DefaultRobotPath());
  GeneratorOptions options;
  options.layout = layout;
  options.trajectory = "test";
  options.duration_s = 0.0;  // one whole lap
  Generator gen(scene, robot, ChannelOptions{}, options);
  Coverage c;
  Tick tick;
  while (gen.Next(&tick)) {
    ++c.ticks;
    if (static_cast<int>(tick.rows.size()) >= kFixAnchors2d) ++c.heard_fix;
    int in_sight = 0;
    for (const core::Anchor& a : gen.layout().anchors) in_sight += InSight(scene, gen.world(), tick.p_WT, a.p_WA);
    if (in_sight >= kFixAnchors2d) ++c.in_sight_fix;
  }
  return c;
}

class BuiltInCoverageTest : public ::testing::TestWithParam<BuiltInLayout> {};

TEST_P(BuiltInCoverageTest, TestTrajectoryHasAFixOnAtLeast98PercentOfTicks) {
  const Coverage c = MeasureCoverage(LoadScene(GetParam().scene), GetParam().layout);
  ASSERT_GT(c.ticks, 1000);  // a whole lap at 50 Hz: every built-in test lap is over 20 s
  char figures[256];
  std::snprintf(figures, sizeof figures, "%s layout %s: %ld ticks, >= 3 heard on %.2f %%, >= 3 in sight on %.2f %%",
                GetParam().scene, GetParam().layout, c.ticks, 100.0 * c.heard(), 100.0 * c.in_sight());
  RecordProperty("coverage", figures);
  std::printf("coverage: %s\n", figures);
  EXPECT_GE(c.heard(), kMinCoverage) << figures;
  if (GetParam().in_sight_required) {
    EXPECT_GE(c.in_sight(), kMinCoverage) << figures;
  }
}

INSTANTIATE_TEST_SUITE_P(Layouts, BuiltInCoverageTest,
                         ::testing::Values(BuiltInLayout{"office", "default", false},
                                           BuiltInLayout{"lobby", "default", false},
                                           BuiltInLayout{"corridor", "5", true}, BuiltInLayout{"corridor", "8", true},
                                           BuiltInLayout{"corridor", "9", true},
                                           BuiltInLayout{"apartment", "default", false},
                                           BuiltInLayout{"bedroom", "default", false},
                                           BuiltInLayout{"kitchen", "default", false},
                                           BuiltInLayout{"workshop", "default", false},
                                           BuiltInLayout{"boiler_room", "default", false}),
                         [](const ::testing::TestParamInfo<BuiltInLayout>& info) {
                           return std::string(info.param.scene) + "_" + info.param.layout;
                         });

// The measures can fail: three anchors deep in the corridor's branch are out of sight of the whole main
// corridor, most of the lap.
TEST(CoverageMeasure, AnchorsHiddenInTheBranchGiveNoFixInTheMainCorridor) {
  Scene scene = LoadScene("corridor");
  AnchorLayout hidden;
  hidden.name = "hidden";
  for (int id = 0; id < 3; ++id) {
    core::Anchor a;
    a.id = id;
    a.p_WA = Eigen::Vector3d(38.5, 20.0 + id, 2.5);
    hidden.anchors.push_back(a);
  }
  scene.layouts.push_back(hidden);
  const Coverage c = MeasureCoverage(scene, "hidden");
  EXPECT_LT(c.in_sight(), 0.5);
  EXPECT_LT(c.heard(), kMinCoverage);
}

}  // namespace
}  // namespace uwb::sim
