#pragma once
// The UWB channel model: path geometry in, what a DW1000 / LinkTrack module reports out. Pure: no Bullet.
// (Interface agreed between the world and the channel work; see sim/README.md for every parameter.)
//
// All powers below are in the *reported* domain: what the module's own power estimate prints (DW1000 User
// Manual §4.7.1-4.7.2 formulas, A = 121.74 at PRF 64 MHz), not the power at the antenna. The module's
// estimate compresses (slope well under the free-space 2.0 per decade), so the log-distance slopes here are
// fitted to what real DWM1000s report (../shared/data/ewine_features.csv, tools/fit_channel.py).
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/measurement.h"
#include "sim/material.h"
#include "sim/path_geometry.h"

namespace uwb::sim {

// Every tunable number of the model, with its default, unit and source documented in sim/README.md.
// Defaults marked "fit" come from tools/fit_channel.py on ../shared/data: the range noise from
// hanyang_los_trajA_case1.csv (DWM1001, LOS, RTK truth), the powers from ewine_features.csv (DWM1000,
// ch 2, PRF 64, per class and distance bin). "assumption" values say why.
struct ChannelOptions {
  // ---- Range ----
  // Range noise sigma (white + AR(1) together) by condition, metres; sigma(d) = sigma_<cond>_m +
  // sigma_per_m * d. LOS: fit to the Hanyang LOS range errors (tools/fit_channel.py); NLOS: assumption.
  double sigma_los_m = 0.034;
  double sigma_nlos_soft_m = 0.10;
  double sigma_nlos_hard_m = 0.15;
  double sigma_per_m = 0.0001;  // growth of sigma with path length, metres of sigma per metre (fit)
  // Share of the noise variance that is time-correlated (AR(1)), 0..1, and its correlation time, s (fit:
  // Hanyang variogram at 0.1-0.8 s gives 0.9988 and 0.63 s).
  double ar1_variance_fraction = 0.99;
  double ar1_tau_s = 0.63;
  // Positive NLOS excess bias, log-normal: median_m * exp(shape * N(0,1)), metres (heavy right tail).
  // Assumption: the shared data has no NLOS ground truth to fit it (sim/README.md).
  double nlos_soft_bias_median_m = 0.10;
  double nlos_soft_bias_shape = 0.8;
  double nlos_hard_bias_median_m = 0.25;
  double nlos_hard_bias_shape = 1.0;
  // ---- LOS error beyond the fast noise (fit: Hanyang LOS log, tools/fit_channel.py fit_los_error) ----
  // Common offset of every range, metres. Hanyang's per-anchor medians average +0.066 m, but its ground
  // truth has a fitted antenna height, which absorbs an unknown part of a common offset: 0 by default.
  double range_bias_m = 0.0;
  // Per-anchor constant offset ~ N(0, sd), drawn once per anchor id from the seed, metres (fit: SD of
  // Hanyang's four per-anchor median errors, 0.023 m; an antenna-delay calibration residual).
  double anchor_bias_sd_m = 0.023;
  // Slow per-anchor AR(1) range error, sigma metres and time constant s (fit: Hanyang robust SD about
  // each anchor's median, 0.098 m, minus the fast sigma in quadrature; tau from the variogram at
  // 1-60 s). Physically the DW1000's signal-level- and orientation-dependent range bias (Decawave
  // APS011) changing as the tag moves.
  double slow_sigma_m = 0.092;
  double slow_tau_s = 29.0;
  // Gross errors: bursts on one anchor in which the range reads short by a fraction of the path drawn
  // uniformly in [min, max] (held for the burst). Onset rate per anchor-second, 1/s; duration, s
  // (fit: Hanyang's 13 bursts of |error| > 1 m, 0.38 % of rows, all short, 0.07-0.88 of the range).
  double gross_error_rate_hz = 0.014;
  double gross_error_duration_s = 0.3;
  double gross_error_min_fraction = 0.0685;
  double gross_error_max_fraction = 0.883;
  // Global scale on everything NLOS adds to the range (material delay + excess bias), unitless >= 0.
  double nlos_bias_scale = 1.0;
  // Scale on the material delay thickness * (sqrt(eps_r) - 1) of every crossing, unitless >= 0.
  double material_delay_scale = 1.0;
  // Constant range offset per anchor id, metres (key "anchor_offset.<id>"), e.g. an antenna delay error.
  std::map<int, double> anchor_offset_m;
  // Constant power offset per anchor id, dB, added to the first path and the multipath energy (key
  // "anchor_gain_db.<id>"): the anchor antenna's gain relative to the calibrated one.
  std::map<int, double> anchor_gain_db;
  // The largest range a module reports, metres: LinkTrack NodeFrame2's `dis` is an int24 of mm. Reported
  // ranges are clamped to it (a heavy-tailed NLOS excess could otherwise exceed what readers accept).
  static constexpr double kMaxReportedRangeM = 8388.607;
  // Reported range resolution, metres (LinkTrack: 1 mm).
  double range_quantum_m = 0.001;
  // Beyond this path length nothing is heard, metres (the paper: LinkTrack "measures up to 100 metres").
  double max_range_m = 100.0;

  // ---- Powers (reported domain, dBm; "10log10(d)" with d in metres, clamped to min_distance_m) ----
  // Before the module's compression (below): first path fp_ref_dbm - fp_slope * 10 log10(d) - losses,
  // diffuse multipath energy mp_ref_dbm - mp_slope * 10 log10(d) - mp_loss_fraction * losses, and the
  // total received power rx = fp (+) mp (power sum). All fit to eWINE.
  double fp_ref_dbm = -80.82;
  double fp_slope = 1.13;
  double mp_ref_dbm = -80.02;
  double mp_slope = 1.00;
  // Of the dB a crossing or reflection removes from the first path, the share the multipath energy also
  // loses (the rest arrives around the obstacle), 0..1 (fit).
  double mp_loss_fraction = 0.62;
  // Extra first-path loss of an obstructed (NLOS) path per metre of its length, dB/m (fit). It hits
  // the first path only (the diffuse energy arrives around the obstacle), so RSSD grows with range
  // under NLOS as in eWINE.
  double nlos_fp_loss_db_per_m = 0.33;
  // Extra first-path loss for a reflection, on top of the material's reflection_loss_db, dB (assumption).
  double hard_fp_extra_loss_db = 0.0;
  // Carrier frequency for the knife-edge diffraction parameter, Hz (DW1000 channel 2 centre, 3993.6 MHz,
  // DW1000 datasheet; eWINE was recorded on channel 2).
  double carrier_frequency_hz = 3993.6e6;
  // Per-crossing spread of a material's loss: the loss of one crossing is mean * (1 + cv * N(0,1)),
  // clipped at 0, drawn per report (fit: eWINE's NLOS first-path shadowing exceeds its LOS one by
  // sqrt(6.59^2 - 5.30^2) = 3.9 dB on the 11.23 dB eWINE obstruction, cv 0.35; the same 3.9 dB LOS-to-NLOS
  // excess as the IEEE 802.15.4a office model's shadowing, 1.9 -> 3.9 dB, Molisch et al. 2006 Table I).
  // With the spread, a crossed path's fp shadowing is fp_sigma_los_db plus this spread.
  double material_loss_cv = 0.35;
  // Multipath richness of the site: offset of the diffuse multipath energy, dB (0 = eWINE's average
  // site). Domain randomization draws it per run.
  double mp_richness_db = 0.0;
  // Shadowing (per-report Gaussian) on fp and on the multipath energy, dB, LOS / NLOS (fit).
  double fp_sigma_los_db = 5.30;
  double fp_sigma_nlos_db = 6.59;
  double mp_sigma_los_db = 3.59;
  double mp_sigma_nlos_db = 4.25;
  // The module's compressing estimate: reported = ceiling - s * softplus((ceiling - p) / s), which is ~p
  // well under the ceiling and tends to the ceiling above it; ceiling dBm, softness s dB (fit).
  double fp_ceiling_dbm = -80.55;
  double fp_saturation_db = 2.53;
  double rx_ceiling_dbm = -79.16;
  double rx_saturation_db = 0.06;
  // Lowest values the module reports (clip), dBm: the lowest fp in eWINE.
  double fp_floor_dbm = -118.5;
  double rx_floor_dbm = -118.5;
  // A range is lost when the first path (after shadowing, before compression) is under this, dBm.
  double fp_detection_floor_dbm = -118.5;
  // Reported power resolution, dB (LinkTrack: 0.5 dB).
  double power_quantum_db = 0.5;
  // Distances under this are treated as this in the path-loss law (near field), metres (assumption).
  double min_distance_m = 0.1;

  // ---- Loss ----
  // Random packet loss probability per report, 0..1, on top of the floor (assumption: 0, none modelled).
  double packet_loss_probability = 0.0;

  // Checks every parameter against its range (sim/README.md, "Parameters"; e.g. sigma_los_m in [0, 10] m,
  // probabilities in [0, 1]) and anchor ids in [0, 255]. Returns false and sets *why ("<key>: expected ...").
  bool IsValid(std::string* why) const;
  // Sets one parameter from text, e.g. Set("nlos_bias_scale", "2.0"). Returns false and sets *why
  // for an unknown key or a value that is not a decimal number ("0x1", "nan" are not); IsValid checks the
  // range. "anchor_offset.<id>" sets one anchor's offset (id in 0..255).
  bool Set(const std::string& key, const std::string& value, std::string* why);
  // All keys Set accepts, for --help and error messages ("anchor_offset.<id>" as a pattern).
  static std::vector<std::string> Keys();
  // Every parameter's value by its Set key, in Keys() order, then each anchor_offset.<id> and
  // anchor_gain_db.<id> set: what a run used, for its records (a bag's metadata).
  std::vector<std::pair<std::string, double>> Values() const;
};

// What the channel produces for one anchor at one tick.
struct ChannelOutput {
  double range_m = 0.0;       // reported range, quantized to 1 mm
  double rx_rssi_dbm = 0.0;   // reported received power, clipped and quantized to 0.5 dB
  double fp_rssi_dbm = 0.0;   // reported first-path power, clipped and quantized to 0.5 dB
  core::Condition condition = core::Condition::kUnknown;  // kLos, kNlosSoft or kNlosHard
  // kNlosHard only: where the first path turned (the diffraction point or the bounce), world frame.
  Eigen::Vector3d p_W_turn = Eigen::Vector3d::Zero();
  bool diffracted = false;  // kNlosHard only: the first path is the diffracted one (else the reflection)
  bool gross = false;       // a gross-error burst shortened this range
};

// Stateful per anchor (AR(1) range error), deterministic for a given seed and call sequence.
// Not thread-safe; use one model per thread.
class ChannelModel {
 public:
  // `materials` is the scene's table (Crossing::material_index refers into it). Throws
  // core::InputError("channel options: <why>") when !options.IsValid(), as EpochSolver does.
  ChannelModel(ChannelOptions options, std::vector<Material> materials, uint64_t seed);

  // True when the first path along the direct ray is above the detection floor (mean power, no noise).
  // The world computes a reflection only when this is false.
  bool DirectPathDetectable(const DirectPath& direct) const;

  // The report for `anchor_id` at `t_s`, or nullopt when the packet is lost (first path under the floor,
  // out of range, or random loss). `reflection` is null when none was found or none is needed.
  // Calls for one anchor should come in increasing t_s (the AR(1) state uses the time step).
  // `diffraction` (around one vertical edge) is null when none was found or none is needed. The first
  // path is the direct one when detectable, else the shorter of the detectable diffracted and reflected
  // paths (mean first-path power above the detection floor).
  std::optional<ChannelOutput> Measure(double t_s, int anchor_id, const DirectPath& direct,
                                       const ReflectedPath* reflection,
                                       const DiffractedPath* diffraction = nullptr);

  // ITU-R P.526 single knife-edge loss J(v), dB (eq. 31), for a path `excess_m` longer than the straight
  // one: v = 2 sqrt(excess / lambda), eq. 26 written with the path difference (v >= 0 here: the edge
  // blocks the straight line). 6 dB at grazing.
  double KnifeEdgeLossDb(const DiffractedPath& path) const;

  // The largest path difference, metres, at which a path diffracted round an obstacle between points
  // `direct_length_m` apart can still be heard: its knife-edge loss leaves the mean first path one NLOS
  // shadowing SD under the detection floor. For the world's candidate search (a bound, not a decision).
  double MaxDiffractionExcessM(double direct_length_m) const;

  // Mean (noise-free, unclipped) first-path power along the direct path, dBm. For tests and tools.
  double MeanDirectFpDbm(const DirectPath& direct) const;

  const ChannelOptions& options() const { return options_; }

 private:
  struct AnchorState {
    int anchor_id = 0;
    double last_t_s = 0.0;
    double z = 0.0;         // AR(1) state, unit variance
    double offset_m = 0.0;  // constant per-anchor offset (user offset + drawn bias)
    double gain_db = 0.0;   // constant per-anchor power offset
    double slow_z = 0.0;    // slow AR(1) state, unit variance
    double gross_until_s = -1.0;    // end of the current gross-error burst
    double gross_fraction = 0.0;    // its fraction of the path
  };
  struct MaterialCache {
    double delay_m_per_m = 0.0;  // sqrt(eps_r) - 1
    double attenuation_db_per_m = 0.0;
    double reflection_loss_db = 0.0;
  };

  AnchorState& StateFor(int anchor_id, double t_s, bool* fresh);
  double Normal();
  double Uniform();  // [0, 1)
  const MaterialCache& MaterialAt(int index) const;
  double CrossingLossDb(const DirectPath& direct) const;

  ChannelOptions options_;
  std::vector<MaterialCache> materials_;
  std::mt19937_64 rng_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
  std::vector<AnchorState> anchors_;     // dense, in first-seen order
  std::vector<int> slot_of_small_id_;    // anchor id in [0, kSmallIds) -> index into anchors_, -1 if none
  double white_scale_ = 0.0;  // sqrt(1 - ar1_variance_fraction)
  double ar1_scale_ = 0.0;    // sqrt(ar1_variance_fraction)
  double cached_dt_s_ = -1.0;
  double cached_ar1_a_ = 0.0;
  double cached_ar1_innovation_ = 0.0;  // sqrt(1 - a^2)
  double cached_slow_a_ = 0.0;
  double cached_slow_innovation_ = 0.0;
  double cached_gross_p_ = 0.0;         // probability a burst starts within the step
};

}  // namespace uwb::sim
