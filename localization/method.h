#pragma once
// The localization methods and the per-epoch solve status (their names and the estimate row live in
// core/estimate.h, with the results CSV), and what each method needs as input.
#include <string>
#include <vector>

#include "core/estimate.h"

namespace uwb::localization {

using core::Method;
using core::MethodName;
using core::SolveStatus;
using core::SolveStatusName;

// Inverse of MethodName. Throws core::InputError "methods: expected one of ..., got '<name>'".
Method ParseMethod(const std::string& name);
// Parses "nwls,wls-paper,...": no empty entries, no duplicates. Throws core::InputError naming "methods".
std::vector<Method> ParseMethodList(const std::string& comma_list);
// True for the methods whose weights come from a classifier's P(LOS) (wls-paper, wls).
bool MethodNeedsModel(Method method);
// True for the method whose weights are the true LOS labels (oracle), passed to Localize explicitly.
bool MethodNeedsTruthLabels(Method method);

}  // namespace uwb::localization
