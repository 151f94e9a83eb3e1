#pragma once
// What a LinkTrack tag reports as its own position (NodeFrame2 pos_3d) at each tick: a real tag solves
// its position on board from the ranges it measured and the anchor positions configured into it. It never
// knows the truth, so a synthetic stream must not carry the truth there either (issue 14).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/measurement.h"
#include "pipeline/generate.h"

namespace uwb::pipeline::internal {

using pipeline::TagPositionMode;

// The position a tag reports, tick after tick. nwls: a 2-D NWLS fix (localization::EpochSolver) at the
// known tag height over the anchors heard with a finite range and a finite p_WA; a tick with no fix (fewer
// than 3 anchors, collinear anchors, no convergence) reports the last fix again, as a module holds its
// output, and (0, 0, 0) before the first fix. Not thread-safe (one per writer).
class TagPositionReport {
 public:
  TagPositionReport(TagPositionMode mode, double tag_z_m);
  ~TagPositionReport();
  TagPositionReport(const TagPositionReport&) = delete;
  TagPositionReport& operator=(const TagPositionReport&) = delete;

  // The reported position p_WT (W, metres) for one tick's measurements (their p_WA as the tag knows them).
  Eigen::Vector3d Next(const std::vector<core::Measurement>& measurements);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uwb::pipeline::internal
