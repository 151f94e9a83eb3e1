#include "core/measurement.h"

namespace uwb::core {

const char* ConditionName(Condition condition) {
  switch (condition) {
    case Condition::kLos: return "los";
    case Condition::kNlosSoft: return "nlos_soft";
    case Condition::kNlosHard: return "nlos_hard";
    case Condition::kUnknown: break;
  }
  return "";
}

bool ParseCondition(const std::string& name, Condition* condition) {
  for (Condition c : {Condition::kLos, Condition::kNlosSoft, Condition::kNlosHard, Condition::kUnknown}) {
    if (name == ConditionName(c)) {
      *condition = c;
      return true;
    }
  }
  return false;
}

}  // namespace uwb::core
