#pragma once
// Loading measurement logs for the commands: measurement CSV (ours, eWINE, Hanyang) and, by extension,
// other formats a module writes.
#include <string>

#include "core/measurement.h"

namespace uwb::apps {

// Reads `path` into a log. Dispatches on the file's extension: ".csv" (and anything else) is read as a
// measurement CSV. Throws core::InputError naming the file on bad input.
core::MeasurementLog LoadMeasurementLog(const std::string& path);

}  // namespace uwb::apps
