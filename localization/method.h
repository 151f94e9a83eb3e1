#pragma once
// The localization methods and the per-epoch solve status, with their CLI / CSV names.
#include <string>
#include <vector>

namespace uwb::localization {

// How the residual of anchor i is formed (d_i measured range, X_i anchor position, x the tag position).
enum class Method {
  kNwls,      // "nwls":      sum (d_i - |x - X_i|)^2, plain least squares.
  kWlsPaper,  // "wls-paper": sum (beta_i*d_i - |x - X_i|)^2, exactly the paper's Section III-C equation.
  kWls,       // "wls":       sum max(beta_i, floor) * (d_i - |x - X_i|)^2, the usual weighted residual.
  kRobust,    // "robust":    sum rho(d_i - |x - X_i|), rho = Huber or Cauchy; no model.
  kOracle,    // "oracle":    like "wls" with beta_i = 1 for true LOS, 0 for true NLOS (evaluation only).
};

// "nwls", "wls-paper", "wls", "robust", "oracle".
const char* MethodName(Method method);
// Inverse of MethodName. Throws core::InputError "method: expected one of ..., got '<name>'".
Method ParseMethod(const std::string& name);
// Parses "nwls,wls-paper,...": no empty entries, no duplicates. Throws core::InputError.
std::vector<Method> ParseMethodList(const std::string& comma_list);
// True for the methods whose weights come from a classifier's P(LOS) (wls-paper, wls).
bool MethodNeedsModel(Method method);
// True for the method that needs the true LOS labels (oracle).
bool MethodNeedsTruthLabels(Method method);

// The outcome of one epoch. Only kOk carries a position.
enum class SolveStatus {
  kOk,             // "ok": converged, geometry well conditioned
  kTooFewAnchors,  // "too_few_anchors": fewer than dims + 1 anchors
  kDegenerate,     // "degenerate": collinear (2-D) / coplanar (3-D) anchors, or an ill-conditioned Jacobian
  kNotConverged,   // "not_converged": the trust-region solver stopped without converging
};

// "ok", "too_few_anchors", "degenerate", "not_converged".
const char* SolveStatusName(SolveStatus status);
// Inverse of SolveStatusName; returns false for an unknown name.
bool ParseSolveStatus(const std::string& name, SolveStatus* status);

}  // namespace uwb::localization
