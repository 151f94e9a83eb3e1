#include "core/estimate.h"

namespace uwb::core {
namespace {

constexpr Method kAllMethods[] = {Method::kNwls, Method::kWlsPaper, Method::kWls, Method::kRobust, Method::kOracle};
constexpr SolveStatus kAllStatuses[] = {SolveStatus::kOk, SolveStatus::kTooFewAnchors, SolveStatus::kDegenerate,
                                        SolveStatus::kNotConverged};

}  // namespace

const char* MethodName(Method method) {
  switch (method) {
    case Method::kNwls: return "nwls";
    case Method::kWlsPaper: return "wls-paper";
    case Method::kWls: return "wls";
    case Method::kRobust: return "robust";
    case Method::kOracle: return "oracle";
  }
  return "?";
}

bool ParseMethodName(const std::string& name, Method* method) {
  for (Method m : kAllMethods) {
    if (name == MethodName(m)) {
      *method = m;
      return true;
    }
  }
  return false;
}

const char* AllMethodNames() { return "nwls, wls-paper, wls, robust, oracle"; }

const char* SolveStatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::kOk: return "ok";
    case SolveStatus::kTooFewAnchors: return "too_few_anchors";
    case SolveStatus::kDegenerate: return "degenerate";
    case SolveStatus::kNotConverged: return "not_converged";
  }
  return "?";
}

bool ParseSolveStatus(const std::string& name, SolveStatus* status) {
  for (SolveStatus s : kAllStatuses) {
    if (name == SolveStatusName(s)) {
      *status = s;
      return true;
    }
  }
  return false;
}

}  // namespace uwb::core
