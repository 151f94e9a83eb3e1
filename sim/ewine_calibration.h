#pragma once
// The calibration geometry for the eWINE data set (../shared/data/ewine_features.csv), and its rows
// taken from the log core::ReadMeasurementCsv reads. Header-only and pure (no Bullet): shared by tools/fit_channel.py's description, the
// calibration test (tests/sim/channel_calibration_test.cc) and bench/calibration/channel_dump.cc.
//
// eWINE does not describe its obstacles, only "LOS" or "NLOS" per row. We reproduce its NLOS class with
// one crossing of an "eWINE obstruction": a slab of kEwineObstructionThicknessM whose first-path loss
// kEwineObstructionLossDb (reached beyond kEwineObstructionRampM, proportionally less below) is fitted
// by tools/fit_channel.py together with the model's power parameters. LOS rows get an empty direct path. The path length is
// the row's measured range_m (eWINE has no ground-truth distance).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/measurement.h"

#include "sim/material.h"
#include "sim/path_geometry.h"

namespace uwb::sim::ewine {

// Fitted first-path loss of the typical eWINE obstruction, dB (tools/fit_channel.py).
inline constexpr double kEwineObstructionLossDb = 11.23;
// Fitted: under this distance the crossing is proportionally thinner (eWINE's short NLOS ranges are
// lighter, partial obstructions: their fp is within ~2 dB of LOS under 1 m), metres.
inline constexpr double kEwineObstructionRampM = 2.72;
// Assumption: a 0.2 m slab (an interior wall or a piece of furniture); only loss / thickness matters
// for the powers.
inline constexpr double kEwineObstructionThicknessM = 0.2;
// Assumption: eps_r 4 (brick / dry concrete order of magnitude); it only moves the range, not powers.
inline constexpr double kEwineObstructionPermittivity = 4.0;

// Distance bins (m) of the per-bin tables, the same as tools/fit_channel.py's BINS.
inline const std::vector<double>& DistanceBinsM() {
  static const std::vector<double> bins = {0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 14.0};
  return bins;
}

// The material table for EwinePath (index 0: the obstruction).
inline std::vector<Material> EwineMaterials() {
  Material m;
  m.name = "ewine_obstruction";
  m.relative_permittivity = kEwineObstructionPermittivity;
  m.attenuation_db_per_m = kEwineObstructionLossDb / kEwineObstructionThicknessM;
  m.reflection_loss_db = 10.0;
  return {m};
}

// The direct path standing for one eWINE row: empty for LOS, one obstruction crossing for NLOS.
inline DirectPath EwinePath(bool nlos, double distance_m) {
  DirectPath path;
  path.length_m = distance_m;
  if (nlos) {
    Crossing c;
    c.material_index = 0;
    c.thickness_m = kEwineObstructionThicknessM * std::min(1.0, distance_m / kEwineObstructionRampM);
    path.crossings.push_back(c);
  }
  return path;
}

struct EwineRow {
  bool nlos = false;
  double range_m = 0.0;
  double fp_rssi_dbm = 0.0;
  double rx_rssi_dbm = 0.0;
  double rssd_db = 0.0;
};

// The calibration rows of a log read by core::ReadMeasurementCsv (eWINE's file: nlos, range_m, fp and rx
// columns). Throws core::InputError naming the source when a column is missing or a row is unlabelled.
inline std::vector<EwineRow> EwineRows(const core::MeasurementLog& log) {
  const core::MeasurementColumns& c = log.columns;
  if (!c.los || !c.fp_rssi_dbm || !c.rx_rssi_dbm) {
    core::ThrowInputError(log.source, "expected eWINE columns nlos (or los), range_m, fp_rssi_dbm, rx_rssi_dbm");
  }
  std::vector<EwineRow> rows;
  rows.reserve(log.measurements.size());
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    const core::Measurement& m = log.measurements[i];
    if (log.truth[i].los < 0) core::ThrowInputError(log.source + ": data row " + std::to_string(i + 1), "expected a label");
    EwineRow row;
    row.nlos = log.truth[i].los == 0;
    row.range_m = m.range_m;
    row.fp_rssi_dbm = m.fp_rssi_dbm;
    row.rx_rssi_dbm = m.rx_rssi_dbm;
    row.rssd_db = m.rssd_db();
    rows.push_back(row);
  }
  return rows;
}

}  // namespace uwb::sim::ewine
