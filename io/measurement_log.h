#pragma once
// Loading any measurement log by its kind: the measurement CSV (uwbsim's, eWINE's, Hanyang's), a
// LinkTrack NodeFrame2 stream (a real tag's or `uwbsim generate --format linktrack`'s), or a ROS 2 bag
// (MCAP; a real robot's with a LinkTrack driver, or `uwbsim generate --format mcap`'s).
#include <string>

#include "core/csv.h"
#include "core/measurement.h"
#include "io/ros2_bag.h"

namespace uwb::io {

// True when `path` is read as a LinkTrack NodeFrame2 stream: its name ends in ".bin", or its first two
// bytes are the NodeFrame2 header 0x55 0x04.
bool IsLinkTrackFile(const std::string& path);

// True when LoadMeasurementLog reads `path` as a measurement CSV: neither an MCAP file nor a LinkTrack
// stream. A CSV's own columns can be kept through a command (classify); the others become rows.
bool IsMeasurementCsv(const std::string& path);

// Replaces every row's p_WA by the position of its anchor in `anchors` (NaN for an anchor not listed), and
// sets columns.anchor_position when every row got one.
void SetAnchorPositions(const std::vector<core::Anchor>& anchors, core::MeasurementLog* log);

// Reads `path` into a log.
// - An MCAP file (io::IsMcapFile) is read as a ROS 2 bag (io::ReadRos2BagLog with `source`: its
//   NodeFrame2 topic, anchor positions from source.anchors_path or the bag's /tf_static); *note gets the
//   messages read and skipped.
// - A LinkTrack file (IsLinkTrackFile) is decoded as a NodeFrame2 stream, with anchor positions from
//   its sidecar `<path>.anchors.yaml` when present (io/linktrack_log.h), or from source.anchors_path
//   when given. *note (optional) receives a
//   one-line count of the frames read and skipped. A stream with no intact frame is an error, as is an
//   empty file.
// - Anything else is read as a measurement CSV (core::ReadMeasurementCsv).
// Either way the log has at least one row. `invalid_rows` and *tally (optional) apply to a CSV as in
// core::ReadMeasurementCsv; a LinkTrack stream has its own frame checks and ignores them.
// Throws core::InputError naming the file on bad input.
core::MeasurementLog LoadMeasurementLog(const std::string& path, std::string* note = nullptr,
                                        const core::InvalidRowOptions& invalid_rows = {},
                                        core::InvalidRowTally* tally = nullptr, const BagReadOptions& source = {});

}  // namespace uwb::io
