#include "apps/data_input.h"

#include <cstdio>

#include "core/linktrack.h"
#include "core/measurement_csv.h"

namespace uwb::apps {

bool IsLinkTrackFile(const std::string& path) {
  const std::string ext = ".bin";
  const bool bin_name = path.size() >= ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
  return bin_name || core::LooksLikeNodeFrame2File(path);
}

core::MeasurementLog LoadMeasurementLog(const std::string& path) {
  if (!IsLinkTrackFile(path)) return core::ReadMeasurementCsv(path);
  core::NodeFrame2StreamStats stats;
  core::MeasurementLog log = core::ReadLinkTrackLog(path, &stats);
  // stderr, so that a command's stdout (tables, CSV) stays clean.
  std::fprintf(stderr, "uwbsim: %s: LinkTrack NodeFrame2: %s; %zu rows\n", path.c_str(), stats.Summary().c_str(),
               log.measurements.size());
  return log;
}

}  // namespace uwb::apps
