#include "apps/data_input.h"

#include "core/measurement_csv.h"

namespace uwb::apps {

core::MeasurementLog LoadMeasurementLog(const std::string& path) { return core::ReadMeasurementCsv(path); }

}  // namespace uwb::apps
