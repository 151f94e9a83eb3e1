#include "localization/method.h"

namespace uwb::localization {

bool MethodNeedsModel(Method method) { return method == Method::kWlsPaper || method == Method::kWls; }
bool MethodNeedsTruthLabels(Method method) { return method == Method::kOracle; }

}  // namespace uwb::localization
