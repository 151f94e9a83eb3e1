// `uwbsim frames`: inspect a LinkTrack NodeFrame2 log (real or generated) and optionally convert it to
// the measurement CSV.
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <string>

#include "apps/commands.h"
#include "core/linktrack.h"
#include "core/measurement_csv.h"

namespace uwb::apps {
namespace {

struct FramesOptions {
  std::string in;
  std::string out;
};

void RunFrames(const FramesOptions& options) {
  // Always decoded as frames, whatever the extension: that is what this command is for.
  core::NodeFrame2StreamStats stats;
  const core::MeasurementLog log = core::ReadLinkTrackLog(options.in, &stats);
  std::printf("%s: %s\n", options.in.c_str(), stats.Summary().c_str());

  std::set<int> anchors;
  double t_min = INFINITY, t_max = -INFINITY;
  for (const core::Measurement& m : log.measurements) {
    anchors.insert(m.anchor_id);
    t_min = std::fmin(t_min, m.t_s);
    t_max = std::fmax(t_max, m.t_s);
  }
  std::string ids;
  for (int id : anchors) ids += (ids.empty() ? "" : " ") + std::to_string(id);
  if (log.measurements.empty()) {
    std::printf("0 rows\n");
  } else {
    std::printf("%zu rows, anchors heard: %s; t_s %.3f .. %.3f; anchor positions: %s\n", log.measurements.size(),
                ids.c_str(), t_min, t_max,
                log.columns.anchor_position ? core::LinkTrackAnchorsPath(options.in).c_str() : "none (no complete sidecar)");
  }

  if (!options.out.empty()) {
    core::MeasurementCsvWriter writer(options.out);
    for (std::size_t i = 0; i < log.measurements.size(); ++i) writer.Write(log.measurements[i], log.truth[i]);
    writer.Commit();
    std::printf("wrote %ld rows to %s\n", writer.rows_written(), options.out.c_str());
  }
}

}  // namespace

void AddFramesCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("frames", "Decode a LinkTrack NodeFrame2 stream and count bad frames");
  cmd->footer("Decode a LinkTrack NodeFrame2 byte stream: count the frames read and the bytes skipped (bad length,\n"
      "bad checksum, truncated, garbage), and optionally write the rows as a measurement CSV. Anchor\n"
      "positions come from <in>.anchors.yaml when it exists. A stream with no good frame is not an error.");
  auto options = std::make_shared<FramesOptions>();
  cmd->add_option("--in", options->in, "NodeFrame2 stream (e.g. run.bin)")->required();
  cmd->add_option("--out", options->out, "Write the rows as a measurement CSV (t_s, anchor_id, range_m, ...)");
  cmd->callback([options] { RunFrames(*options); });
}

}  // namespace uwb::apps
