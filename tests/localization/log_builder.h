#pragma once
// Builds small in-memory measurement logs for the localization tests.
#include <Eigen/Core>
#include <vector>

#include "core/measurement.h"

namespace uwb::localization::testing {

// Anchors 0..4 of a 10 m x 8 m room.
inline std::vector<Eigen::Vector3d> RoomAnchors() {
  return {{0.0, 0.0, 2.5}, {10.0, 0.0, 0.5}, {10.0, 8.0, 2.5}, {0.0, 8.0, 0.5}, {5.0, -1.0, 1.5}};
}

inline core::MeasurementLog EmptyLog() {
  core::MeasurementLog log;
  log.source = "test.csv";
  log.columns.t_s = log.columns.anchor_id = log.columns.range_m = log.columns.anchor_position = true;
  log.columns.tag_position = log.columns.los = true;
  return log;
}

// Appends one epoch at t_s: noise-free ranges from p_WT to the given anchors (ids = indices into `anchors`).
inline void AddEpoch(core::MeasurementLog* log, double t_s, const Eigen::Vector3d& p_WT,
                     const std::vector<Eigen::Vector3d>& anchors, const std::vector<int>& ids, int los = 1) {
  for (int id : ids) {
    core::Measurement m;
    m.t_s = t_s;
    m.anchor_id = id;
    m.p_WA = anchors[id];
    m.range_m = (p_WT - anchors[id]).norm();
    core::GroundTruth truth;
    truth.los = los;
    truth.p_WT = p_WT;
    truth.true_range_m = m.range_m;
    log->measurements.push_back(m);
    log->truth.push_back(truth);
  }
}

}  // namespace uwb::localization::testing
