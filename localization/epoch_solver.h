#pragma once
// One epoch's position fix: a trust-region least-squares solve (Ceres, kept private) over the ranges to
// the anchors seen in that epoch, for any of the Methods in method.h.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/measurement.h"
#include "localization/method.h"

namespace uwb::localization {

enum class RobustLoss { kHuber, kCauchy };

// Options of EpochSolver (Ceres Solver::Options style: inline defaults plus IsValid).
struct SolverOptions {
  int dims = 2;                     // 2: solve (x, y) with the tag height known; 3: solve (x, y, z)
  // wls: beta_i is raised to at least this, so no range drops out. oracle: the same, but only on epochs
  // whose LOS ranges alone cannot fix (see Objective); otherwise its NLOS ranges weigh exactly 0.
  double weight_floor = 0.05;
  RobustLoss robust_loss = RobustLoss::kHuber;
  double robust_scale_m = 0.3;      // robust: residual (metres) where the loss leaves its quadratic part
  int max_iterations = 200;         // trust-region iterations per epoch (wls-paper converges linearly)
  // nwls / wls-paper / wls / oracle use ceres::TinySolver (Ceres' dense Levenberg-Marquardt for small
  // problems, ~1 us per epoch); false, or the robust method (which needs a loss function), uses
  // ceres::Solve with a LEVENBERG_MARQUARDT trust region and DENSE_QR.
  bool small_problem_solver = true;
  double function_tolerance = 1e-16;   // ceres::Solve: |d cost| / cost below this -> converged
  double gradient_tolerance = 1e-14;   // Ceres: max-norm of the projected gradient
  double parameter_tolerance = 1e-14;  // Ceres: |dx| / (|x| + tol), x in metres
  // Above this condition number of the (weighted) range Jacobian at the solution, the fix is reported as
  // "degenerate": a 1 cm range error would move the estimate by more than max_condition_number cm along
  // the weak direction.
  double max_condition_number = 1e4;
  // Below this ratio of the smallest to the largest singular value of the centred anchor coordinates
  // (x, y in 2-D; x, y, z in 3-D), the anchors are collinear (2-D) / coplanar (3-D): a mirror image of the
  // tag fits the ranges equally well, so the epoch is "degenerate" before any solve. (Coplanar anchors
  // are the usual ceiling layout: there, solve 2-D with the tag height known.)
  double min_anchor_spread_ratio = 1e-3;

  // False, with the reason in *why, for dims not 2 or 3, weight_floor outside (0, 1], non-positive scales,
  // tolerances or iteration counts.
  bool IsValid(std::string* why) const;
};

// The ranges of one epoch. Preconditions (checked with UWB_CHECK): p_WA and range_m have the same size;
// beta has that size too for methods that use weights (wls-paper, wls, oracle), values in [0, 1].
struct EpochProblem {
  std::vector<Eigen::Vector3d> p_WA;  // anchor positions in W, metres
  std::vector<double> range_m;        // measured ranges d_i, metres, finite and >= 0
  std::vector<double> beta;           // P(LOS) (or the 0/1 true label for oracle) per anchor
  double tag_z_m = 0.0;               // 2-D only: the known tag height in W, metres
};

// What one epoch yields. p_WT is set only when status == kOk; otherwise it is NaN (no invented position).
struct EpochSolution {
  SolveStatus status = SolveStatus::kNotConverged;
  Eigen::Vector3d p_WT = Eigen::Vector3d::Constant(core::kNaN);  // tag position in W, metres (2-D: z = tag_z_m)
  int n_anchors = 0;
  double condition_number = core::kNaN;  // of the weighted range Jacobian at the solution; NaN if not solved
  int iterations = 0;                    // trust-region iterations used
  double objective = core::kNaN;         // Objective() at the solution
};

// Solves epochs one after another. Reuses its Ceres options and cost functions between calls, so one
// solver per thread; not thread-safe.
class EpochSolver {
 public:
  // Throws core::InputError("solver options: <why>") when !options.IsValid().
  explicit EpochSolver(const SolverOptions& options);
  ~EpochSolver();
  EpochSolver(const EpochSolver&) = delete;
  EpochSolver& operator=(const EpochSolver&) = delete;

  // Minimises the method's objective from p_WT_initial (W, metres; 2-D uses its x, y only).
  // Returns kTooFewAnchors for fewer than dims + 1 anchors, kDegenerate for collinear (2-D) / coplanar
  // (3-D) anchors or a condition number above the limit, kNotConverged when Ceres does not report convergence.
  EpochSolution Solve(Method method, const EpochProblem& problem, const Eigen::Vector3d& p_WT_initial);

  const SolverOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The objective each method minimises, evaluated at p_WT (2-D: z replaced by problem.tag_z_m):
//   nwls       sum (d_i - |x - X_i|)^2
//   wls-paper  sum (beta_i d_i - |x - X_i|)^2                        (the paper's equation, verbatim)
//   wls/oracle sum max(beta_i, weight_floor) (d_i - |x - X_i|)^2
//   oracle, when the LOS ranges (beta_i > 0.5) alone make a fix (at least dims + 1, from anchors not
//              collinear in 2-D / coplanar in 3-D by min_anchor_spread_ratio): the NLOS terms weigh 0,
//              sum over LOS i of max(beta_i, weight_floor) (d_i - |x - X_i|)^2 (a perfect classifier's bound)
//   robust     sum 2 rho((d_i - |x - X_i|)^2)   with Ceres' Huber / Cauchy rho at robust_scale_m
// (Ceres minimises half of this; the factor does not move the minimum.)
double Objective(Method method, const EpochProblem& problem, const Eigen::Vector3d& p_WT,
                 const SolverOptions& options);

// Closed-form linearized multilateration: subtracting the mean of |x - X_i|^2 = d_i^2 over the anchors
// gives a linear system in x, solved by least squares (2-D: with z = tag_z_m). Unweighted. Returns false
// (leaving *p_WT untouched) when the anchors cannot determine x (fewer than dims + 1, or rank-deficient).
bool LinearizedMultilateration(const EpochProblem& problem, int dims, Eigen::Vector3d* p_WT);

}  // namespace uwb::localization
