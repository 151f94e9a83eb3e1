#pragma once
// The localization methods and the per-epoch solve status (their names and the estimate row live in
// core/estimate.h, with the results CSV), and what each method needs as input. The CLI maps names to
// methods with CLI11; a library caller names them as core::Method values.
#include <string>
#include <vector>

#include "core/estimate.h"

namespace uwb::localization {

using core::Method;
using core::MethodName;
using core::SolveStatus;
using core::SolveStatusName;

// True for the methods whose weights come from a classifier's P(LOS) (wls-paper, wls).
bool MethodNeedsModel(Method method);
// True for the method whose weights are the true LOS labels (oracle), passed to Localize explicitly.
bool MethodNeedsTruthLabels(Method method);

}  // namespace uwb::localization
