#include "sim/channel_model.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <tuple>
#include <utility>

#include "core/error.h"
#include "core/measurement.h"
#include "core/text.h"

namespace uwb::sim {
namespace {

// Anchor ids below this get an O(1) slot lookup; others fall back to a linear scan (rare).
constexpr int kSmallIds = 1024;
constexpr double kLn10Over10 = 0.23025850929940458;  // ln(10) / 10: 10^(x/10) == exp(x * kLn10Over10)
constexpr double k10OverLn10 = 4.3429448190325175;   // 10 / ln(10): 10 log10(x) == k10OverLn10 * ln(x)

// A parameter's allowed values: [lo, hi], or (lo, hi] when lower_open. Each range is physical or sourced
// (sim/README.md, "Parameters", column "range"), so that no allowed value can make a reported range or
// power non-finite or put it outside what the readers accept (core/README.md).
struct Field {
  const char* key;
  double ChannelOptions::*member;
  double lo;
  double hi;
  bool lower_open = false;
};

// Bounds shared by several keys (sim/README.md gives the reasons).
constexpr double kMaxSigmaM = 10.0;          // 100x the NLOS noise assumption; more is not a ranging module
constexpr double kMaxBiasMedianM = 100.0;    // the paper's LinkTrack range (100 m)
constexpr double kMaxBiasShape = 3.0;        // log-normal sigma: p99 = 1000x the median
constexpr double kMaxScale = 100.0;          // stress knobs: 100x the modelled NLOS delay and excess
constexpr double kMaxTauS = 86400.0;         // one simulated run's longest duration (sim::kMaxDurationS)
constexpr double kMinPowerDbm = -150.0;      // the readers' power range, [-150, 0] dBm (core/README.md)
constexpr double kMaxPowerDbm = 0.0;
constexpr double kMaxSigmaDb = 50.0;         // ~8x eWINE's largest shadowing SD (6.59 dB)
constexpr double kMaxLossDb = 150.0;         // the whole reported power range
constexpr double kMaxPathLossExponent = 10.0;  // indoor exponents are 1.6..6 (Rappaport, Table 4.2)

// The one table behind Set, Keys and IsValid, so a new parameter cannot be settable but unchecked.
const Field kFields[] = {
    {"sigma_los_m", &ChannelOptions::sigma_los_m, 0.0, kMaxSigmaM},
    {"sigma_nlos_soft_m", &ChannelOptions::sigma_nlos_soft_m, 0.0, kMaxSigmaM},
    {"sigma_nlos_hard_m", &ChannelOptions::sigma_nlos_hard_m, 0.0, kMaxSigmaM},
    {"sigma_per_m", &ChannelOptions::sigma_per_m, 0.0, 0.1},
    {"ar1_variance_fraction", &ChannelOptions::ar1_variance_fraction, 0.0, 1.0},
    {"ar1_tau_s", &ChannelOptions::ar1_tau_s, 0.0, kMaxTauS, true},
    {"nlos_soft_bias_median_m", &ChannelOptions::nlos_soft_bias_median_m, 0.0, kMaxBiasMedianM},
    {"nlos_soft_bias_shape", &ChannelOptions::nlos_soft_bias_shape, 0.0, kMaxBiasShape},
    {"nlos_hard_bias_median_m", &ChannelOptions::nlos_hard_bias_median_m, 0.0, kMaxBiasMedianM},
    {"nlos_hard_bias_shape", &ChannelOptions::nlos_hard_bias_shape, 0.0, kMaxBiasShape},
    {"range_bias_m", &ChannelOptions::range_bias_m, -kMaxBiasMedianM, kMaxBiasMedianM},
    {"anchor_bias_sd_m", &ChannelOptions::anchor_bias_sd_m, 0.0, kMaxSigmaM},
    {"slow_sigma_m", &ChannelOptions::slow_sigma_m, 0.0, kMaxSigmaM},
    {"slow_tau_s", &ChannelOptions::slow_tau_s, 0.0, kMaxTauS, true},
    {"gross_error_rate_hz", &ChannelOptions::gross_error_rate_hz, 0.0, 1000.0},
    {"gross_error_duration_s", &ChannelOptions::gross_error_duration_s, 0.0, kMaxTauS},
    {"gross_error_min_fraction", &ChannelOptions::gross_error_min_fraction, 0.0, 1.0},
    {"gross_error_max_fraction", &ChannelOptions::gross_error_max_fraction, 0.0, 1.0},
    {"nlos_bias_scale", &ChannelOptions::nlos_bias_scale, 0.0, kMaxScale},
    {"material_delay_scale", &ChannelOptions::material_delay_scale, 0.0, kMaxScale},
    {"range_quantum_m", &ChannelOptions::range_quantum_m, 0.0, 1.0},
    {"max_range_m", &ChannelOptions::max_range_m, 0.0, ChannelOptions::kMaxReportedRangeM, true},
    {"fp_ref_dbm", &ChannelOptions::fp_ref_dbm, kMinPowerDbm, kMaxPowerDbm},
    {"fp_slope", &ChannelOptions::fp_slope, 0.0, kMaxPathLossExponent},
    {"mp_ref_dbm", &ChannelOptions::mp_ref_dbm, kMinPowerDbm, kMaxPowerDbm},
    {"mp_slope", &ChannelOptions::mp_slope, 0.0, kMaxPathLossExponent},
    {"mp_loss_fraction", &ChannelOptions::mp_loss_fraction, 0.0, 1.0},
    {"nlos_fp_loss_db_per_m", &ChannelOptions::nlos_fp_loss_db_per_m, 0.0, 10.0},
    {"hard_fp_extra_loss_db", &ChannelOptions::hard_fp_extra_loss_db, 0.0, kMaxLossDb},
    // The UWB band: 3.1-10.6 GHz (FCC 02-48); DW1000 channels 1-7 lie within it.
    {"carrier_frequency_hz", &ChannelOptions::carrier_frequency_hz, 3.1e9, 10.6e9},
    {"material_loss_cv", &ChannelOptions::material_loss_cv, 0.0, 10.0},
    {"mp_richness_db", &ChannelOptions::mp_richness_db, -kMaxSigmaDb, kMaxSigmaDb},
    {"fp_sigma_los_db", &ChannelOptions::fp_sigma_los_db, 0.0, kMaxSigmaDb},
    {"fp_sigma_nlos_db", &ChannelOptions::fp_sigma_nlos_db, 0.0, kMaxSigmaDb},
    {"mp_sigma_los_db", &ChannelOptions::mp_sigma_los_db, 0.0, kMaxSigmaDb},
    {"mp_sigma_nlos_db", &ChannelOptions::mp_sigma_nlos_db, 0.0, kMaxSigmaDb},
    {"fp_ceiling_dbm", &ChannelOptions::fp_ceiling_dbm, kMinPowerDbm, kMaxPowerDbm},
    {"fp_saturation_db", &ChannelOptions::fp_saturation_db, 0.0, kMaxLossDb, true},
    {"rx_ceiling_dbm", &ChannelOptions::rx_ceiling_dbm, kMinPowerDbm, kMaxPowerDbm},
    {"rx_saturation_db", &ChannelOptions::rx_saturation_db, 0.0, kMaxLossDb, true},
    {"fp_floor_dbm", &ChannelOptions::fp_floor_dbm, kMinPowerDbm, kMaxPowerDbm},
    {"rx_floor_dbm", &ChannelOptions::rx_floor_dbm, kMinPowerDbm, kMaxPowerDbm},
    {"fp_detection_floor_dbm", &ChannelOptions::fp_detection_floor_dbm, kMinPowerDbm, kMaxPowerDbm},
    {"power_quantum_db", &ChannelOptions::power_quantum_db, 0.0, 10.0},
    {"min_distance_m", &ChannelOptions::min_distance_m, 0.0, kMaxBiasMedianM, true},
    {"packet_loss_probability", &ChannelOptions::packet_loss_probability, 0.0, 1.0},
};

// anchor_offset.<id> and anchor_gain_db.<id>: the same bounds as range_bias_m and mp_richness_db.
constexpr double kMaxAnchorOffsetM = kMaxBiasMedianM;
constexpr double kMaxAnchorGainDb = kMaxSigmaDb;

constexpr const char kAnchorOffsetPrefix[] = "anchor_offset.";
constexpr const char kAnchorGainPrefix[] = "anchor_gain_db.";

bool InRange(double value, double lo, double hi, bool lower_open) {
  return (lower_open ? value > lo : value >= lo) && value <= hi;
}

std::string Describe(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// "[0, 100]", "(0, 86400]", "[3.1e+09, 1.06e+10]".
std::string RangeText(double lo, double hi, bool lower_open) {
  return (lower_open ? "(" : "[") + Describe(lo) + ", " + Describe(hi) + "]";
}

// The module's compressing power estimate: ~p far under the ceiling, tends to the ceiling above it.
double Saturate(double p_dbm, double ceiling_dbm, double softness_db) {
  const double u = (ceiling_dbm - p_dbm) / softness_db;
  // softplus(u) = u + log(1 + exp(-u)) for u > 0; past u = 20 the correction is < 3e-9 * softness dB.
  // (log rather than log1p: glibc log1p is several times slower, and 0.5 dB steps hide the difference.)
  if (u > 20.0) return p_dbm;
  const double softplus = u > 0.0 ? u + std::log(1.0 + std::exp(-u)) : std::log(1.0 + std::exp(u));
  return ceiling_dbm - softness_db * softplus;
}

double Quantize(double value, double quantum) {
  if (quantum <= 0.0) return value;
  return std::round(value / quantum) * quantum;
}

}  // namespace

bool ChannelOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  for (const Field& field : kFields) {
    const double value = this->*field.member;
    const std::string key = field.key;
    if (!std::isfinite(value)) return fail(key + ": expected a finite number, got " + Describe(value));
    if (!InRange(value, field.lo, field.hi, field.lower_open)) {
      return fail(key + ": expected a value in " + RangeText(field.lo, field.hi, field.lower_open) + ", got " +
                  Describe(value));
    }
  }
  for (const auto& [prefix, map, bound] : {std::make_tuple(kAnchorOffsetPrefix, &anchor_offset_m, kMaxAnchorOffsetM),
                                           std::make_tuple(kAnchorGainPrefix, &anchor_gain_db, kMaxAnchorGainDb)}) {
    for (const auto& [id, value] : *map) {
      const std::string key = prefix + std::to_string(id);
      if (id < 0 || id > core::kMaxAnchorId) {
        return fail(key + ": expected an anchor id in [0, " + std::to_string(core::kMaxAnchorId) + "]");
      }
      if (!std::isfinite(value)) return fail(key + ": expected a finite number, got " + Describe(value));
      if (!InRange(value, -bound, bound, false)) {
        return fail(key + ": expected a value in " + RangeText(-bound, bound, false) + ", got " + Describe(value));
      }
    }
  }
  if (gross_error_min_fraction > gross_error_max_fraction) {
    return fail("gross_error_min_fraction: expected a value <= gross_error_max_fraction (" +
                Describe(gross_error_max_fraction) + "), got " + Describe(gross_error_min_fraction));
  }
  if (fp_floor_dbm >= fp_ceiling_dbm) {
    return fail("fp_floor_dbm: expected a value below fp_ceiling_dbm (" + Describe(fp_ceiling_dbm) +
                "), got " + Describe(fp_floor_dbm));
  }
  if (rx_floor_dbm >= rx_ceiling_dbm) {
    return fail("rx_floor_dbm: expected a value below rx_ceiling_dbm (" + Describe(rx_ceiling_dbm) +
                "), got " + Describe(rx_floor_dbm));
  }
  return true;
}

bool ChannelOptions::Set(const std::string& key, const std::string& value, std::string* why) {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  // Numbers are decimal (core::ParseFiniteDouble: "0x1", " 1", "nan" and "1e999" are not numbers).
  double number = 0.0;
  for (const auto& [prefix, map, unit] :
       {std::make_tuple(kAnchorOffsetPrefix, &anchor_offset_m, "metres"),
        std::make_tuple(kAnchorGainPrefix, &anchor_gain_db, "dB")}) {
    const std::string p = prefix;
    if (key.compare(0, p.size(), p) != 0) continue;
    const std::string id_text = key.substr(p.size());
    long id = 0;
    const bool digits = !id_text.empty() && id_text.find_first_not_of("0123456789") == std::string::npos;
    if (!digits || !core::ParseInteger(id_text, &id) || id > core::kMaxAnchorId) {
      return fail(key + ": expected " + p + "<integer anchor id in [0, " + std::to_string(core::kMaxAnchorId) +
                  "]>, got id '" + id_text + "'");
    }
    if (!core::ParseFiniteDouble(value, &number)) {
      return fail(key + ": expected a number (" + unit + "), got '" + value + "'");
    }
    (*map)[static_cast<int>(id)] = number;
    return true;
  }
  for (const Field& field : kFields) {
    if (key == field.key) {
      if (!core::ParseFiniteDouble(value, &number)) return fail(key + ": expected a number, got '" + value + "'");
      this->*field.member = number;
      return true;
    }
  }
  std::string known;
  for (const std::string& k : Keys()) known += (known.empty() ? "" : ", ") + k;
  return fail("unknown channel parameter '" + key + "' (known: " + known + ")");
}

std::vector<std::string> ChannelOptions::Keys() {
  std::vector<std::string> keys;
  for (const Field& field : kFields) keys.emplace_back(field.key);
  keys.emplace_back(std::string(kAnchorOffsetPrefix) + "<id>");
  keys.emplace_back(std::string(kAnchorGainPrefix) + "<id>");
  return keys;
}

std::vector<std::pair<std::string, double>> ChannelOptions::Values() const {
  std::vector<std::pair<std::string, double>> values;
  for (const Field& field : kFields) values.emplace_back(field.key, this->*field.member);
  for (const auto& [id, offset_m] : anchor_offset_m) values.emplace_back(kAnchorOffsetPrefix + std::to_string(id), offset_m);
  for (const auto& [id, gain_db] : anchor_gain_db) values.emplace_back(kAnchorGainPrefix + std::to_string(id), gain_db);
  return values;
}

ChannelModel::ChannelModel(ChannelOptions options, std::vector<Material> materials, uint64_t seed)
    : options_(std::move(options)), rng_(seed), slot_of_small_id_(kSmallIds, -1) {
  // Options come from the user (--set, scene YAML): bad ones are input errors, not broken invariants.
  std::string why;
  if (!options_.IsValid(&why)) core::ThrowInputError("channel options", why);
  materials_.reserve(materials.size());
  for (const Material& m : materials) {
    MaterialCache c;
    // Delay: a slab of index n = sqrt(eps_r) lengthens the optical path by t (n - 1).
    c.delay_m_per_m = std::sqrt(std::max(1.0, m.relative_permittivity)) - 1.0;
    c.attenuation_db_per_m = m.attenuation_db_per_m;
    c.reflection_loss_db = m.reflection_loss_db;
    materials_.push_back(c);
  }
  anchors_.reserve(16);
  white_scale_ = std::sqrt(1.0 - options_.ar1_variance_fraction);
  ar1_scale_ = std::sqrt(options_.ar1_variance_fraction);
}

const ChannelModel::MaterialCache& ChannelModel::MaterialAt(int index) const {
  UWB_CHECK_MSG(index >= 0 && index < static_cast<int>(materials_.size()),
                "Crossing/ReflectedPath material_index out of the scene's material table");
  return materials_[index];
}

double ChannelModel::CrossingLossDb(const DirectPath& direct) const {
  double loss_db = 0.0;
  for (const Crossing& c : direct.crossings) loss_db += MaterialAt(c.material_index).attenuation_db_per_m * c.thickness_m;
  return loss_db;
}

double ChannelModel::MeanDirectFpDbm(const DirectPath& direct) const {
  const double d = std::max(direct.length_m, options_.min_distance_m);
  const double per_m_db = direct.crossings.empty() ? 0.0 : options_.nlos_fp_loss_db_per_m * direct.length_m;
  return options_.fp_ref_dbm - options_.fp_slope * k10OverLn10 * std::log(d) - CrossingLossDb(direct) - per_m_db;
}

bool ChannelModel::DirectPathDetectable(const DirectPath& direct) const {
  if (direct.length_m > options_.max_range_m) return false;
  return MeanDirectFpDbm(direct) >= options_.fp_detection_floor_dbm;
}

double ChannelModel::Uniform() {
  // 53 random bits -> [0, 1); the same on every platform (std::uniform_real_distribution is not pinned).
  return static_cast<double>(rng_() >> 11) * (1.0 / 9007199254740992.0);
}

double ChannelModel::Normal() {
  // Marsaglia polar method: our own, so the stream is fixed by the seed, not by the standard library.
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  double u, v, s;
  do {
    u = 2.0 * Uniform() - 1.0;
    v = 2.0 * Uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_normal_ = v * f;
  has_spare_normal_ = true;
  return u * f;
}

ChannelModel::AnchorState& ChannelModel::StateFor(int anchor_id, double t_s, bool* fresh) {
  int slot = -1;
  if (anchor_id >= 0 && anchor_id < kSmallIds) {
    slot = slot_of_small_id_[anchor_id];
  } else {
    for (size_t i = 0; i < anchors_.size(); ++i) {
      if (anchors_[i].anchor_id == anchor_id) {
        slot = static_cast<int>(i);
        break;
      }
    }
  }
  *fresh = slot < 0;
  if (slot < 0) {
    AnchorState state;
    state.anchor_id = anchor_id;
    state.last_t_s = t_s;
    const auto it = options_.anchor_offset_m.find(anchor_id);
    state.offset_m = it == options_.anchor_offset_m.end() ? 0.0 : it->second;
    const auto gain = options_.anchor_gain_db.find(anchor_id);
    state.gain_db = gain == options_.anchor_gain_db.end() ? 0.0 : gain->second;
    slot = static_cast<int>(anchors_.size());
    anchors_.push_back(state);
    if (anchor_id >= 0 && anchor_id < kSmallIds) slot_of_small_id_[anchor_id] = slot;
  }
  return anchors_[slot];
}

double ChannelModel::KnifeEdgeLossDb(const DiffractedPath& path) const {
  // ITU-R P.526-15 section 4.1: v = h sqrt((2 / lambda) (1/d1 + 1/d2)) (eq. 26). The path difference of
  // an edge at height h above the straight line is Delta = h^2 / 2 (1/d1 + 1/d2), so v = 2 sqrt(Delta /
  // lambda), exactly the geometry the world hands over. J(v) is the approximation of eq. 31, valid for
  // v > -0.78 (6 dB at grazing incidence, v = 0). A UWB pulse is wideband; the loss is taken at the
  // band centre (carrier_frequency_hz).
  const double lambda_m = 299792458.0 / options_.carrier_frequency_hz;
  const double v = 2.0 * std::sqrt(std::max(0.0, path.excess_m) / lambda_m);
  const double w = v - 0.1;
  return 6.9 + 20.0 * std::log10(std::sqrt(w * w + 1.0) + w);
}

double ChannelModel::MaxDiffractionExcessM(double direct_length_m) const {
  const ChannelOptions& o = options_;
  const double d = std::max(direct_length_m, o.min_distance_m);
  const double budget_db = o.fp_ref_dbm - o.fp_slope * k10OverLn10 * std::log(d) - o.nlos_fp_loss_db_per_m * d -
                           o.hard_fp_extra_loss_db - o.fp_detection_floor_dbm + o.fp_sigma_nlos_db;
  if (budget_db <= 6.0) return 0.0;  // not even a grazing edge (J(0) = 6 dB) fits
  // Invert J(v) = 6.9 + 20 log10(sqrt(w^2 + 1) + w), w = v - 0.1: y = sqrt(w^2 + 1) + w gives w = (y^2 - 1) / 2y.
  const double y = std::pow(10.0, (budget_db - 6.9) / 20.0);
  const double v = std::max(0.0, (y * y - 1.0) / (2.0 * y) + 0.1);
  const double lambda_m = 299792458.0 / o.carrier_frequency_hz;
  return v * v * lambda_m / 4.0;
}

std::optional<ChannelOutput> ChannelModel::Measure(double t_s, int anchor_id, const DirectPath& direct,
                                                   const ReflectedPath* reflection,
                                                   const DiffractedPath* diffraction) {
  const ChannelOptions& o = options_;
  ChannelOutput out;

  // Which path is the first detectable one, its length, the dB it loses (material_db hits the
  // multipath energy too, in part; per_m_db only the first path) and the delay it picks up.
  // Hot path (~450k calls/s in the generator): one log per path, no allocation.
  double path_m = direct.length_m;
  double log_d = k10OverLn10 * std::log(std::max(path_m, o.min_distance_m));
  double material_db = 0.0, per_m_db = 0.0, delay_m = 0.0;
  double bias_median_m = 0.0, bias_shape = 0.0, sigma0_m = o.sigma_los_m;
  double fp_sigma_db = o.fp_sigma_los_db, mp_sigma_db = o.mp_sigma_los_db;
  bool nlos = false;
  if (!direct.crossings.empty()) {
    for (const Crossing& c : direct.crossings) {
      const MaterialCache& m = MaterialAt(c.material_index);
      material_db += m.attenuation_db_per_m * c.thickness_m;
      delay_m += m.delay_m_per_m * c.thickness_m;
    }
    per_m_db = o.nlos_fp_loss_db_per_m * path_m;
  }
  const double direct_fp_dbm = o.fp_ref_dbm - o.fp_slope * log_d - material_db - per_m_db;
  const Eigen::Vector3d* p_W_turn = nullptr;
  if (direct.length_m <= o.max_range_m && direct_fp_dbm >= o.fp_detection_floor_dbm) {
    if (direct.crossings.empty()) {
      out.condition = core::Condition::kLos;
    } else {
      out.condition = core::Condition::kNlosSoft;
      nlos = true;
      bias_median_m = o.nlos_soft_bias_median_m;
      bias_shape = o.nlos_soft_bias_shape;
      sigma0_m = o.sigma_nlos_soft_m;
      mp_sigma_db = o.mp_sigma_nlos_db;
      if (o.material_loss_cv > 0.0) {
        // Each crossing's loss is drawn around its mean; that spread is the NLOS excess of the fp
        // shadowing (ChannelOptions::material_loss_cv), so the shadowing itself stays the LOS one.
        material_db = 0.0;
        for (const Crossing& c : direct.crossings) {
          const double mean_db = MaterialAt(c.material_index).attenuation_db_per_m * c.thickness_m;
          material_db += std::max(0.0, mean_db * (1.0 + o.material_loss_cv * Normal()));
        }
      } else {
        fp_sigma_db = o.fp_sigma_nlos_db;
      }
    }
  } else {
    // Blocked: the first path goes around the obstacle. Of the diffracted and the reflected path, the
    // shorter one whose mean first path is detectable arrives first; when neither is, the stronger one
    // is tried (its shadowed power may still be heard).
    struct Candidate {
      double length_m, loss_db, mean_fp_dbm;
      const Eigen::Vector3d* p_W;
    };
    Candidate candidates[2];
    int n = 0;
    auto add = [&](double length_m, double loss_db, const Eigen::Vector3d* p_W) {
      if (length_m > o.max_range_m) return;
      const double mean = o.fp_ref_dbm - o.fp_slope * k10OverLn10 * std::log(std::max(length_m, o.min_distance_m)) -
                          loss_db - o.nlos_fp_loss_db_per_m * length_m;
      candidates[n++] = {length_m, loss_db, mean, p_W};
    };
    if (diffraction != nullptr) add(diffraction->length_m, KnifeEdgeLossDb(*diffraction) + o.hard_fp_extra_loss_db, &diffraction->p_WEdge);
    if (reflection != nullptr) {
      add(reflection->length_m, MaterialAt(reflection->material_index).reflection_loss_db + o.hard_fp_extra_loss_db,
          &reflection->p_WBounce);
    }
    if (n == 0) return std::nullopt;
    int best = -1;
    for (int k = 0; k < n; ++k) {
      if (candidates[k].mean_fp_dbm < o.fp_detection_floor_dbm) continue;
      if (best < 0 || candidates[k].length_m < candidates[best].length_m) best = k;
    }
    if (best < 0) best = n == 2 && candidates[1].mean_fp_dbm > candidates[0].mean_fp_dbm ? 1 : 0;
    const Candidate& c = candidates[best];
    out.condition = core::Condition::kNlosHard;
    nlos = true;
    path_m = c.length_m;
    log_d = k10OverLn10 * std::log(std::max(path_m, o.min_distance_m));
    material_db = c.loss_db;
    per_m_db = o.nlos_fp_loss_db_per_m * path_m;
    delay_m = 0.0;  // both legs are clear
    bias_median_m = o.nlos_hard_bias_median_m;
    bias_shape = o.nlos_hard_bias_shape;
    sigma0_m = o.sigma_nlos_hard_m;
    fp_sigma_db = o.fp_sigma_nlos_db;
    mp_sigma_db = o.mp_sigma_nlos_db;
    p_W_turn = c.p_W;
  }
  out.p_W_turn = p_W_turn != nullptr ? *p_W_turn : Eigen::Vector3d::Zero();
  out.diffracted = p_W_turn != nullptr && diffraction != nullptr && p_W_turn == &diffraction->p_WEdge;

  bool fresh = false;
  AnchorState& state = StateFor(anchor_id, t_s, &fresh);

  // Powers in the reported domain: log-distance first path and diffuse energy, shadowed, power-summed.
  const double fp_dbm = o.fp_ref_dbm - o.fp_slope * log_d - material_db - per_m_db + state.gain_db + fp_sigma_db * Normal();
  const double mp_dbm = o.mp_ref_dbm + o.mp_richness_db - o.mp_slope * log_d - o.mp_loss_fraction * material_db +
                        state.gain_db + mp_sigma_db * Normal();
  if (fp_dbm < o.fp_detection_floor_dbm) return std::nullopt;
  if (o.packet_loss_probability > 0.0 && Uniform() < o.packet_loss_probability) return std::nullopt;
  const double hi = std::max(fp_dbm, mp_dbm), lo = std::min(fp_dbm, mp_dbm);
  // Power sum; a term more than 60 dB under the other adds < 1e-6 dB.
  const double rx_dbm = hi - lo > 60.0 ? hi : hi + k10OverLn10 * std::log(1.0 + std::exp((lo - hi) * kLn10Over10));
  out.fp_rssi_dbm =
      Quantize(std::max(Saturate(fp_dbm, o.fp_ceiling_dbm, o.fp_saturation_db), o.fp_floor_dbm), o.power_quantum_db);
  out.rx_rssi_dbm =
      Quantize(std::max(Saturate(rx_dbm, o.rx_ceiling_dbm, o.rx_saturation_db), o.rx_floor_dbm), o.power_quantum_db);

  // Range: path + NLOS (material delay + heavy-tailed excess) + anchor offset + white + AR(1) noise
  // + the slow per-anchor AR(1), and now and then a gross short burst.
  double gross_p = 0.0;
  if (fresh) {
    state.z = Normal();
    state.slow_z = Normal();
    state.offset_m += o.anchor_bias_sd_m * Normal();
  } else {
    const double dt_s = t_s - state.last_t_s;
    if (dt_s < 0.0) {
      state.z = Normal();  // time went backwards: restart the process
      state.slow_z = Normal();
      state.gross_until_s = -1.0;
    } else if (dt_s > 0.0) {
      // Ticks at a fixed rate give the same step up to rounding: reuse exp() across anchors and ticks.
      if (std::abs(dt_s - cached_dt_s_) > 1e-9 * cached_dt_s_) {
        cached_dt_s_ = dt_s;
        cached_ar1_a_ = std::exp(-dt_s / o.ar1_tau_s);
        cached_ar1_innovation_ = std::sqrt(std::max(0.0, 1.0 - cached_ar1_a_ * cached_ar1_a_));
        cached_slow_a_ = std::exp(-dt_s / o.slow_tau_s);
        cached_slow_innovation_ = std::sqrt(std::max(0.0, 1.0 - cached_slow_a_ * cached_slow_a_));
        cached_gross_p_ = -std::expm1(-o.gross_error_rate_hz * dt_s);
      }
      state.z = cached_ar1_a_ * state.z + cached_ar1_innovation_ * Normal();
      state.slow_z = cached_slow_a_ * state.slow_z + cached_slow_innovation_ * Normal();
      gross_p = cached_gross_p_;
    }
  }
  state.last_t_s = t_s;
  const double sigma_m = sigma0_m + o.sigma_per_m * path_m;
  double range_m = path_m + state.offset_m + o.range_bias_m + sigma_m * (white_scale_ * Normal() + ar1_scale_ * state.z) +
                   o.slow_sigma_m * state.slow_z;
  if (nlos) {
    const double bias_m = bias_median_m > 0.0 ? bias_median_m * std::exp(bias_shape * Normal()) : 0.0;
    range_m += o.nlos_bias_scale * (o.material_delay_scale * delay_m + bias_m);
  }
  if (t_s >= state.gross_until_s && gross_p > 0.0 && Uniform() < gross_p) {
    // A burst starts (Hanyang: ~3 consecutive short reports on one anchor; the fraction is held).
    state.gross_until_s = t_s + o.gross_error_duration_s;
    state.gross_fraction =
        o.gross_error_min_fraction + (o.gross_error_max_fraction - o.gross_error_min_fraction) * Uniform();
  }
  out.gross = t_s < state.gross_until_s;
  if (out.gross) range_m -= state.gross_fraction * path_m;
  out.range_m = Quantize(std::clamp(range_m, 0.0, ChannelOptions::kMaxReportedRangeM), o.range_quantum_m);
  return out;
}

}  // namespace uwb::sim
