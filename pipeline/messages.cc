#include "pipeline/messages.h"

namespace uwb::pipeline {

const char* Version() { return UWBSIM_VERSION; }

}  // namespace uwb::pipeline
