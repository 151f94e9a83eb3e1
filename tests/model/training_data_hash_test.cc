// The model header's training_data field: SHA-256 of a log's canonical bytes (issue 13, item 15).
#include <gtest/gtest.h>

#include <string>

#include "core/measurement.h"
#include "model/trainer.h"

namespace uwb::model {
namespace {

// Two rows of a log with columns t_s, range_m, rx_rssi_dbm and los. The canonical bytes are the text
// "t_s,range_m,rx_rssi_dbm,los" then per row the float64 little-endian values of t_s, anchor_id (absent:
// -1), range_m, rx_rssi_dbm, fp_rssi_dbm (absent: NaN 0x7ff8000000000000), range_std_m (absent: NaN), los.
// The expected digest is not computed by our code: those 140 bytes were written by Python's
// struct.pack('<d', ...) and hashed with coreutils' `sha256sum`, once, and pasted here.
TEST(TrainingDataFingerprint, IsTheSha256OfTheCanonicalBytes) {
  core::MeasurementColumns columns;
  columns.t_s = columns.range_m = columns.rx_rssi_dbm = columns.los = true;
  TrainingDataFingerprint fingerprint(columns);
  auto add = [&](double t_s, double range_m, double rx_rssi_dbm, int los) {
    core::Measurement m;
    m.t_s = t_s;
    m.range_m = range_m;
    m.rx_rssi_dbm = rx_rssi_dbm;
    core::GroundTruth truth;
    truth.los = los;
    fingerprint.Add(m, truth);
  };
  add(0.5, 3.25, -80.5, 1);
  add(1.0, 7.0, -95.25, 0);
  EXPECT_EQ(fingerprint.Text(),
            "rows=2 columns=t_s,range_m,rx_rssi_dbm,los "
            "sha256=680653a75dc5a855a77f792f3eadc8490df45d978c00beef27e729a2d7b1ed3f");
}

// Text() may be read while rows are still coming (it finishes a copy of the digest).
TEST(TrainingDataFingerprint, TextDoesNotEndTheDigest) {
  core::MeasurementColumns columns;
  columns.range_m = true;
  TrainingDataFingerprint one(columns);
  TrainingDataFingerprint two(columns);
  core::Measurement m;
  m.range_m = 2.0;
  one.Add(m, core::GroundTruth());
  const std::string after_one = one.Text();
  one.Add(m, core::GroundTruth());
  two.Add(m, core::GroundTruth());
  two.Add(m, core::GroundTruth());
  EXPECT_EQ(one.Text(), two.Text());
  EXPECT_NE(one.Text(), after_one);
}

}  // namespace
}  // namespace uwb::model
