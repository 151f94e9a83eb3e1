#include "io/measurement_log.h"

#include "core/linktrack.h"
#include "core/measurement_csv.h"
#include "io/linktrack_log.h"

namespace uwb::io {

bool IsLinkTrackFile(const std::string& path) {
  const std::string ext = ".bin";
  const bool bin_name = path.size() >= ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
  return bin_name || core::LooksLikeNodeFrame2File(path);
}

core::MeasurementLog LoadMeasurementLog(const std::string& path, std::string* note,
                                        const core::InvalidRowOptions& invalid_rows, core::InvalidRowTally* tally) {
  if (!IsLinkTrackFile(path)) return core::ReadMeasurementCsv(path, invalid_rows, tally);
  core::NodeFrame2StreamStats stats;
  core::MeasurementLog log = ReadLinkTrackLog(path, &stats);
  if (note != nullptr) {
    *note = path + ": LinkTrack NodeFrame2: " + stats.Summary() + "; " + std::to_string(log.measurements.size()) +
            " rows";
  }
  return log;
}

}  // namespace uwb::io
