#pragma once
// Small in-memory logs for the model tests.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>

#include "core/measurement.h"

namespace uwb::model::testing {

// A labelled log whose classes separate on RSSD: LOS rows have rssd ~ 3 dB, NLOS rows ~ 12 dB, plus a
// t_s/anchor_id so std can be recomputed. Rows alternate anchors 1..3 at 10 Hz per anchor.
inline core::MeasurementLog SeparableLog(int n, uint64_t seed, const std::string& source = "separable.csv") {
  core::MeasurementLog log;
  log.source = source;
  log.columns.t_s = log.columns.anchor_id = log.columns.range_m = true;
  log.columns.rx_rssi_dbm = log.columns.fp_rssi_dbm = log.columns.los = true;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    core::Measurement m;
    core::GroundTruth g;
    g.los = (i / 7) % 2;  // runs of 7 so a 3-anchor cycle sees both classes
    m.t_s = 0.1 * (i / 3);
    m.anchor_id = 1 + i % 3;
    m.range_m = 3.0 + 0.3 * noise(rng) + (g.los ? 0.0 : 0.8);
    m.rx_rssi_dbm = -82.0 + 2.0 * noise(rng) - (g.los ? 0.0 : 6.0);
    const double rssd = (g.los ? 3.0 : 12.0) + 1.0 * noise(rng);
    m.fp_rssi_dbm = m.rx_rssi_dbm - rssd;
    log.measurements.push_back(m);
    log.truth.push_back(g);
  }
  return log;
}

// Recomputes a model file's trailing CRC so that an edited header or payload reaches the semantic checks.
inline std::string Reseal(std::string bytes) {
  bytes.resize(bytes.size() - 15);
  // CRC-32 computed here (same polynomial as zlib): a known-good tail cannot be reused.
  uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char c : bytes) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc & 1) ? 0xEDB88320u ^ (crc >> 1) : crc >> 1;
  }
  char tail[32];
  std::snprintf(tail, sizeof(tail), "crc32 %08x\n", crc ^ 0xFFFFFFFFu);
  return bytes + tail;
}

}  // namespace uwb::model::testing
