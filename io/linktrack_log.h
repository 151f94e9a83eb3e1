#pragma once
// LinkTrack NodeFrame2 logs as files: the anchor sidecar YAML next to a frames file, frames to
// measurement rows, and the writer used by `uwbsim generate --format linktrack`. The byte codec and the
// stream reader are core's (core/linktrack.h); this part needs yaml-cpp, kept private.
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/linktrack.h"
#include "core/measurement.h"

namespace uwb::io {

using core::Anchor;
using core::Measurement;
using core::MeasurementLog;
using core::NodeFrame2;
using core::NodeFrame2StreamStats;

// ---- Anchor sidecar ---------------------------------------------------------------------------------
// Frames do not carry anchor positions, so they travel in a YAML file next to the frames:
//   <frames path> + ".anchors.yaml", e.g. run.bin -> run.bin.anchors.yaml
// Format (see core/README.md):
//   format: uwbsim-linktrack-anchors
//   version: 1
//   frame: W
//   anchors:
//     - {id: 0, p_WA: [0.0, 0.0, 2.5]}   # id 0..255, p_WA in the world frame W, metres

// The sidecar path for a frames file.
std::string LinkTrackAnchorsPath(const std::string& frames_path);

// Reads a sidecar. Throws InputError naming the file (and line, field) on a missing file, bad YAML, a
// missing or non-numeric field, a non-finite coordinate, an id outside 0..255, or a duplicate id.
std::vector<Anchor> ReadLinkTrackAnchors(const std::string& yaml_path);

// Writes a sidecar atomically, anchors sorted by id. Throws InputError as AtomicFile does.
void WriteLinkTrackAnchors(const std::string& yaml_path, const std::vector<Anchor>& anchors);

// ---- Frames to measurement rows ---------------------------------------------------------------------

// One row per node: t_s = the frame's system_time (unwrapped across u32 wrap-arounds) / 1000, so every
// node of a frame shares the frame's t_s; anchor_id = node id; range_m = dis; fp/rx rssi as decoded;
// range_std_m = NaN (frames do not carry it; see core/range_std.h); p_WA from `anchors` when the id is
// listed, NaN otherwise. Ground truth is unknown (a frame carries none; pos_3d is the module's own
// estimate, not truth). columns.anchor_position is set only when every row got a position.
MeasurementLog NodeFramesToLog(const std::vector<NodeFrame2>& frames, const std::vector<Anchor>& anchors,
                               const std::string& source);

// Reads `path` as a NodeFrame2 stream and its sidecar (LinkTrackAnchorsPath(path)) when that exists.
// Throws InputError naming the file when it cannot be read, is a directory or is empty, when the sidecar
// is bad, or when no intact frame carries a range ("<path>: no intact NodeFrame2 frame with a range (<stats
// summary>), expected at least one"): every command that reads data refuses zero rows alike. *stats tells
// what was skipped.
MeasurementLog ReadLinkTrackLog(const std::string& path, NodeFrame2StreamStats* stats = nullptr);

// ---- Writer -----------------------------------------------------------------------------------------

struct LinkTrackWriterOptions {
  std::uint8_t tag_id = 0;      // frame id
  double voltage_v = 5.0;       // reported supply voltage, V
  bool write_sidecar = true;    // write LinkTrackAnchorsPath(path) on Commit()
};

// Writes a tick stream as NodeFrame2 frames, one frame per tick, to `path` through AtomicFile; the file
// (and its sidecar) appear under their final names only on Commit().
class LinkTrackWriter {
 public:
  // Throws InputError when `path`'s directory is not writable.
  explicit LinkTrackWriter(const std::string& path, const LinkTrackWriterOptions& options = {});

  // Anchors to list in the sidecar (positions p_WA in W, metres), e.g. the scene's full layout, so that
  // anchors never heard are listed too. Optional: positions are also taken from each measurement's
  // p_WA when finite. Explicit anchors win over positions seen in measurements.
  void SetAnchors(const std::vector<Anchor>& anchors);

  // Appends one frame for one tick at `t_s` (seconds >= 0; quantised to 1 ms into system_time and
  // local_time), the position the tag reports, p_WT_reported (metres, W; goes to pos_3d, 1 mm; NaN -> 0;
  // the tag's own estimate, never the truth) and the anchors heard
  // (one node per measurement with a finite range_m, in the given order; range quantised to 1 mm, powers
  // to 0.5 dB and saturated to -127.5..0 dBm; a NaN power is written as -127.5 dBm). Measurements'
  // own t_s are ignored. A tick with no measurement gives a frame with no nodes.
  // Throws InputError for a negative or non-finite t_s, an anchor_id outside 0..255, or more than 255
  // measurements.
  void WriteTick(double t_s, const Eigen::Vector3d& p_WT_reported, const std::vector<Measurement>& measurements);

  // Completes the frames file and writes the sidecar (both atomically).
  void Commit();

  long frames_written() const { return frames_; }
  long nodes_written() const { return nodes_; }
  const std::string& sidecar_path() const { return sidecar_path_; }

 private:
  LinkTrackWriterOptions options_;
  core::AtomicFile file_;
  std::string sidecar_path_;
  std::map<int, Eigen::Vector3d> explicit_anchors_;
  std::map<int, Eigen::Vector3d> seen_anchors_;
  long frames_ = 0;
  long nodes_ = 0;
};

}  // namespace uwb::io
