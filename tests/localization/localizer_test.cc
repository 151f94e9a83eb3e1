#include "localization/localizer.h"

#include <gtest/gtest.h>

#include <functional>

#include "core/error.h"
#include "localization/epochs.h"
#include "log_builder.h"

namespace uwb::localization {
namespace {

using testing::AddEpoch;
using testing::EmptyLog;
using testing::RoomAnchors;

TEST(Localize, SolvesEveryEpochAndMeasuresErrorAgainstTruth) {
  core::MeasurementLog log = EmptyLog();
  const Eigen::Vector3d p0(2.0, 3.0, 0.2), p1(2.5, 3.2, 0.2);
  AddEpoch(&log, 0.0, p0, RoomAnchors(), {0, 1, 2, 3, 4});
  AddEpoch(&log, 0.1, p1, RoomAnchors(), {0, 1, 2, 3});
  const LocalizeRun run = Localize(log, {Method::kNwls, Method::kRobust}, {}, LocalizeOptions{});
  EXPECT_EQ(run.n_epochs, 2);
  EXPECT_DOUBLE_EQ(run.tag_z_m, 0.2);  // the truth's tag height
  ASSERT_EQ(run.results.size(), 4u);
  EXPECT_EQ(run.results[0].method, Method::kNwls);
  EXPECT_EQ(run.results[1].method, Method::kRobust);
  EXPECT_EQ(run.results[2].n_anchors, 4);
  for (const EpochResult& r : run.results) {
    ASSERT_EQ(r.status, SolveStatus::kOk);
    EXPECT_LT(r.error_m, 1e-6);
  }
  EXPECT_NEAR((run.results[3].p_WT - p1).norm(), 0.0, 1e-6);
}

TEST(Localize, ExplicitTagHeightIsUsedIn2d) {
  core::MeasurementLog log = EmptyLog();
  AddEpoch(&log, 0.0, Eigen::Vector3d(2.0, 3.0, 1.0), RoomAnchors(), {0, 1, 2, 3, 4});
  LocalizeOptions options;
  options.tag_z_m = 1.0;
  log.columns.tag_position = false;
  for (auto& t : log.truth) t.p_WT = Eigen::Vector3d::Constant(core::kNaN);
  const LocalizeRun run = Localize(log, {Method::kNwls}, {}, options);
  ASSERT_EQ(run.results[0].status, SolveStatus::kOk);
  EXPECT_NEAR((run.results[0].p_WT - Eigen::Vector3d(2.0, 3.0, 1.0)).norm(), 0.0, 1e-6);
  EXPECT_TRUE(std::isnan(run.results[0].error_m));  // no ground truth, no error
}

TEST(Localize, BadEpochsNeitherCrashNorCorruptTheNextInitialGuess) {
  // With only 2 iterations per epoch, an epoch converges only from a good seed. Epoch 2 jumps 40 m away
  // (not_converged); epochs 3-4 are unsolvable; epoch 5 returns to the first position and must converge
  // from epoch 1's estimate. Had a failed epoch's iterate become the seed, epoch 5 would fail too.
  const Eigen::Vector3d home(3.0, 4.0, 0.0);
  core::MeasurementLog log = EmptyLog();
  std::vector<Eigen::Vector3d> anchors = RoomAnchors();
  anchors.push_back({0, 0, 0});
  anchors.push_back({5, 0, 0});
  anchors.push_back({10, 0, 0});
  AddEpoch(&log, 1.0, home, anchors, {0, 1, 2, 3});
  AddEpoch(&log, 2.0, Eigen::Vector3d(45.0, -30.0, 0.0), anchors, {0, 1, 2, 3});
  AddEpoch(&log, 3.0, home, anchors, {0, 1});        // too few
  AddEpoch(&log, 4.0, home, anchors, {5, 6, 7});     // collinear
  AddEpoch(&log, 5.0, home, anchors, {0, 1, 2, 3});
  LocalizeOptions options;
  options.solver.max_iterations = 2;
  options.has_start = true;
  options.p_WT_start = home;
  const LocalizeRun run = Localize(log, {Method::kNwls}, {}, options);
  ASSERT_EQ(run.results.size(), 5u);
  EXPECT_EQ(run.results[0].status, SolveStatus::kOk);
  EXPECT_EQ(run.results[1].status, SolveStatus::kNotConverged);
  EXPECT_EQ(run.results[2].status, SolveStatus::kTooFewAnchors);
  EXPECT_EQ(run.results[3].status, SolveStatus::kDegenerate);
  for (int k = 1; k <= 3; ++k) {
    EXPECT_FALSE(run.results[k].p_WT.allFinite()) << k;
    EXPECT_TRUE(std::isnan(run.results[k].error_m)) << k;
  }
  ASSERT_EQ(run.results[4].status, SolveStatus::kOk);
  EXPECT_LT(run.results[4].error_m, 1e-6);
}

TEST(Localize, SeedsFromLinearizedMultilaterationWithoutStart) {
  core::MeasurementLog log = EmptyLog();
  AddEpoch(&log, 0.0, Eigen::Vector3d(8.0, 7.0, 0.0), RoomAnchors(), {0, 1, 2, 3, 4});
  LocalizeOptions options;
  options.solver.max_iterations = 2;  // only a close seed converges this fast
  const LocalizeRun run = Localize(log, {Method::kNwls}, {}, options);
  ASSERT_EQ(run.results[0].status, SolveStatus::kOk);
  EXPECT_LT(run.results[0].error_m, 1e-6);
}

TEST(Localize, OracleDownweightsTrueNlosRanges) {
  core::MeasurementLog log = EmptyLog();
  std::vector<Eigen::Vector3d> anchors = RoomAnchors();
  anchors.push_back({5.0, 9.0, 1.0});
  const Eigen::Vector3d p(4.0, 3.0, 0.0);
  AddEpoch(&log, 0.0, p, anchors, {0, 1, 2, 3, 4, 5});
  log.measurements[2].range_m += 2.5;  // NLOS excess delay
  log.truth[2].los = 0;
  const LocalizeRun run = Localize(log, {Method::kNwls, Method::kOracle}, {}, LocalizeOptions{});
  ASSERT_EQ(run.results[0].status, SolveStatus::kOk);
  ASSERT_EQ(run.results[1].status, SolveStatus::kOk);
  EXPECT_LT(run.results[1].error_m, 0.5 * run.results[0].error_m);
}

TEST(Localize, ModelWeightsReachWlsAndWlsPaper) {
  core::MeasurementLog log = EmptyLog();
  const Eigen::Vector3d p(4.0, 3.0, 0.0);
  AddEpoch(&log, 0.0, p, RoomAnchors(), {0, 1, 2, 3, 4});
  std::vector<double> p_los(log.measurements.size(), 1.0);
  const LocalizeRun run = Localize(log, {Method::kWls, Method::kWlsPaper}, p_los, LocalizeOptions{});
  EXPECT_LT(run.results[0].error_m, 1e-6);
  EXPECT_LT(run.results[1].error_m, 1e-6);
  p_los.assign(p_los.size(), 0.5);  // the paper's form halves every range: its fix moves
  const LocalizeRun halved = Localize(log, {Method::kWls, Method::kWlsPaper}, p_los, LocalizeOptions{});
  EXPECT_LT(halved.results[0].error_m, 1e-6);
  EXPECT_TRUE(halved.results[1].status != SolveStatus::kOk || halved.results[1].error_m > 0.1);
}

TEST(Localize, ThreeDimensionalRunUsesFullError) {
  core::MeasurementLog log = EmptyLog();
  const Eigen::Vector3d p(4.0, 3.0, 1.2);
  AddEpoch(&log, 0.0, p, RoomAnchors(), {0, 1, 2, 3, 4});
  LocalizeOptions options;
  options.solver.dims = 3;
  options.has_start = true;
  options.p_WT_start = Eigen::Vector3d(5.0, 4.0, 1.0);
  const LocalizeRun run = Localize(log, {Method::kNwls}, {}, options);
  ASSERT_EQ(run.results[0].status, SolveStatus::kOk);
  EXPECT_NEAR((run.results[0].p_WT - p).norm(), 0.0, 1e-6);
}

// Table of bad inputs: each row breaks a good log, or the call, and names the message it must produce.
struct BadInput {
  const char* name;
  std::function<void(core::MeasurementLog*, std::vector<Method>*, std::vector<double>*, LocalizeOptions*)> breaks;
  const char* message;
};

TEST(Localize, RefusesBadInputWithAClearMessage) {
  const std::vector<BadInput> table = {
      {"negative range", [](auto* log, auto*, auto*, auto*) { log->measurements[1].range_m = -0.5; },
       "test.csv: data row 2: range_m: expected a finite range >= 0 m"},
      {"NaN range", [](auto* log, auto*, auto*, auto*) { log->measurements[0].range_m = core::kNaN; },
       "range_m: expected a finite range >= 0 m"},
      {"duplicate anchor", [](auto* log, auto*, auto*, auto*) { log->measurements[1].anchor_id = 0; },
       "anchor 0 appears twice in one epoch"},
      {"wls without model", [](auto*, auto* methods, auto*, auto*) { *methods = {Method::kNwls, Method::kWls}; },
       "--methods wls: needs P(LOS) from a classifier"},
      {"wls-paper without model", [](auto*, auto* methods, auto*, auto*) { *methods = {Method::kWlsPaper}; },
       "--methods wls-paper: needs P(LOS)"},
      {"p_los size", [](auto*, auto*, auto* p_los, auto*) { p_los->assign(2, 0.5); },
       "P(LOS): expected one value per measurement (5), got 2"},
      {"p_los range", [](auto*, auto*, auto* p_los, auto*) { p_los->assign(5, 0.5); (*p_los)[3] = 1.5; },
       "data row 4: P(LOS): expected a probability in [0, 1]"},
      {"oracle without labels",
       [](auto* log, auto* methods, auto*, auto*) { *methods = {Method::kOracle}; log->truth[2].los = -1; },
       "oracle: expected a true LOS label"},
      {"no anchor positions", [](auto* log, auto*, auto*, auto*) { log->columns.anchor_position = false; },
       "anchor_x/anchor_y/anchor_z: expected anchor positions"},
      {"no time stamps", [](auto* log, auto*, auto*, auto*) { log->columns.t_s = false; },
       "t_s: expected a time stamp column"},
      {"no methods", [](auto*, auto* methods, auto*, auto*) { methods->clear(); }, "expected at least one method"},
      {"bad dims", [](auto*, auto*, auto*, auto* options) { options->solver.dims = 1; }, "dims: expected 2 or 3"},
      {"negative window", [](auto*, auto*, auto*, auto* options) { options->epoch_window_s = -1.0; },
       "epoch_window_s: expected a finite window >= 0 s"},
  };
  for (const BadInput& row : table) {
    core::MeasurementLog log = EmptyLog();
    AddEpoch(&log, 0.0, Eigen::Vector3d(2, 3, 0), RoomAnchors(), {0, 1, 2, 3, 4});
    std::vector<Method> methods = {Method::kNwls};
    std::vector<double> p_los;
    LocalizeOptions options;
    row.breaks(&log, &methods, &p_los, &options);
    try {
      Localize(log, methods, p_los, options);
      ADD_FAILURE() << row.name << ": expected InputError";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(row.message), std::string::npos)
          << row.name << ": got '" << e.what() << "'";
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << row.name << ": one line";
    }
  }
}

TEST(ParseMethodList, RefusesUnknownEmptyAndRepeatedNames) {
  EXPECT_EQ(ParseMethodList("nwls,wls-paper,wls,robust,oracle").size(), 5u);
  const std::vector<std::pair<const char*, const char*>> table = {
      {"nwls,lsq", "expected one of nwls, wls-paper, wls, robust, oracle, got 'lsq'"},
      {"nwls,,wls", "expected a comma-separated list"},
      {"", "expected a comma-separated list"},
      {"nwls,nwls", "method 'nwls' given twice"},
  };
  for (const auto& [list, message] : table) {
    try {
      ParseMethodList(list);
      ADD_FAILURE() << "'" << list << "': expected InputError";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace uwb::localization
