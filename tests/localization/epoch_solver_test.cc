#include "localization/epoch_solver.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace uwb::localization {
namespace {

// Anchors of a 10 m x 8 m room at three heights, so that 3-D is observable (not coplanar).
std::vector<Eigen::Vector3d> RoomAnchors() {
  return {{0.0, 0.0, 2.5}, {10.0, 0.0, 0.5}, {10.0, 8.0, 2.5}, {0.0, 8.0, 0.5}, {5.0, -1.0, 1.5}};
}

EpochProblem NoiseFree(const std::vector<Eigen::Vector3d>& anchors, const Eigen::Vector3d& p_WT) {
  EpochProblem problem;
  problem.p_WA = anchors;
  for (const auto& a : anchors) problem.range_m.push_back((p_WT - a).norm());
  problem.beta.assign(anchors.size(), 1.0);
  problem.tag_z_m = p_WT.z();
  return problem;
}

TEST(EpochSolver, RecoversExactPositionFromNoiseFreeRanges2d) {
  const Eigen::Vector3d p_true(3.2, 5.1, 0.3);
  EpochSolver solver(SolverOptions{});
  for (Method method : {Method::kNwls, Method::kWls, Method::kRobust, Method::kOracle}) {
    const EpochSolution s = solver.Solve(method, NoiseFree(RoomAnchors(), p_true), Eigen::Vector3d(6.0, 2.0, 0.0));
    ASSERT_EQ(s.status, SolveStatus::kOk) << MethodName(method);
    EXPECT_NEAR(s.p_WT.x(), p_true.x(), 1e-7) << MethodName(method);
    EXPECT_NEAR(s.p_WT.y(), p_true.y(), 1e-7) << MethodName(method);
    EXPECT_DOUBLE_EQ(s.p_WT.z(), p_true.z());  // 2-D keeps the known tag height
    EXPECT_EQ(s.n_anchors, 5);
    EXPECT_LT(s.objective, 1e-12);
  }
}

TEST(EpochSolver, RecoversExactPositionFromNoiseFreeRanges3d) {
  SolverOptions options;
  options.dims = 3;
  EpochSolver solver(options);
  const Eigen::Vector3d p_true(7.5, 2.25, 1.1);
  const EpochSolution s = solver.Solve(Method::kNwls, NoiseFree(RoomAnchors(), p_true), Eigen::Vector3d(5.0, 4.0, 0.8));
  ASSERT_EQ(s.status, SolveStatus::kOk);
  EXPECT_NEAR((s.p_WT - p_true).norm(), 0.0, 1e-7);
}

TEST(EpochSolver, WlsPaperObjectiveIsThePapersEquation) {
  EpochProblem problem;
  problem.p_WA = {{0.0, 0.0, 0.0}, {10.0, 0.0, 0.0}, {0.0, 10.0, 0.0}};
  problem.range_m = {5.0, 7.0, 8.0};
  problem.beta = {0.9, 0.5, 0.2};
  problem.tag_z_m = 0.0;
  // By hand at x = (3, 4): |x - X_i| = 5, sqrt(65), sqrt(45).
  const double expected = std::pow(0.9 * 5.0 - 5.0, 2) + std::pow(0.5 * 7.0 - std::sqrt(65.0), 2) +
                          std::pow(0.2 * 8.0 - std::sqrt(45.0), 2);
  SolverOptions options;
  EXPECT_NEAR(Objective(Method::kWlsPaper, problem, Eigen::Vector3d(3.0, 4.0, 0.0), options), expected, 1e-12);
  // The usual weighted residual differs: sum beta_i (d_i - |x - X_i|)^2.
  const double expected_wls = 0.9 * std::pow(5.0 - 5.0, 2) + 0.5 * std::pow(7.0 - std::sqrt(65.0), 2) +
                              0.2 * std::pow(8.0 - std::sqrt(45.0), 2);
  EXPECT_NEAR(Objective(Method::kWls, problem, Eigen::Vector3d(3.0, 4.0, 0.0), options), expected_wls, 1e-12);
}

TEST(EpochSolver, WlsPaperScalesTheRangeItself) {
  // If d_i = |x* - X_i| / beta_i, the paper's beta_i * d_i is the true distance: its minimum is x* exactly,
  // while plain least squares on the inflated ranges lands elsewhere.
  const Eigen::Vector3d p_true(4.0, 3.0, 1.0);
  EpochProblem problem = NoiseFree(RoomAnchors(), p_true);
  problem.beta = {1.0, 0.8, 0.9, 0.6, 1.0};
  for (size_t i = 0; i < problem.range_m.size(); ++i) problem.range_m[i] /= problem.beta[i];
  EpochSolver solver(SolverOptions{});
  const EpochSolution paper = solver.Solve(Method::kWlsPaper, problem, Eigen::Vector3d(5.0, 4.0, 0.0));
  ASSERT_EQ(paper.status, SolveStatus::kOk);
  EXPECT_NEAR((paper.p_WT - p_true).norm(), 0.0, 1e-7);
  const EpochSolution nwls = solver.Solve(Method::kNwls, problem, Eigen::Vector3d(5.0, 4.0, 0.0));
  ASSERT_EQ(nwls.status, SolveStatus::kOk);
  EXPECT_GT((nwls.p_WT - p_true).norm(), 0.3);
}

TEST(EpochSolver, WlsSolutionIsAStationaryPointOfItsObjective) {
  EpochProblem problem = NoiseFree(RoomAnchors(), Eigen::Vector3d(2.0, 6.0, 0.0));
  problem.range_m = {6.4, 10.2, 8.9, 2.6, 7.9};
  problem.beta = {0.9, 0.1, 0.7, 0.95, 0.3};
  SolverOptions options;
  EpochSolver solver(options);
  for (Method method : {Method::kWlsPaper, Method::kWls}) {
    const EpochSolution s = solver.Solve(method, problem, Eigen::Vector3d(3.0, 5.0, 0.0));
    ASSERT_EQ(s.status, SolveStatus::kOk);
    const double f0 = Objective(method, problem, s.p_WT, options);
    for (const Eigen::Vector3d& step : {Eigen::Vector3d(1e-3, 0, 0), Eigen::Vector3d(-1e-3, 0, 0),
                                       Eigen::Vector3d(0, 1e-3, 0), Eigen::Vector3d(0, -1e-3, 0)}) {
      EXPECT_GT(Objective(method, problem, s.p_WT + step, options), f0) << MethodName(method);
    }
  }
}

TEST(EpochSolver, WeightFloorKeepsRankWhenTheModelDistrustsAllButOneAnchor) {
  const Eigen::Vector3d p_true(3.0, 2.0, 0.0);
  EpochProblem problem = NoiseFree({{0.0, 0.0, 0.0}, {10.0, 0.0, 0.0}, {0.0, 8.0, 0.0}}, p_true);
  problem.beta = {1.0, 0.0, 0.0};
  SolverOptions options;  // floor 0.05
  const EpochSolution floored = EpochSolver(options).Solve(Method::kWls, problem, Eigen::Vector3d(4.0, 4.0, 0.0));
  ASSERT_EQ(floored.status, SolveStatus::kOk);
  EXPECT_NEAR((floored.p_WT - p_true).norm(), 0.0, 1e-7);
  EXPECT_LT(floored.condition_number, 100.0);
  // Without a meaningful floor the two zero-weight rows vanish and one range cannot fix (x, y).
  options.weight_floor = 1e-14;
  const EpochSolution unfloored = EpochSolver(options).Solve(Method::kWls, problem, Eigen::Vector3d(4.0, 4.0, 0.0));
  EXPECT_EQ(unfloored.status, SolveStatus::kDegenerate);
  EXPECT_FALSE(unfloored.p_WT.allFinite());
}

TEST(EpochSolver, OracleDropsNlosRangesWhenTheLosRangesAloneFix) {
  // 4 anchors in 2-D, one true NLOS range 3 m too long: three LOS ranges remain, enough for a fix.
  const Eigen::Vector3d p_true(4.0, 3.0, 0.0);
  EpochProblem problem = NoiseFree({{0.0, 0.0, 2.5}, {10.0, 0.0, 0.5}, {10.0, 8.0, 2.5}, {0.0, 8.0, 0.5}}, p_true);
  problem.range_m[2] += 3.0;
  problem.beta = {1.0, 1.0, 0.0, 1.0};
  const SolverOptions options;  // floor 0.05
  EpochSolver solver(options);
  const EpochSolution oracle = solver.Solve(Method::kOracle, problem, Eigen::Vector3d(5.0, 4.0, 0.0));
  const EpochSolution wls = solver.Solve(Method::kWls, problem, Eigen::Vector3d(5.0, 4.0, 0.0));
  ASSERT_EQ(oracle.status, SolveStatus::kOk);
  ASSERT_EQ(wls.status, SolveStatus::kOk);
  EXPECT_EQ(oracle.n_anchors, 4);
  const double e_oracle = (oracle.p_WT - p_true).norm();
  const double e_wls = (wls.p_WT - p_true).norm();
  EXPECT_LT(e_oracle, 1e-7);
  EXPECT_GT(e_wls, 0.05);  // the floored NLOS range still pulls wls off
  // The objective has no NLOS term: zero at the truth, where wls's floored term is 0.05 * 3^2.
  EXPECT_LT(Objective(Method::kOracle, problem, p_true, options), 1e-20);
  EXPECT_NEAR(Objective(Method::kWls, problem, p_true, options), 0.05 * 9.0, 1e-9);
}

TEST(EpochSolver, OracleKeepsTheFlooredNlosRangesWhenTooFewLosRangesRemain) {
  const SolverOptions options;
  EpochSolver solver(options);
  const Eigen::Vector3d p_true(4.0, 3.0, 0.0);
  // Two LOS ranges cannot fix (x, y): oracle falls back to the floored weights, exactly wls's objective.
  EpochProblem two_los = NoiseFree({{0.0, 0.0, 2.5}, {10.0, 0.0, 0.5}, {10.0, 8.0, 2.5}, {0.0, 8.0, 0.5}}, p_true);
  two_los.range_m[2] += 3.0;
  two_los.range_m[3] += 1.0;
  two_los.beta = {1.0, 1.0, 0.0, 0.0};
  const EpochSolution oracle = solver.Solve(Method::kOracle, two_los, Eigen::Vector3d(5.0, 4.0, 0.0));
  const EpochSolution wls = solver.Solve(Method::kWls, two_los, Eigen::Vector3d(5.0, 4.0, 0.0));
  ASSERT_EQ(oracle.status, SolveStatus::kOk);
  ASSERT_EQ(wls.status, SolveStatus::kOk);
  EXPECT_LT((oracle.p_WT - wls.p_WT).norm(), 1e-9);
  EXPECT_GT(Objective(Method::kOracle, two_los, p_true, options), 0.05 * 9.0);
  // Three LOS ranges from collinear anchors are not a fix either (their mirror image fits as well): the
  // floored NLOS range keeps the epoch solvable instead of degenerate.
  EpochProblem collinear_los =
      NoiseFree({{0.0, 0.0, 1.0}, {5.0, 0.0, 1.0}, {10.0, 0.0, 1.0}, {5.0, 8.0, 1.0}}, p_true);
  collinear_los.range_m[3] += 3.0;
  collinear_los.beta = {1.0, 1.0, 1.0, 0.0};
  const EpochSolution kept = solver.Solve(Method::kOracle, collinear_los, Eigen::Vector3d(5.0, 4.0, 0.0));
  ASSERT_EQ(kept.status, SolveStatus::kOk);
  EXPECT_GT(Objective(Method::kOracle, collinear_los, p_true, options), 0.05 * 9.0 - 1e-9);
  // In 3-D the same four anchors with three LOS ranges are one short of a fix: the floor applies again.
  SolverOptions three_d;
  three_d.dims = 3;
  EpochProblem four = NoiseFree({{0.0, 0.0, 2.5}, {10.0, 0.0, 0.5}, {10.0, 8.0, 2.5}, {0.0, 8.0, 0.5}}, p_true);
  four.range_m[2] += 3.0;
  four.beta = {1.0, 1.0, 0.0, 1.0};
  EXPECT_NEAR(Objective(Method::kOracle, four, p_true, three_d), 0.05 * 9.0, 1e-9);
  EXPECT_LT(Objective(Method::kOracle, four, p_true, options), 1e-20);  // the 2-D branch drops it
}

TEST(EpochSolver, RobustLossBeatsLeastSquaresWithAnNlosOutlier) {
  const Eigen::Vector3d p_true(4.0, 4.0, 0.0);
  std::vector<Eigen::Vector3d> anchors = {{0, 0, 0}, {10, 0, 0}, {10, 8, 0}, {0, 8, 0}, {5, -2, 0}, {5, 10, 0}};
  EpochProblem problem = NoiseFree(anchors, p_true);
  problem.range_m[1] += 3.0;  // one NLOS range, 3 m too long
  for (RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy}) {
    SolverOptions options;
    options.robust_loss = loss;
    EpochSolver solver(options);
    const EpochSolution nwls = solver.Solve(Method::kNwls, problem, Eigen::Vector3d(5.0, 5.0, 0.0));
    const EpochSolution robust = solver.Solve(Method::kRobust, problem, Eigen::Vector3d(5.0, 5.0, 0.0));
    ASSERT_EQ(nwls.status, SolveStatus::kOk);
    ASSERT_EQ(robust.status, SolveStatus::kOk);
    const double e_nwls = (nwls.p_WT - p_true).norm();
    const double e_robust = (robust.p_WT - p_true).norm();
    EXPECT_GT(e_nwls, 0.5);
    EXPECT_LT(e_robust, 0.5 * e_nwls);
  }
}

TEST(EpochSolver, TooFewAnchorsGivesStatusAndNoPosition) {
  EpochSolver solver2(SolverOptions{});
  EpochProblem two = NoiseFree({{0, 0, 0}, {10, 0, 0}}, Eigen::Vector3d(3, 3, 0));
  const EpochSolution s2 = solver2.Solve(Method::kNwls, two, Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(s2.status, SolveStatus::kTooFewAnchors);
  EXPECT_FALSE(s2.p_WT.allFinite());
  EXPECT_EQ(s2.n_anchors, 2);

  SolverOptions options3;
  options3.dims = 3;
  EpochSolver solver3(options3);
  EpochProblem three = NoiseFree({{0, 0, 0}, {10, 0, 1}, {0, 8, 2}}, Eigen::Vector3d(3, 3, 1));
  EXPECT_EQ(solver3.Solve(Method::kNwls, three, Eigen::Vector3d(1, 1, 1)).status, SolveStatus::kTooFewAnchors);
  EpochProblem none;
  EXPECT_EQ(solver3.Solve(Method::kNwls, none, Eigen::Vector3d(1, 1, 1)).status, SolveStatus::kTooFewAnchors);
}

TEST(EpochSolver, CollinearAnchorsAreDegenerate) {
  EpochSolver solver(SolverOptions{});
  EpochProblem line = NoiseFree({{0, 0, 0}, {3, 0, 1}, {6, 0, 2}, {9, 0, 0}}, Eigen::Vector3d(4, 3, 0));
  const EpochSolution s = solver.Solve(Method::kNwls, line, Eigen::Vector3d(4, 2, 0));
  EXPECT_EQ(s.status, SolveStatus::kDegenerate);
  EXPECT_FALSE(s.p_WT.allFinite());
  // Collinear anchors in 3-D leave a whole circle of solutions.
  SolverOptions options3;
  options3.dims = 3;
  EpochProblem line3 = NoiseFree({{0, 0, 2}, {3, 0, 2}, {6, 0, 2}, {9, 0, 2}}, Eigen::Vector3d(4, 3, 0.5));
  EXPECT_EQ(EpochSolver(options3).Solve(Method::kNwls, line3, Eigen::Vector3d(4, 2, 1)).status,
            SolveStatus::kDegenerate);
}

TEST(EpochSolver, CoplanarAnchorsAreDegenerateIn3d) {
  // Four anchors on a 2 m ceiling: the tag at z = 0.5 and its mirror at z = 3.5 fit equally well.
  SolverOptions options3;
  options3.dims = 3;
  EpochProblem plane = NoiseFree({{0, 0, 2}, {10, 0, 2}, {10, 8, 2}, {0, 8, 2}}, Eigen::Vector3d(4, 3, 0.5));
  const EpochSolution s = EpochSolver(options3).Solve(Method::kNwls, plane, Eigen::Vector3d(4, 2, 1));
  EXPECT_EQ(s.status, SolveStatus::kDegenerate);
  EXPECT_FALSE(s.p_WT.allFinite());
  // The same layout is fine in 2-D with the tag height known.
  ASSERT_EQ(EpochSolver(SolverOptions{}).Solve(Method::kNwls, plane, Eigen::Vector3d(4, 2, 0.5)).status, SolveStatus::kOk);
}

TEST(EpochSolver, FarTagSeesACompactLayoutAsIllConditioned) {
  // Anchors within 2 m, tag 300 m away: the range directions are nearly parallel.
  const std::vector<Eigen::Vector3d> compact = {{0, 0, 0}, {2, 0, 0}, {2, 1.8, 0}, {0, 1.8, 0}};
  EpochSolver solver(SolverOptions{});
  const EpochSolution near = solver.Solve(Method::kNwls, NoiseFree(compact, Eigen::Vector3d(3, 4, 0)), Eigen::Vector3d(2.5, 3, 0));
  ASSERT_EQ(near.status, SolveStatus::kOk);
  SolverOptions strict;
  strict.max_condition_number = 50.0;
  const EpochSolution far = EpochSolver(strict).Solve(Method::kNwls, NoiseFree(compact, Eigen::Vector3d(300, 40, 0)),
                                                      Eigen::Vector3d(290, 35, 0));
  EXPECT_GT(near.condition_number, 1.0);
  EXPECT_EQ(far.status, SolveStatus::kDegenerate);
  EXPECT_FALSE(far.p_WT.allFinite());
}

TEST(EpochSolver, IterationLimitGivesNotConverged) {
  SolverOptions options;
  options.max_iterations = 1;
  EpochSolver solver(options);
  const EpochSolution s =
      solver.Solve(Method::kNwls, NoiseFree(RoomAnchors(), Eigen::Vector3d(3, 5, 0)), Eigen::Vector3d(80.0, -60.0, 0.0));
  EXPECT_EQ(s.status, SolveStatus::kNotConverged);
  EXPECT_FALSE(s.p_WT.allFinite());
}

TEST(EpochSolver, InvalidOptionsAreRefused) {
  SolverOptions options;
  options.dims = 4;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("dims"), std::string::npos);
  EXPECT_THROW(EpochSolver{options}, core::InputError);
  options = SolverOptions{};
  options.weight_floor = 0.0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("weight_floor"), std::string::npos);
}

TEST(LinearizedMultilateration, IsExactOnNoiseFreeRanges) {
  const Eigen::Vector3d p_true(6.0, 1.5, 0.4);
  Eigen::Vector3d p;
  ASSERT_TRUE(LinearizedMultilateration(NoiseFree(RoomAnchors(), p_true), 2, &p));
  EXPECT_NEAR((p - p_true).norm(), 0.0, 1e-9);
  ASSERT_TRUE(LinearizedMultilateration(NoiseFree(RoomAnchors(), p_true), 3, &p));
  EXPECT_NEAR((p - p_true).norm(), 0.0, 1e-9);
  Eigen::Vector3d untouched(1, 2, 3);
  EXPECT_FALSE(LinearizedMultilateration(NoiseFree({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, p_true), 2, &untouched));
  EXPECT_EQ(untouched, Eigen::Vector3d(1, 2, 3));
}

}  // namespace
}  // namespace uwb::localization

namespace uwb::localization {
namespace {

TEST(EpochSolver, TinySolverAndGeneralCeresSolveReachTheSameMinimum) {
  EpochProblem problem;
  problem.p_WA = {{0.0, 0.0, 2.5}, {10.0, 0.0, 0.5}, {10.0, 8.0, 2.5}, {0.0, 8.0, 0.5}, {5.0, -1.0, 1.5}};
  problem.range_m = {6.4, 10.2, 8.9, 2.6, 7.9};
  problem.beta = {0.9, 0.1, 0.7, 0.95, 0.3};
  problem.tag_z_m = 0.2;
  SolverOptions general_options;
  general_options.small_problem_solver = false;
  EpochSolver tiny(SolverOptions{});
  EpochSolver general(general_options);
  for (Method method : {Method::kNwls, Method::kWlsPaper, Method::kWls, Method::kOracle}) {
    const EpochSolution a = tiny.Solve(method, problem, Eigen::Vector3d(3.0, 5.0, 0.0));
    const EpochSolution b = general.Solve(method, problem, Eigen::Vector3d(3.0, 5.0, 0.0));
    ASSERT_EQ(a.status, SolveStatus::kOk) << MethodName(method);
    ASSERT_EQ(b.status, SolveStatus::kOk) << MethodName(method);
    EXPECT_LT((a.p_WT - b.p_WT).norm(), 1e-7) << MethodName(method);
  }
}

}  // namespace
}  // namespace uwb::localization
