#include "io/measurement_log.h"

#include <map>

#include "core/input_file.h"
#include "core/linktrack.h"
#include "core/measurement_csv.h"
#include "io/linktrack_log.h"

namespace uwb::io {
bool IsMeasurementCsv(const std::string& path) { return !IsMcapFile(path) && !IsLinkTrackFile(path); }

void SetAnchorPositions(const std::vector<core::Anchor>& anchors, core::MeasurementLog* log) {
  std::map<int, Eigen::Vector3d> by_id;
  for (const core::Anchor& a : anchors) by_id[a.id] = a.p_WA;
  bool all = true;
  for (core::Measurement& m : log->measurements) {
    const auto it = by_id.find(m.anchor_id);
    m.p_WA = it == by_id.end() ? Eigen::Vector3d::Constant(core::kNaN) : it->second;
    all = all && it != by_id.end();
  }
  log->columns.anchor_position = all;
}

bool IsLinkTrackFile(const std::string& path) {
  const std::string ext = ".bin";
  const bool bin_name = path.size() >= ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
  return bin_name || core::LooksLikeNodeFrame2File(path);
}

core::MeasurementLog LoadMeasurementLog(const std::string& path, std::string* note,
                                        const core::InvalidRowOptions& invalid_rows, core::InvalidRowTally* tally,
                                        const BagReadOptions& source) {
  core::ThrowIfNotRegularFile(path);
  if (IsMcapFile(path)) return ReadRos2BagLog(path, source, note);
  if (!IsLinkTrackFile(path)) return core::ReadMeasurementCsv(path, invalid_rows, tally);
  core::NodeFrame2StreamStats stats;
  core::MeasurementLog log = ReadLinkTrackLog(path, &stats);
  if (!source.anchors_path.empty()) SetAnchorPositions(ReadLinkTrackAnchors(source.anchors_path), &log);
  if (note != nullptr) {
    *note = path + ": LinkTrack NodeFrame2: " + stats.Summary() + "; " + std::to_string(log.measurements.size()) +
            " rows";
  }
  return log;
}

}  // namespace uwb::io
