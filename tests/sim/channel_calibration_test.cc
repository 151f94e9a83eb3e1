// Regression test of the channel model's calibration against real DWM1000 data (eWINE, issue 3).
// One synthetic report per real row, with the row's range as the path length and the calibration
// geometry of sim/ewine_calibration.h (LOS: nothing crossed; NLOS: one eWINE-obstruction crossing),
// so the synthetic distance distribution is eWINE's own, per class. No Bullet.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/channel_model.h"
#include "core/measurement_csv.h"
#include "sim/ewine_calibration.h"
#include "tests/testing/testing.h"

namespace uwb::sim {
namespace {

using Moments = uwb::testing::RunningMoments;

struct ClassStats {
  Moments fp, rx, rssd;
  size_t lost = 0;
};

struct Comparison {
  ClassStats real[2], synthetic[2];
};

Comparison Compare(const std::vector<ewine::EwineRow>& rows, const ChannelOptions& options, uint64_t seed) {
  Comparison c;
  ChannelModel model(options, ewine::EwineMaterials(), seed);
  for (size_t i = 0; i < rows.size(); ++i) {
    const ewine::EwineRow& row = rows[i];
    const int k = row.nlos ? 1 : 0;
    c.real[k].fp.Add(row.fp_rssi_dbm);
    c.real[k].rx.Add(row.rx_rssi_dbm);
    c.real[k].rssd.Add(row.rx_rssi_dbm - row.fp_rssi_dbm);
    // 8 anchors at 50 Hz: only the AR(1) range state depends on this, not the powers.
    const auto out = model.Measure(0.02 * static_cast<double>(i / 8), static_cast<int>(i % 8),
                                   ewine::EwinePath(row.nlos, row.range_m), nullptr);
    if (!out) {
      ++c.synthetic[k].lost;
      continue;
    }
    c.synthetic[k].fp.Add(out->fp_rssi_dbm);
    c.synthetic[k].rx.Add(out->rx_rssi_dbm);
    c.synthetic[k].rssd.Add(out->rx_rssi_dbm - out->fp_rssi_dbm);
  }
  return c;
}

constexpr char kEwineUnchecked[] = "the channel calibration against real eWINE data";

void ExpectClassMatches(const char* name, const ClassStats& real, const ClassStats& syn) {
  const struct {
    const char* feature;
    const Moments& r;
    const Moments& s;
  } features[] = {{"fp_rssi_dbm", real.fp, syn.fp}, {"rx_rssi_dbm", real.rx, syn.rx}, {"rssd_db", real.rssd, syn.rssd}};
  for (const auto& f : features) {
    std::printf("%-5s %-12s real %7.2f ± %5.2f   synthetic %7.2f ± %5.2f\n", name, f.feature, f.r.Mean(),
                f.r.Std(), f.s.Mean(), f.s.Std());
    EXPECT_NEAR(f.s.Mean(), f.r.Mean(), 1.5) << name << " " << f.feature << ": mean off by more than 1.5 dB";
    EXPECT_NEAR(f.s.Std() / f.r.Std(), 1.0, 0.4) << name << " " << f.feature << ": std off by more than 40 %";
  }
}

TEST(ChannelCalibration, LosPowersMatchEwineWithin1p5DbAnd40PercentStd) {
  UWB_REQUIRE_SHARED_DATA(path, "ewine_features.csv", kEwineUnchecked);
  const auto rows = ewine::EwineRows(core::ReadMeasurementCsv(path));
  const Comparison c = Compare(rows, ChannelOptions{}, 20240601);
  ASSERT_GT(c.real[0].fp.n, 10000);
  ExpectClassMatches("LOS", c.real[0], c.synthetic[0]);
  // eWINE holds detections only; the model must not lose more than a few per cent of them.
  EXPECT_LT(static_cast<double>(c.synthetic[0].lost), 0.02 * c.real[0].fp.n);
}

TEST(ChannelCalibration, NlosPowersMatchEwineWithin1p5DbAnd40PercentStd) {
  UWB_REQUIRE_SHARED_DATA(path, "ewine_features.csv", kEwineUnchecked);
  const auto rows = ewine::EwineRows(core::ReadMeasurementCsv(path));
  const Comparison c = Compare(rows, ChannelOptions{}, 20240602);
  ASSERT_GT(c.real[1].fp.n, 10000);
  ExpectClassMatches("NLOS", c.real[1], c.synthetic[1]);
  EXPECT_LT(static_cast<double>(c.synthetic[1].lost), 0.05 * c.real[1].fp.n);
}

TEST(ChannelCalibration, NlosRssdGrowsWithRangeAsInEwine) {
  // eWINE: NLOS RSSD is about 3.9 dB below 1 m and about 12.9 dB at 8-14 m (../shared/data/README.md).
  UWB_REQUIRE_SHARED_DATA(path, "ewine_features.csv", kEwineUnchecked);
  const auto rows = ewine::EwineRows(core::ReadMeasurementCsv(path));
  ChannelModel model(ChannelOptions{}, ewine::EwineMaterials(), 7);
  Moments near, far;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].nlos) continue;
    const auto out = model.Measure(0.02 * static_cast<double>(i), 1, ewine::EwinePath(true, rows[i].range_m), nullptr);
    if (!out) continue;
    if (rows[i].range_m < 1.0) near.Add(out->rx_rssi_dbm - out->fp_rssi_dbm);
    if (rows[i].range_m >= 8.0) far.Add(out->rx_rssi_dbm - out->fp_rssi_dbm);
  }
  ASSERT_GT(near.n, 100);
  ASSERT_GT(far.n, 100);
  EXPECT_GT(far.Mean() - near.Mean(), 3.0) << "near " << near.Mean() << " far " << far.Mean();
}

TEST(ChannelCalibration, DriftedModelFailsTheCalibrationBounds) {
  // The bounds above are tight enough to notice a model change of a few dB: a 3 dB weaker first path
  // moves the LOS fp mean out of the 1.5 dB band. (Guards against a test that cannot fail.)
  UWB_REQUIRE_SHARED_DATA(path, "ewine_features.csv", kEwineUnchecked);
  const auto rows = ewine::EwineRows(core::ReadMeasurementCsv(path));
  ChannelOptions drifted;
  drifted.fp_ref_dbm -= 3.0;
  const Comparison c = Compare(rows, drifted, 20240601);
  EXPECT_GT(std::abs(c.synthetic[0].fp.Mean() - c.real[0].fp.Mean()), 1.5);
}

}  // namespace
}  // namespace uwb::sim
