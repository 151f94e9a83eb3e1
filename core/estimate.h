#pragma once
// The per-epoch estimate row: one position fix of one epoch by one method, as localization produces it
// and the results CSV (core/estimate_csv.h) stores it. Localization, renders and the tools all use it.
#include <Eigen/Core>
#include <string>

#include "core/measurement.h"

namespace uwb::core {

// How the residual of anchor i is formed (d_i measured range, X_i anchor position, x the tag position).
enum class Method {
  kNwls,      // "nwls":      sum (d_i - |x - X_i|)^2, plain least squares.
  kWlsPaper,  // "wls-paper": sum (beta_i*d_i - |x - X_i|)^2, exactly the paper's Section III-C equation.
  kWls,       // "wls":       sum max(beta_i, floor) * (d_i - |x - X_i|)^2, the usual weighted residual.
  kRobust,    // "robust":    sum rho(d_i - |x - X_i|), rho = Huber or Cauchy; no model.
  // "oracle": like "wls" with beta_i = 1 for true LOS, 0 for true NLOS (evaluation only), but a perfect
  // classifier's bound: whenever the LOS ranges alone make a fix (>= 3 in 2-D, >= 4 in 3-D, anchors not
  // collinear / coplanar) the NLOS ranges get weight exactly 0; otherwise the weight floor keeps them in.
  kOracle,
};

// "nwls", "wls-paper", "wls", "robust", "oracle".
const char* MethodName(Method method);
// Inverse of MethodName; returns false (leaving *method untouched) for an unknown name.
bool ParseMethodName(const std::string& name, Method* method);
// "nwls, wls-paper, wls, robust, oracle", for messages.
const char* AllMethodNames();

// The outcome of one epoch. Only kOk carries a position.
enum class SolveStatus {
  kOk,             // "ok": converged, geometry well conditioned
  kTooFewAnchors,  // "too_few_anchors": fewer than dims + 1 anchors
  kDegenerate,     // "degenerate": collinear (2-D) / coplanar (3-D) anchors, or an ill-conditioned Jacobian
  kNotConverged,   // "not_converged": the trust-region solver stopped without converging
};
inline constexpr int kNumSolveStatuses = 4;

// "ok", "too_few_anchors", "degenerate", "not_converged".
const char* SolveStatusName(SolveStatus status);
// Inverse of SolveStatusName; returns false for an unknown name.
bool ParseSolveStatus(const std::string& name, SolveStatus* status);

// One row of the results: one epoch solved by one method.
struct EpochEstimate {
  double t_s = 0.0;  // epoch time (mean of its rows), seconds
  Method method = Method::kNwls;
  SolveStatus status = SolveStatus::kOk;
  Eigen::Vector3d p_WT = Eigen::Vector3d::Constant(kNaN);  // W, metres; NaN unless status == kOk
  int n_anchors = 0;
  // Distance to the epoch's ground truth, metres: horizontal (x, y) in 2-D, full 3-D in 3-D. Set by
  // evaluation (localization::Evaluate), never by estimation; NaN without ground truth or status != kOk.
  double error_m = kNaN;
  double condition_number = kNaN;  // of the range Jacobian at the fix; NaN when unknown
};

}  // namespace uwb::core
