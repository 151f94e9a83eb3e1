// `uwbsim frames`: inspect a LinkTrack NodeFrame2 log (real or generated) and optionally convert it to
// the measurement CSV.
#include <cstdio>
#include <memory>

#include "apps/commands.h"
#include "apps/data_flags.h"
#include "pipeline/frames.h"
#include "pipeline/preflight.h"

namespace uwb::apps {

void AddFramesCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("frames", "Decode a LinkTrack NodeFrame2 stream (or a bag's topic) and count bad frames");
  cmd->footer("Decode a LinkTrack NodeFrame2 byte stream: count the frames read and the bytes skipped (bad length,\n"
      "bad checksum, truncated, garbage), and optionally write the rows as a measurement CSV. Anchor\n"
      "positions come from <in>.anchors.yaml when it exists, or --anchors. A ROS 2 bag (.mcap) is read\n"
      "from its NodeFrame2 topic, with its ground truth when it has some. A stream with no intact frame\n"
      "is an error (exit 2), its message carrying the frame counts.");
  auto options = std::make_shared<pipeline::FramesOptions>();
  cmd->add_option("--in", options->in, "NodeFrame2 stream (e.g. run.bin) or ROS 2 bag (run.mcap)")->required();
  AddBagReadFlags(cmd, &options->source);
  cmd->add_option("--out", options->out, "Write the rows as a measurement CSV (t_s, anchor_id, range_m, ...)");
  cmd->callback([options] {
    pipeline::CheckOutputFile(options->out, "--out");
    pipeline::CheckOutputsDistinct(pipeline::Uses({{{options->in, "--in"}, {options->source.anchors_path, "--anchors"}},
                                                   pipeline::Sidecars(options->in, "--in")}),
                                   {{options->out, "--out"}});
    std::fputs(pipeline::Frames(*options).text.c_str(), stdout);
  });
}

}  // namespace uwb::apps
