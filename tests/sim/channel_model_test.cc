// Unit tests of the pure channel model (sim/channel_model.h): hand-built paths in, reports out.
#include "sim/channel_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::sim {
namespace {

enum MaterialIndex { kConcrete = 0, kDrywall = 1, kMetal = 2, kHuman = 3 };

std::vector<Material> Materials() {
  std::vector<Material> m(4);
  m[kConcrete].name = "concrete";
  m[kConcrete].relative_permittivity = 6.25;  // sqrt = 2.5: delay 1.5 m per m of concrete
  m[kConcrete].attenuation_db_per_m = 60.0;
  m[kConcrete].reflection_loss_db = 6.0;
  m[kDrywall].name = "drywall";
  m[kDrywall].relative_permittivity = 2.25;  // sqrt = 1.5
  m[kDrywall].attenuation_db_per_m = 30.0;
  m[kMetal].name = "metal";
  m[kMetal].relative_permittivity = 1.0;
  m[kMetal].attenuation_db_per_m = 1000.0;  // nothing gets through
  m[kMetal].reflection_loss_db = 1.0;
  m[kHuman].name = "human";
  m[kHuman].relative_permittivity = 50.0;
  m[kHuman].attenuation_db_per_m = 40.0;
  return m;
}

DirectPath Path(double length_m, std::vector<Crossing> crossings = {}) {
  DirectPath p;
  p.length_m = length_m;
  p.crossings = std::move(crossings);
  return p;
}

Crossing Cross(int material, double thickness_m, bool dynamic = false) {
  Crossing c;
  c.material_index = material;
  c.thickness_m = thickness_m;
  c.dynamic = dynamic;
  return c;
}

using Stats = uwb::testing::RunningMoments;

// Most range tests check one part of the model at a time (the fast noise, the NLOS bias, an offset): the
// slow per-anchor error, the drawn per-anchor bias and the gross bursts are switched off there and tested
// on their own below.
ChannelOptions Opts() {
  ChannelOptions o;
  o.anchor_bias_sd_m = 0.0;
  o.slow_sigma_m = 0.0;
  o.gross_error_rate_hz = 0.0;
  return o;
}

// Mean range error over many independent reports (1 s apart, so the AR(1) state decorrelates).
Stats RangeError(ChannelModel& model, const DirectPath& path, const ReflectedPath* reflection, double true_m,
                 int count = 4000, int anchor_id = 1) {
  Stats s;
  for (int i = 0; i < count; ++i) {
    const auto out = model.Measure(10.0 * i, anchor_id, path, reflection);
    if (out) s.Add(out->range_m - true_m);
  }
  return s;
}

TEST(ChannelModel, LosIsUnbiasedOnAverage) {
  ChannelModel model(Opts(), Materials(), 1);
  const Stats e = RangeError(model, Path(6.0), nullptr, 6.0);
  ASSERT_EQ(e.n, 4000);
  EXPECT_NEAR(e.Mean(), 0.0, 0.004);
  EXPECT_NEAR(e.Std(), Opts().sigma_los_m + Opts().sigma_per_m * 6.0, 0.005);
}

TEST(ChannelModel, NlosThroughConcreteAddsPositiveBias) {
  ChannelModel model(Opts(), Materials(), 2);
  const DirectPath path = Path(4.0, {Cross(kConcrete, 0.2)});
  ASSERT_TRUE(model.DirectPathDetectable(path));
  const Stats e = RangeError(model, path, nullptr, 4.0);
  ASSERT_GT(e.n, 3900);
  // Material delay 0.2 * (2.5 - 1) = 0.30 m, plus a positive log-normal excess (median 0.10 m).
  EXPECT_GT(e.Mean(), 0.30 + 0.05);
  EXPECT_LT(e.Mean(), 1.0);
}

TEST(ChannelModel, NlosBiasHasAHeavyRightTail) {
  ChannelOptions o = Opts();
  o.sigma_nlos_soft_m = 0.0;
  o.sigma_per_m = 0.0;
  ChannelModel model(o, Materials(), 3);
  std::vector<double> excess;
  for (int i = 0; i < 4000; ++i) {
    const auto out = model.Measure(i, 1, Path(3.0, {Cross(kDrywall, 0.1)}), nullptr);
    ASSERT_TRUE(out);
    excess.push_back(out->range_m - 3.0 - 0.1 * 0.5);
  }
  std::sort(excess.begin(), excess.end());
  EXPECT_GE(excess.front(), -0.0005);  // never negative (up to the 1 mm quantization)
  const double median = excess[excess.size() / 2], p99 = excess[excess.size() * 99 / 100];
  EXPECT_NEAR(median, o.nlos_soft_bias_median_m, 0.01);
  EXPECT_GT(p99, 4.0 * median);  // log-normal shape 0.8: p99 ~ 6.4 x median
}

TEST(ChannelModel, NlosBiasScaleZeroRemovesMaterialDelayAndBias) {
  ChannelOptions o = Opts();
  o.nlos_bias_scale = 0.0;
  ChannelModel model(o, Materials(), 4);
  const Stats e = RangeError(model, Path(4.0, {Cross(kConcrete, 0.2)}), nullptr, 4.0);
  EXPECT_NEAR(e.Mean(), 0.0, 0.01);
}

TEST(ChannelModel, NlosBiasScaleMultipliesTheExcess) {
  ChannelOptions o1 = Opts(), o2 = Opts();
  o2.nlos_bias_scale = 2.0;
  ChannelModel m1(o1, Materials(), 5), m2(o2, Materials(), 5);
  const DirectPath path = Path(4.0, {Cross(kConcrete, 0.2)});
  const double e1 = RangeError(m1, path, nullptr, 4.0).Mean(), e2 = RangeError(m2, path, nullptr, 4.0).Mean();
  EXPECT_NEAR(e2 / e1, 2.0, 0.1);
}

TEST(ChannelModel, MaterialDelayFollowsPermittivity) {
  ChannelOptions o = Opts();
  o.nlos_soft_bias_median_m = 0.0;  // only the material delay remains
  ChannelModel model(o, Materials(), 6);
  const Stats e = RangeError(model, Path(5.0, {Cross(kConcrete, 0.1), Cross(kDrywall, 0.1)}), nullptr, 5.0);
  EXPECT_NEAR(e.Mean(), 0.1 * 1.5 + 0.1 * 0.5, 0.01);
  o.material_delay_scale = 0.0;
  ChannelModel no_delay(o, Materials(), 6);
  EXPECT_NEAR(RangeError(no_delay, Path(5.0, {Cross(kConcrete, 0.1)}), nullptr, 5.0).Mean(), 0.0, 0.01);
}

TEST(ChannelModel, AnchorOffsetShiftsOnlyThatAnchor) {
  ChannelOptions o = Opts();
  std::string why;
  ASSERT_TRUE(o.Set("anchor_offset.7", "0.05", &why)) << why;
  ChannelModel model(o, Materials(), 7);
  EXPECT_NEAR(RangeError(model, Path(3.0), nullptr, 3.0, 4000, 7).Mean(), 0.05, 0.004);
  EXPECT_NEAR(RangeError(model, Path(3.0), nullptr, 3.0, 4000, 8).Mean(), 0.0, 0.004);
}

TEST(ChannelModel, RangeIsQuantizedTo1mmAndPowersToHalfDb) {
  ChannelModel model(Opts(), Materials(), 8);
  int reports = 0;
  for (int i = 0; i < 500; ++i) {
    const auto out = model.Measure(0.02 * i, 1, Path(2.0 + 0.0137 * i, {Cross(kDrywall, 0.05)}), nullptr);
    if (!out) continue;  // a few are lost to shadowing at the far end
    ++reports;
    EXPECT_NEAR(out->range_m * 1000.0, std::round(out->range_m * 1000.0), 1e-6);
    EXPECT_NEAR(out->fp_rssi_dbm * 2.0, std::round(out->fp_rssi_dbm * 2.0), 1e-9);
    EXPECT_NEAR(out->rx_rssi_dbm * 2.0, std::round(out->rx_rssi_dbm * 2.0), 1e-9);
  }
  EXPECT_GT(reports, 450);
}

TEST(ChannelModel, QuantizationCanBeSwitchedOff) {
  ChannelOptions o = Opts();
  o.range_quantum_m = 0.0;
  o.power_quantum_db = 0.0;
  ChannelModel model(o, Materials(), 9);
  int off_grid = 0;
  for (int i = 0; i < 100; ++i) {
    const auto out = model.Measure(0.02 * i, 1, Path(3.0), nullptr);
    ASSERT_TRUE(out);
    if (std::abs(out->fp_rssi_dbm * 2.0 - std::round(out->fp_rssi_dbm * 2.0)) > 1e-6) ++off_grid;
  }
  EXPECT_GT(off_grid, 90);
}

TEST(ChannelModel, PowersAreClippedToTheFloorAndNeverAboveTheCeiling) {
  ChannelOptions o = Opts();
  o.fp_floor_dbm = -95.0;
  o.rx_floor_dbm = -92.0;
  ChannelModel model(o, Materials(), 10);
  int at_floor = 0;
  for (int i = 0; i < 2000; ++i) {
    const double d = 0.2 + 0.01 * i;
    const auto out = model.Measure(0.02 * i, 1, Path(d, {Cross(kDrywall, 0.3)}), nullptr);
    if (!out) continue;
    EXPECT_GE(out->fp_rssi_dbm, -95.0);
    EXPECT_GE(out->rx_rssi_dbm, -92.0);
    EXPECT_LE(out->fp_rssi_dbm, o.fp_ceiling_dbm + 0.25);
    EXPECT_LE(out->rx_rssi_dbm, o.rx_ceiling_dbm + 0.25);
    if (out->fp_rssi_dbm == -95.0) ++at_floor;
  }
  EXPECT_GT(at_floor, 100);
}

TEST(ChannelModel, FirstPathUnderTheFloorIsLost) {
  ChannelModel model(Opts(), Materials(), 11);
  const DirectPath blocked = Path(5.0, {Cross(kMetal, 0.05)});  // 50 dB
  EXPECT_FALSE(model.DirectPathDetectable(blocked));
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(model.Measure(0.02 * i, 1, blocked, nullptr).has_value());
}

TEST(ChannelModel, WeakButDetectablePathIsSometimesLostByShadowing) {
  ChannelOptions o = Opts();
  ChannelModel model(o, Materials(), 12);
  // Choose a concrete thickness (60 dB/m) that puts the mean first path 1 dB above the detection floor.
  const double clear_dbm = model.MeanDirectFpDbm(Path(5.0)) - o.nlos_fp_loss_db_per_m * 5.0;
  const double thickness_m = (clear_dbm - o.fp_detection_floor_dbm - 1.0) / 60.0;
  const DirectPath near_floor = Path(5.0, {Cross(kConcrete, thickness_m)});
  const double margin = model.MeanDirectFpDbm(near_floor) - o.fp_detection_floor_dbm;
  ASSERT_NEAR(margin, 1.0, 1e-9);
  EXPECT_TRUE(model.DirectPathDetectable(near_floor));
  int lost = 0;
  for (int i = 0; i < 1000; ++i) lost += model.Measure(0.02 * i, 1, near_floor, nullptr) ? 0 : 1;
  EXPECT_GT(lost, 50);
  EXPECT_LT(lost, 950);
}

TEST(ChannelModel, UndetectableDirectPathUsesTheReflectionAsHardNlos) {
  ChannelModel model(Opts(), Materials(), 13);
  const DirectPath blocked = Path(5.0, {Cross(kMetal, 0.05)});
  ReflectedPath bounce;
  bounce.length_m = 6.5;
  bounce.material_index = kConcrete;
  const Stats e = RangeError(model, blocked, &bounce, 5.0, 2000);
  ASSERT_GT(e.n, 1900);  // the reflection itself is well above the floor
  EXPECT_GT(e.Mean(), 1.5 + 0.1);  // at least the extra path length plus a positive excess
  const auto out = model.Measure(1e6, 2, blocked, &bounce);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->condition, core::Condition::kNlosHard);
}

TEST(ChannelModel, ConditionIsLosSoftOrHardFromThePath) {
  ChannelModel model(Opts(), Materials(), 14);
  ReflectedPath bounce;
  bounce.length_m = 7.0;
  bounce.material_index = kConcrete;
  auto los = model.Measure(0.0, 1, Path(5.0), &bounce);  // a reflection passed in is ignored under LOS
  auto soft = model.Measure(0.0, 2, Path(5.0, {Cross(kDrywall, 0.1)}), nullptr);
  auto hard = model.Measure(0.0, 3, Path(5.0, {Cross(kMetal, 0.1)}), &bounce);
  ASSERT_TRUE(los && soft && hard);
  EXPECT_EQ(los->condition, core::Condition::kLos);
  EXPECT_NEAR(los->range_m, 5.0, 0.3);
  EXPECT_EQ(soft->condition, core::Condition::kNlosSoft);
  EXPECT_EQ(hard->condition, core::Condition::kNlosHard);
}

TEST(ChannelModel, DetectableDirectPathIsNeverReplacedByTheReflection) {
  ChannelModel model(Opts(), Materials(), 22);
  ReflectedPath bounce;
  bounce.length_m = 9.0;
  bounce.material_index = kConcrete;
  int detectable = 0, undetectable = 0;
  for (double t_m : {0.0, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8}) {
    const DirectPath path = Path(5.0, {Cross(kConcrete, t_m)});
    const auto out = model.Measure(t_m, 1, path, &bounce);
    ++(model.DirectPathDetectable(path) ? detectable : undetectable);
    if (model.DirectPathDetectable(path)) {
      if (out) {
        EXPECT_NE(out->condition, core::Condition::kNlosHard) << t_m;
      }
    } else {
      ASSERT_TRUE(out) << t_m;
      EXPECT_EQ(out->condition, core::Condition::kNlosHard) << t_m;
    }
  }  EXPECT_GT(detectable, 2);
  EXPECT_GT(undetectable, 1);
}

TEST(ChannelModel, ReflectionBeyondMaxRangeIsNotHeard) {
  ChannelOptions o = Opts();
  o.max_range_m = 10.0;
  ChannelModel model(o, Materials(), 23);
  ReflectedPath bounce;
  bounce.length_m = 10.5;
  bounce.material_index = kMetal;
  EXPECT_FALSE(model.Measure(0.0, 1, Path(8.0, {Cross(kMetal, 0.1)}), &bounce).has_value());
}

TEST(ChannelModelDeathTest, MaterialIndexOutsideTheTableAborts) {
  ChannelModel model(Opts(), Materials(), 24);
  EXPECT_DEATH(model.Measure(0.0, 1, Path(3.0, {Cross(17, 0.1)}), nullptr), "material_index");
}

TEST(ChannelModel, InvalidOptionsThrowInputErrorNamingTheField) {
  ChannelOptions o = Opts();
  o.sigma_los_m = -1.0;
  EXPECT_THROW(ChannelModel(o, Materials(), 1), core::InputError);
  try {
    ChannelModel model(o, Materials(), 1);
    ADD_FAILURE() << "accepted sigma_los_m = -1";
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("channel options: ", 0), 0u) << what;
    EXPECT_NE(what.find("sigma_los_m"), std::string::npos) << what;
  }
}

TEST(ChannelModel, PersonCrossingAttenuatesLikeAMaterial) {
  ChannelModel model(Opts(), Materials(), 15);
  const DirectPath clear = Path(4.0), person = Path(4.0, {Cross(kHuman, 0.3, /*dynamic=*/true)});
  EXPECT_NEAR(model.MeanDirectFpDbm(clear) - model.MeanDirectFpDbm(person),
              0.3 * 40.0 + Opts().nlos_fp_loss_db_per_m * 4.0, 1e-9);
  const auto out = model.Measure(0.0, 1, person, nullptr);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->condition, core::Condition::kNlosSoft);
}

TEST(ChannelModel, RssdIsLargerUnderNlosThanLos) {
  ChannelModel model(Opts(), Materials(), 16);
  Stats los, nlos;
  for (int i = 0; i < 3000; ++i) {
    const auto a = model.Measure(i, 1, Path(5.0), nullptr);
    const auto b = model.Measure(i, 2, Path(5.0, {Cross(kConcrete, 0.15)}), nullptr);
    if (a) los.Add(a->rx_rssi_dbm - a->fp_rssi_dbm);
    if (b) nlos.Add(b->rx_rssi_dbm - b->fp_rssi_dbm);
  }
  EXPECT_GT(nlos.Mean(), los.Mean() + 3.0);
}

TEST(ChannelModel, LosPowersFallWithDistance) {
  ChannelModel model(Opts(), Materials(), 17);
  Stats fp1, fp6, rx1, rx6;
  for (int i = 0; i < 3000; ++i) {
    fp1.Add(model.Measure(i, 1, Path(1.0), nullptr)->fp_rssi_dbm);
    fp6.Add(model.Measure(i, 2, Path(6.0), nullptr)->fp_rssi_dbm);
    rx1.Add(model.Measure(i, 1, Path(1.0), nullptr)->rx_rssi_dbm);
    rx6.Add(model.Measure(i, 2, Path(6.0), nullptr)->rx_rssi_dbm);
  }
  // eWINE LOS: fp drops ~6.5 dB and rx ~5.2 dB from 1 m to 6 m (the fitted laws in data/README.md).
  EXPECT_NEAR(fp1.Mean() - fp6.Mean(), 6.5, 2.0);
  EXPECT_NEAR(rx1.Mean() - rx6.Mean(), 5.2, 2.0);
}

TEST(ChannelModel, RangeErrorIsAr1CorrelatedInTime) {
  ChannelOptions o = Opts();
  o.sigma_per_m = 0.0;
  ChannelModel model(o, Materials(), 18);
  const double dt = 0.02;
  std::vector<double> e;
  for (int i = 0; i < 20000; ++i) e.push_back(model.Measure(dt * i, 1, Path(10.0), nullptr)->range_m - 10.0);
  auto corr = [&](int lag) {
    double sxy = 0, sxx = 0, mean = 0;
    for (double x : e) mean += x;
    mean /= e.size();
    for (size_t i = 0; i + lag < e.size(); ++i) sxy += (e[i] - mean) * (e[i + lag] - mean);
    for (double x : e) sxx += (x - mean) * (x - mean);
    return sxy / sxx;
  };
  // AR(1) part: rho(k) = fraction * exp(-k dt / tau) (the 1 mm quantization adds a little white noise).
  EXPECT_NEAR(corr(1), o.ar1_variance_fraction * std::exp(-dt / o.ar1_tau_s), 0.03);
  EXPECT_NEAR(corr(25), o.ar1_variance_fraction * std::exp(-25 * dt / o.ar1_tau_s), 0.08);
  // Without the AR(1) share, consecutive errors are uncorrelated.
  o.ar1_variance_fraction = 0.0;
  ChannelModel white(o, Materials(), 18);
  e.clear();
  for (int i = 0; i < 20000; ++i) e.push_back(white.Measure(dt * i, 1, Path(10.0), nullptr)->range_m - 10.0);
  EXPECT_NEAR(corr(1), 0.0, 0.03);
}

TEST(ChannelModel, AnchorsHaveIndependentAr1States) {
  ChannelModel model(Opts(), Materials(), 19);
  double sxy = 0, sxx = 0, syy = 0;
  for (int i = 0; i < 5000; ++i) {
    // Anchor ids beyond the fast-lookup table take the slow path; both must work.
    const double a = model.Measure(0.5 * i, 3, Path(4.0), nullptr)->range_m - 4.0;
    const double b = model.Measure(0.5 * i, 100000, Path(4.0), nullptr)->range_m - 4.0;
    sxy += a * b;
    sxx += a * a;
    syy += b * b;
  }
  EXPECT_NEAR(sxy / std::sqrt(sxx * syy), 0.0, 0.05);
}

TEST(ChannelModel, SameSeedGivesTheSameReports) {
  auto run = [](uint64_t seed) {
    ChannelModel model(Opts(), Materials(), seed);
    std::vector<double> v;
    for (int i = 0; i < 300; ++i) {
      const auto out = model.Measure(0.02 * i, i % 5, Path(1.0 + i * 0.03, {Cross(kDrywall, 0.1 * (i % 2))}), nullptr);
      if (!out) {
        v.push_back(-1);
        continue;
      }
      v.insert(v.end(), {out->range_m, out->fp_rssi_dbm, out->rx_rssi_dbm, static_cast<double>(out->condition)});
    }
    return v;
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(run(42), run(43));
}

TEST(ChannelModel, RandomPacketLossFollowsItsProbability) {
  ChannelOptions o = Opts();
  o.packet_loss_probability = 0.3;
  ChannelModel model(o, Materials(), 20);
  int lost = 0;
  for (int i = 0; i < 10000; ++i) lost += model.Measure(0.02 * i, 1, Path(3.0), nullptr) ? 0 : 1;
  EXPECT_NEAR(lost / 10000.0, 0.3, 0.02);
  o.packet_loss_probability = 1.0;
  ChannelModel all_lost(o, Materials(), 20);
  EXPECT_FALSE(all_lost.Measure(0.0, 1, Path(1.0), nullptr).has_value());
}

TEST(ChannelModel, BeyondMaxRangeNothingIsHeard) {
  ChannelOptions o = Opts();
  o.max_range_m = 30.0;
  ChannelModel model(o, Materials(), 21);
  EXPECT_FALSE(model.DirectPathDetectable(Path(31.0)));
  EXPECT_FALSE(model.Measure(0.0, 1, Path(31.0), nullptr).has_value());
  EXPECT_TRUE(model.Measure(0.0, 1, Path(29.0), nullptr).has_value());
}

// ---- Diffraction (ITU-R P.526 single knife edge) ----

DiffractedPath EdgePath(double length_m, double excess_m) {
  DiffractedPath d;
  d.length_m = length_m;
  d.d1_m = 0.5 * length_m;
  d.d2_m = 0.5 * length_m;
  d.excess_m = excess_m;
  return d;
}

TEST(ChannelModel, KnifeEdgeLossFollowsItuP526) {
  ChannelModel model(Opts(), Materials(), 30);
  const double lambda_m = 299792458.0 / Opts().carrier_frequency_hz;
  // v = 2 sqrt(excess / lambda), so excess = v^2 lambda / 4. P.526 eq. 31: J(0) = 6.0 dB (grazing),
  // J(1) = 13.9 dB, J(2.4) = 20.6 dB.
  EXPECT_NEAR(model.KnifeEdgeLossDb(EdgePath(5.0, 0.0)), 6.0, 0.05);
  EXPECT_NEAR(model.KnifeEdgeLossDb(EdgePath(5.0, lambda_m / 4.0)), 13.9, 0.05);
  EXPECT_NEAR(model.KnifeEdgeLossDb(EdgePath(5.0, 2.4 * 2.4 * lambda_m / 4.0)), 20.6, 0.1);
  // A higher carrier (shorter wavelength) loses more around the same edge.
  ChannelOptions ch5 = Opts();
  ch5.carrier_frequency_hz = 6489.6e6;
  EXPECT_GT(ChannelModel(ch5, Materials(), 30).KnifeEdgeLossDb(EdgePath(5.0, 0.1)),
            model.KnifeEdgeLossDb(EdgePath(5.0, 0.1)) + 1.5);
}

TEST(ChannelModel, MaxDiffractionExcessIsWhereTheEdgeLossMeetsTheFloor) {
  ChannelOptions o = Opts();
  o.fp_sigma_nlos_db = 0.0;
  o.power_quantum_db = 0.0;
  ChannelModel model(o, Materials(), 41);
  const double excess_m = model.MaxDiffractionExcessM(6.0);
  ASSERT_GT(excess_m, 0.1);
  // At that excess the mean first path of a 6 m diffraction sits on the floor (the path-length term uses
  // the straight distance: the bound is for the search, slightly generous).
  const double fp_dbm = o.fp_ref_dbm - o.fp_slope * 10.0 * std::log10(6.0) - o.nlos_fp_loss_db_per_m * 6.0 -
                        model.KnifeEdgeLossDb(EdgePath(6.0 + excess_m, excess_m));
  EXPECT_NEAR(fp_dbm, o.fp_detection_floor_dbm, 1e-6);
  EXPECT_LT(model.MaxDiffractionExcessM(30.0), excess_m);  // farther: less budget
  EXPECT_EQ(model.MaxDiffractionExcessM(1e4), 0.0);        // nothing fits
}

TEST(ChannelModel, BlockedPathTakesTheShorterDiffractionOverTheReflection) {
  ChannelModel model(Opts(), Materials(), 31);
  const DirectPath blocked = Path(5.0, {Cross(kMetal, 0.1)});
  ReflectedPath bounce;
  bounce.length_m = 9.0;
  bounce.material_index = kConcrete;
  bounce.p_WBounce = Eigen::Vector3d(1, 2, 3);
  DiffractedPath edge = EdgePath(5.1, 0.1);  // v = 2.3, J = 20 dB: ~7 dB above the floor
  edge.p_WEdge = Eigen::Vector3d(4, 5, 6);
  Stats e;
  for (int i = 0; i < 2000; ++i) {
    const auto out = model.Measure(10.0 * i, 1, blocked, &bounce, &edge);
    if (!out) continue;
    ASSERT_EQ(out->condition, core::Condition::kNlosHard);
    ASSERT_TRUE(out->diffracted);
    ASSERT_EQ(out->p_W_turn, edge.p_WEdge);
    e.Add(out->range_m - 5.0);
  }
  ASSERT_GT(e.n, 1500);  // shadowing (6.6 dB) loses some
  // The diffraction's 0.1 m excess plus the hard-NLOS excess (median 0.25 m): decimetres, not the 4 m
  // reflection detour.
  EXPECT_GT(e.Mean(), 0.1 + 0.1);
  EXPECT_LT(e.Mean(), 1.0);
}

TEST(ChannelModel, UndetectableDiffractionLeavesTheReflection) {
  ChannelModel model(Opts(), Materials(), 32);
  const DirectPath blocked = Path(20.0, {Cross(kMetal, 0.1)});
  ReflectedPath bounce;
  bounce.length_m = 24.0;
  bounce.material_index = kMetal;  // 1 dB
  // 60 m of excess: v ~ 57, J ~ 48 dB, far under the floor at 80 m.
  const DiffractedPath edge = EdgePath(80.0, 60.0);
  const auto out = model.Measure(0.0, 1, blocked, &bounce, &edge);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->condition, core::Condition::kNlosHard);
  EXPECT_FALSE(out->diffracted);
  EXPECT_NEAR(out->range_m, 24.0 + 0.25, 3.0);
}

TEST(ChannelModel, DiffractionLossLowersTheFirstPathWithTheExcess) {
  ChannelOptions o = Opts();
  o.fp_sigma_nlos_db = 0.0;
  o.mp_sigma_nlos_db = 0.0;
  o.power_quantum_db = 0.0;
  ChannelModel model(o, Materials(), 33);
  const DirectPath blocked = Path(6.0, {Cross(kMetal, 0.1)});
  const DiffractedPath grazing = EdgePath(6.0, 0.0), deep = EdgePath(6.0, 0.2);
  const auto a = model.Measure(0.0, 1, blocked, nullptr, &grazing);
  const auto b = model.Measure(0.0, 2, blocked, nullptr, &deep);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR(a->fp_rssi_dbm - b->fp_rssi_dbm, model.KnifeEdgeLossDb(deep) - model.KnifeEdgeLossDb(grazing), 0.01);
}

// ---- Material loss spread ----

TEST(ChannelModel, MaterialLossSpreadsAroundItsMeanPerCrossing) {
  ChannelOptions o = Opts();
  o.fp_sigma_los_db = 0.0;  // under a crossing with a spread, the fp shadowing is the LOS one: off here
  o.mp_sigma_nlos_db = 0.0;
  o.power_quantum_db = 0.0;
  ChannelModel model(o, Materials(), 34);
  const DirectPath path = Path(5.0, {Cross(kConcrete, 0.2)});  // 12 dB mean
  const double mean_fp = model.MeanDirectFpDbm(path);
  Stats fp;
  for (int i = 0; i < 4000; ++i) {
    const auto out = model.Measure(i, 1, path, nullptr);
    ASSERT_TRUE(out);
    fp.Add(out->fp_rssi_dbm);
  }
  EXPECT_NEAR(fp.Mean(), mean_fp, 0.2);
  EXPECT_NEAR(fp.Std(), o.material_loss_cv * 12.0, 0.25);
  // No spread: every report of this path has the same first path.
  o.material_loss_cv = 0.0;
  o.fp_sigma_nlos_db = 0.0;
  ChannelModel fixed(o, Materials(), 34);
  Stats fp0;
  for (int i = 0; i < 100; ++i) fp0.Add(fixed.Measure(i, 1, path, nullptr)->fp_rssi_dbm);
  EXPECT_LT(fp0.Std(), 1e-9);
}

// ---- LOS error model (Hanyang) ----

TEST(ChannelModel, LosErrorSpanAndGrossShareMatchHanyang) {
  // 10 Hz LOS ranging to 4 anchors for 40 minutes, as the Hanyang log (4 anchors, 10 Hz): each anchor's
  // 10-90 % span of the error within 30 % of Hanyang's 0.24-0.29 m; about 0.38 % gross rows, all short.
  ChannelModel model(ChannelOptions{}, Materials(), 35);
  std::vector<std::vector<double>> errors(4);
  int gross = 0, gross_long = 0, total = 0;
  for (int i = 0; i < 24000; ++i) {
    for (int a = 0; a < 4; ++a) {
      const auto out = model.Measure(0.1 * i, a, Path(20.0), nullptr);
      ASSERT_TRUE(out);
      const double e = out->range_m - 20.0;
      errors[a].push_back(e);
      ++total;
      if (std::abs(e) > 1.0) ++gross;
      if (e > 1.0) ++gross_long;
    }
  }
  std::vector<double> medians;
  for (auto& e : errors) {
    std::sort(e.begin(), e.end());
    const double span = e[e.size() * 9 / 10] - e[e.size() / 10];
    EXPECT_GT(span, 0.7 * 0.24);
    EXPECT_LT(span, 1.3 * 0.285);
    medians.push_back(e[e.size() / 2]);
  }
  // Per-anchor bias: the anchors' medians differ (drawn per anchor), by centimetres.
  EXPECT_GT(*std::max_element(medians.begin(), medians.end()) - *std::min_element(medians.begin(), medians.end()), 0.005);
  EXPECT_GT(gross, total * 0.001);
  EXPECT_LT(gross, total * 0.008);
  EXPECT_EQ(gross_long, 0);
}

TEST(ChannelModel, GrossErrorsComeInShortBurstsOfOneFraction) {
  ChannelOptions o = Opts();
  o.sigma_los_m = 0.0;
  o.sigma_per_m = 0.0;
  o.gross_error_rate_hz = 0.5;
  o.gross_error_duration_s = 0.3;
  ChannelModel model(o, Materials(), 36);
  int bursts = 0, in_burst = 0, run = 0, longest = 0;
  double fraction = -1.0;
  for (int i = 0; i < 20000; ++i) {
    const auto out = model.Measure(0.02 * i, 1, Path(10.0), nullptr);
    ASSERT_TRUE(out);
    const double f = (10.0 - out->range_m) / 10.0;
    if (out->gross) {
      EXPECT_GE(f, o.gross_error_min_fraction - 1e-3);
      EXPECT_LE(f, o.gross_error_max_fraction + 1e-3);
      // A burst holds its fraction; a new burst right after the last one draws another.
      if (run == 0 || std::abs(f - fraction) > 1e-3) {
        ++bursts;
        fraction = f;
        run = 0;
      }
      ++run;
      ++in_burst;
      longest = std::max(longest, run);
    } else {
      EXPECT_NEAR(out->range_m, 10.0, 1e-3);
      run = 0;
    }
  }
  // 400 s at 0.5 bursts/s: ~175 bursts (a new one cannot start inside one) of 15 reports (0.3 s at 50 Hz).
  EXPECT_GT(bursts, 120);
  EXPECT_LT(bursts, 260);
  EXPECT_NEAR(static_cast<double>(in_burst) / bursts, 15.0, 1.5);
  EXPECT_LE(longest, 16);
}

TEST(ChannelModel, AnchorBiasIsConstantPerAnchorAndSpreadAcrossAnchors) {
  ChannelOptions o = Opts();
  o.sigma_los_m = 0.0;
  o.sigma_per_m = 0.0;
  o.anchor_bias_sd_m = 0.05;
  ChannelModel model(o, Materials(), 37);
  Stats biases;
  for (int a = 0; a < 400; ++a) {
    const double first = model.Measure(0.0, a, Path(5.0), nullptr)->range_m - 5.0;
    EXPECT_NEAR(model.Measure(1.0, a, Path(5.0), nullptr)->range_m - 5.0, first, 1e-9);
    biases.Add(first);
  }
  EXPECT_NEAR(biases.Mean(), 0.0, 0.01);
  EXPECT_NEAR(biases.Std(), 0.05, 0.006);
}

TEST(ChannelModel, SlowErrorIsCorrelatedOverTensOfSeconds) {
  ChannelOptions o = Opts();
  o.sigma_los_m = 0.0;
  o.sigma_per_m = 0.0;
  o.slow_sigma_m = 0.1;
  ChannelModel model(o, Materials(), 38);
  std::vector<double> e;
  for (int i = 0; i < 40000; ++i) e.push_back(model.Measure(1.0 * i, 1, Path(10.0), nullptr)->range_m - 10.0);
  Stats all;
  double sxy = 0.0;
  for (double x : e) all.Add(x);
  for (size_t i = 0; i + 10 < e.size(); ++i) sxy += (e[i] - all.Mean()) * (e[i + 10] - all.Mean());
  EXPECT_NEAR(all.Std(), 0.1, 0.01);
  EXPECT_NEAR(sxy / (e.size() - 10) / (all.Std() * all.Std()), std::exp(-10.0 / o.slow_tau_s), 0.06);
}

TEST(ChannelModel, AnchorGainShiftsOnlyThatAnchorsPowers) {
  ChannelOptions o = Opts();
  o.fp_sigma_los_db = 0.0;
  o.mp_sigma_los_db = 0.0;
  o.power_quantum_db = 0.0;
  std::string why;
  ASSERT_TRUE(o.Set("anchor_gain_db.4", "-3", &why)) << why;
  ChannelModel model(o, Materials(), 39);
  // 15 m: far under the fp ceiling, where the module's compression is < 0.02 dB.
  const auto a = model.Measure(0.0, 4, Path(15.0), nullptr), b = model.Measure(0.0, 5, Path(15.0), nullptr);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR(b->fp_rssi_dbm - a->fp_rssi_dbm, 3.0, 0.03);
  EXPECT_NEAR(b->rx_rssi_dbm - a->rx_rssi_dbm, 3.0, 0.05);
}

TEST(ChannelModel, MultipathRichnessRaisesRssdNotTheFirstPath) {
  ChannelOptions lean = Opts(), rich = Opts();
  rich.mp_richness_db = 4.0;
  ChannelModel m1(lean, Materials(), 40), m2(rich, Materials(), 40);
  Stats rssd1, rssd2, fp1, fp2;
  for (int i = 0; i < 3000; ++i) {
    const auto a = m1.Measure(i, 1, Path(6.0), nullptr), b = m2.Measure(i, 1, Path(6.0), nullptr);
    rssd1.Add(a->rx_rssi_dbm - a->fp_rssi_dbm);
    rssd2.Add(b->rx_rssi_dbm - b->fp_rssi_dbm);
    fp1.Add(a->fp_rssi_dbm);
    fp2.Add(b->fp_rssi_dbm);
  }
  EXPECT_GT(rssd2.Mean(), rssd1.Mean() + 1.5);
  EXPECT_NEAR(fp2.Mean(), fp1.Mean(), 1e-9);  // same seed, same first-path draws
}

TEST(ChannelOptions, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(ChannelOptions{}.IsValid(&why)) << why;
}

TEST(ChannelOptions, EveryKeyCanBeSetByName) {
  for (const std::string& key : ChannelOptions::Keys()) {
    ChannelOptions o;
    std::string why;
    std::string k = key;
    if (k.size() > 4 && k.compare(k.size() - 4, 4, "<id>") == 0) k = k.substr(0, k.size() - 4) + "3";
    EXPECT_TRUE(o.Set(k, "0.5", &why)) << k << ": " << why;
  }
  ChannelOptions o;
  std::string why;
  ASSERT_TRUE(o.Set("nlos_bias_scale", "2.5", &why));
  EXPECT_EQ(o.nlos_bias_scale, 2.5);
  ASSERT_TRUE(o.Set("sigma_los_m", "1e-2", &why));
  EXPECT_EQ(o.sigma_los_m, 0.01);
}

TEST(ChannelOptions, SetRejectsUnknownKeysAndNonNumbers) {
  const struct {
    const char* key;
    const char* value;
    const char* why_contains;
  } rows[] = {
      {"nlos_bias_scal", "1", "unknown channel parameter 'nlos_bias_scal'"},
      {"", "1", "unknown channel parameter"},
      {"sigma_los_m", "abc", "sigma_los_m: expected a number, got 'abc'"},
      {"sigma_los_m", "", "expected a number"},
      {"sigma_los_m", "0.1m", "expected a number, got '0.1m'"},
      {"sigma_los_m", "nan", "expected a number"},
      {"sigma_los_m", "inf", "expected a number"},
      {"anchor_offset.x", "0.1", "anchor_offset.<integer anchor id in [0, 255]>"},
      {"anchor_offset.", "0.1", "anchor_offset.<integer anchor id in [0, 255]>"},
      {"anchor_offset.3", "ten", "expected a number (metres)"},
      {"anchor_gain_db.x", "1", "anchor_gain_db.<integer anchor id in [0, 255]>"},
      {"anchor_gain_db.2", "loud", "expected a number (dB)"},
      // Numbers are decimal; anchor ids are one byte.
      {"nlos_bias_scale", "0x1", "nlos_bias_scale: expected a number, got '0x1'"},
      {"sigma_los_m", " 0.1", "expected a number, got ' 0.1'"},
      {"anchor_offset.3", "0x1", "expected a number (metres), got '0x1'"},
      {"anchor_offset.256", "0.1", "anchor_offset.<integer anchor id in [0, 255]>, got id '256'"},
      {"anchor_offset.-1", "0.1", "got id '-1'"},
      {"anchor_offset.0x3", "0.1", "got id '0x3'"},
      {"anchor_gain_db.256", "1", "anchor_gain_db.<integer anchor id in [0, 255]>"},
  };
  for (const auto& row : rows) {
    ChannelOptions o;
    std::string why;
    EXPECT_FALSE(o.Set(row.key, row.value, &why)) << row.key << "=" << row.value;
    EXPECT_NE(why.find(row.why_contains), std::string::npos) << "got: " << why;
  }
}

TEST(ChannelOptions, IsValidRejectsOutOfRangeValues) {
  const struct {
    const char* key;
    const char* value;
    const char* why_contains;
  } rows[] = {
      {"sigma_los_m", "-0.01", "sigma_los_m: expected a value in [0, 10], got -0.01"},
      {"sigma_nlos_hard_m", "-1", "sigma_nlos_hard_m: expected a value in [0, 10]"},
      {"fp_sigma_los_db", "-2", "fp_sigma_los_db: expected a value in [0, 50]"},
      {"packet_loss_probability", "1.5", "packet_loss_probability: expected a value in [0, 1]"},
      {"packet_loss_probability", "-0.1", "packet_loss_probability: expected a value in [0, 1]"},
      {"ar1_variance_fraction", "1.01", "ar1_variance_fraction: expected a value in [0, 1]"},
      {"mp_loss_fraction", "2", "mp_loss_fraction: expected a value in [0, 1]"},
      {"ar1_tau_s", "0", "ar1_tau_s: expected a value in (0, 86400]"},
      {"max_range_m", "-5", "max_range_m: expected a value in (0, 8388.61]"},
      {"nlos_bias_scale", "-1", "nlos_bias_scale: expected a value in [0, 100]"},
      {"fp_saturation_db", "0", "fp_saturation_db: expected a value in (0, 150]"},
      {"fp_floor_dbm", "-70", "fp_floor_dbm: expected a value below fp_ceiling_dbm"},
      {"rx_floor_dbm", "-60", "rx_floor_dbm: expected a value below rx_ceiling_dbm"},
      {"gross_error_min_fraction", "0.95", "gross_error_min_fraction: expected a value <= gross_error_max_fraction"},
      {"gross_error_max_fraction", "1.5", "gross_error_max_fraction: expected a value in [0, 1]"},
      {"material_loss_cv", "-0.1", "material_loss_cv: expected a value in [0, 10]"},
      {"carrier_frequency_hz", "0", "carrier_frequency_hz: expected a value in [3.1e+09, 1.06e+10]"},
      {"slow_tau_s", "0", "slow_tau_s: expected a value in (0, 86400]"},
      // Finite values that made the data non-finite or unreadable before each key had an upper bound.
      {"nlos_bias_scale", "1e308", "nlos_bias_scale: expected a value in [0, 100], got 1e+308"},
      {"material_delay_scale", "1e300", "material_delay_scale: expected a value in [0, 100]"},
      {"nlos_hard_bias_median_m", "1e200", "nlos_hard_bias_median_m: expected a value in [0, 100]"},
      {"nlos_soft_bias_shape", "300", "nlos_soft_bias_shape: expected a value in [0, 3]"},
      {"range_bias_m", "-1e308", "range_bias_m: expected a value in [-100, 100]"},
      {"sigma_per_m", "1e308", "sigma_per_m: expected a value in [0, 0.1]"},
      {"fp_ref_dbm", "1e308", "fp_ref_dbm: expected a value in [-150, 0]"},
      {"mp_richness_db", "1e308", "mp_richness_db: expected a value in [-50, 50]"},
      {"fp_slope", "1e308", "fp_slope: expected a value in [0, 10]"},
      {"range_quantum_m", "1e308", "range_quantum_m: expected a value in [0, 1]"},
      {"carrier_frequency_hz", "1e308", "carrier_frequency_hz: expected a value in [3.1e+09, 1.06e+10]"},
      {"anchor_offset.3", "1e308", "anchor_offset.3: expected a value in [-100, 100], got 1e+308"},
      {"anchor_gain_db.3", "-1e308", "anchor_gain_db.3: expected a value in [-50, 50]"},
  };
  for (const auto& row : rows) {
    ChannelOptions o;
    std::string why;
    ASSERT_TRUE(o.Set(row.key, row.value, &why)) << why;
    EXPECT_FALSE(o.IsValid(&why)) << row.key << "=" << row.value;
    EXPECT_NE(why.find(row.why_contains), std::string::npos) << "got: " << why;
  }
}

// The widest allowed NLOS excess (100x scale, 100 m median, shape 3) still reports a range a LinkTrack
// frame and every reader accept: the range is clamped to NodeFrame2's int24 mm.
TEST(ChannelModel, ExtremeAllowedNlosBiasStaysWithinTheReportableRange) {
  ChannelOptions o = Opts();
  std::string why;
  for (const auto& [key, value] : {std::pair<const char*, const char*>{"nlos_bias_scale", "100"},
                                   {"material_delay_scale", "100"},
                                   {"nlos_soft_bias_median_m", "100"},
                                   {"nlos_soft_bias_shape", "3"}}) {
    ASSERT_TRUE(o.Set(key, value, &why)) << why;
  }
  ASSERT_TRUE(o.IsValid(&why)) << why;
  ChannelModel model(o, Materials(), 5);
  const DirectPath path = Path(6.0, {Cross(kDrywall, 0.1)});
  double largest_m = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const auto out = model.Measure(10.0 * i, 1, path, nullptr);
    if (!out) continue;
    ASSERT_TRUE(std::isfinite(out->range_m));
    largest_m = std::max(largest_m, out->range_m);
  }
  EXPECT_LE(largest_m, ChannelOptions::kMaxReportedRangeM);
  EXPECT_EQ(largest_m, ChannelOptions::kMaxReportedRangeM);  // the tail reaches the clamp
}

}  // namespace
}  // namespace uwb::sim
