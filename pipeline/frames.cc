#include "pipeline/frames.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <set>

#include "core/measurement_csv.h"
#include "io/linktrack_log.h"
#include "io/measurement_log.h"
#include "io/run_metadata.h"

namespace uwb::pipeline {

FramesReport Frames(const FramesOptions& options) {
  core::MeasurementLog log;
  FramesReport report;
  std::string anchors_from;
  if (io::IsMcapFile(options.in)) {
    std::string note;
    log = io::ReadRos2BagLog(options.in, options.source, &note);
    report.text = note + "\n";
    anchors_from = options.source.anchors_path.empty() ? "the bag's /tf_static" : options.source.anchors_path;
  } else {
    core::NodeFrame2StreamStats stats;
    log = io::ReadLinkTrackLog(options.in, &stats);
    anchors_from = io::LinkTrackAnchorsPath(options.in);
    if (!options.source.anchors_path.empty()) {
      io::SetAnchorPositions(io::ReadLinkTrackAnchors(options.source.anchors_path), &log);
      anchors_from = options.source.anchors_path;
    }
    report.text = options.in + ": " + stats.Summary() + "\n";
  }
  report.rows = static_cast<long>(log.measurements.size());
  std::set<int> anchors;
  double t_min = INFINITY, t_max = -INFINITY;
  for (const core::Measurement& m : log.measurements) {
    anchors.insert(m.anchor_id);
    t_min = std::fmin(t_min, m.t_s);
    t_max = std::fmax(t_max, m.t_s);
  }
  std::string ids;
  for (int id : anchors) ids += (ids.empty() ? "" : " ") + std::to_string(id);
  char line[512];
  std::snprintf(line, sizeof line, "%zu rows, anchors heard: %s; t_s %.3f .. %.3f; anchor positions: %s\n",
                log.measurements.size(), ids.c_str(), t_min, t_max,
                log.columns.anchor_position ? anchors_from.c_str() : "none (no complete sidecar or anchors file)");
  report.text += line;
  if (!options.out.empty()) {
    core::MeasurementCsvWriter writer(options.out);
    for (std::size_t i = 0; i < log.measurements.size(); ++i) writer.Write(log.measurements[i], log.truth[i]);
    writer.Commit();
    std::optional<io::RunMetadata> meta = io::ReadRunMetadataFor(options.in);
    if (meta) meta->data_format = "csv";
    io::SetRunMetadataFor(options.out, meta);
    report.text += "wrote " + std::to_string(writer.rows_written()) + " rows to " + options.out + "\n";
  }
  return report;
}

}  // namespace uwb::pipeline
