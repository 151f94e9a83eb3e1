#include "localization/method.h"

#include <algorithm>

#include "core/error.h"

namespace uwb::localization {
namespace {

constexpr Method kAllMethods[] = {Method::kNwls, Method::kWlsPaper, Method::kWls, Method::kRobust,
                                  Method::kOracle};
constexpr SolveStatus kAllStatuses[] = {SolveStatus::kOk, SolveStatus::kTooFewAnchors,
                                        SolveStatus::kDegenerate, SolveStatus::kNotConverged};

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

Method ParseMethod(const std::string& name) {
  for (Method m : kAllMethods) {
    if (name == MethodName(m)) return m;
  }
  core::ThrowInputError("--methods", "expected one of nwls, wls-paper, wls, robust, oracle, got '" + name + "'");
}

std::vector<Method> ParseMethodList(const std::string& comma_list) {
  std::vector<Method> methods;
  size_t begin = 0;
  while (true) {
    const size_t end = comma_list.find(',', begin);
    const std::string name = comma_list.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    if (name.empty()) {
      core::ThrowInputError("--methods", "expected a comma-separated list of method names, got '" + comma_list + "'");
    }
    const Method m = ParseMethod(name);
    if (std::find(methods.begin(), methods.end(), m) != methods.end()) {
      core::ThrowInputError("--methods", "method '" + name + "' given twice");
    }
    methods.push_back(m);
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return methods;
}

bool MethodNeedsModel(Method method) { return method == Method::kWlsPaper || method == Method::kWls; }
bool MethodNeedsTruthLabels(Method method) { return method == Method::kOracle; }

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

}  // namespace uwb::localization
