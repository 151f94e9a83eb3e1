#include "localization/method.h"

#include <algorithm>

#include "core/error.h"
#include "core/text.h"

namespace uwb::localization {

Method ParseMethod(const std::string& name) {
  Method m = Method::kNwls;
  if (!core::ParseMethodName(name, &m)) {
    core::ThrowInputError("methods", std::string("expected one of ") + core::AllMethodNames() + ", got '" + name + "'");
  }
  return m;
}

std::vector<Method> ParseMethodList(const std::string& comma_list) {
  std::vector<Method> methods;
  for (const std::string& name : core::SplitList(comma_list)) {
    if (name.empty()) {
      core::ThrowInputError("methods", "expected a comma-separated list of method names, got '" + comma_list + "'");
    }
    const Method m = ParseMethod(name);
    if (std::find(methods.begin(), methods.end(), m) != methods.end()) {
      core::ThrowInputError("methods", "method '" + name + "' given twice");
    }
    methods.push_back(m);
  }
  return methods;
}

bool MethodNeedsModel(Method method) { return method == Method::kWlsPaper || method == Method::kWls; }
bool MethodNeedsTruthLabels(Method method) { return method == Method::kOracle; }

}  // namespace uwb::localization
