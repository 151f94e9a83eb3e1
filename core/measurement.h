#pragma once
// What a UWB module reports for one anchor at one instant, and the ground truth kept apart from it.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace uwb::core {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Anchor ids are one byte, 0..255 (a LinkTrack node id is a u8): every reader and layout checks this range.
inline constexpr int kMaxAnchorId = 255;
// The longest simulated run (s) and the fastest tick rate (Hz) anything takes (flags, recipes, experiment
// configs, the Python module): a day of ticks at 50 Hz is 4.3M ticks, far beyond any recording, and a rate
// above 10 kHz is no UWB module's.
inline constexpr double kMaxRunDurationS = 86400.0;
inline constexpr double kMaxTickRateHz = 10000.0;

// A fixed anchor: its id and position p_WA in the world frame W (REP-103: x forward, y left, z up), metres.
struct Anchor {
  int id = -1;
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();
};

// One ranging report from a module such as a LinkTrack tag or a DW1000, for one anchor at one time.
// These are the only fields model/ and localization/ may use at run time.
struct Measurement {
  double t_s = kNaN;              // receive time, seconds
  int anchor_id = -1;             // -1 when the log does not say
  double range_m = kNaN;          // reported range, metres (two-way ranging), 1 mm resolution on LinkTrack
  double rx_rssi_dbm = kNaN;      // received (total) power, dBm
  double fp_rssi_dbm = kNaN;      // first-path power, dBm
  double range_std_m = kNaN;      // STD of this anchor's ranges over the last window (causal); NaN if absent
  Eigen::Vector3d p_WA = Eigen::Vector3d::Constant(kNaN);  // anchor position known to the user; NaN if absent

  // RSSD = RxRssi - FpRssi, dB (paper, Section III-B).
  double rssd_db() const { return rx_rssi_dbm - fp_rssi_dbm; }
};

// How the signal reached the tag (simulator ground truth).
enum class Condition {
  kUnknown = 0,
  kLos,       // nothing crossed on the direct path
  kNlosSoft,  // direct path crosses material but is still detectable; range lengthened by material delay
  kNlosHard,  // direct path too attenuated; first detectable path is a single-bounce reflection
};

// "los", "nlos_soft", "nlos_hard", "" for unknown.
const char* ConditionName(Condition condition);
// Inverse of ConditionName; returns false for an unknown name.
bool ParseCondition(const std::string& name, Condition* condition);

// Ground truth for one measurement: only for training labels and evaluation, never for estimation.
// Any field may be unknown (los = -1, NaN values) when the log does not carry it.
struct GroundTruth {
  int los = -1;                       // 1 LOS, 0 NLOS (both NLOS classes: the paper's labelling), -1 unknown
  Condition condition = Condition::kUnknown;
  double true_range_m = kNaN;         // geometric tag-anchor distance, metres
  Eigen::Vector3d p_WT = Eigen::Vector3d::Constant(kNaN);  // tag position in W, metres
  double tag_yaw_rad = kNaN;          // tag (robot) heading about z, radians
  // nlos_hard only: the point where the single-bounce first path reflects, W, metres; NaN otherwise.
  Eigen::Vector3d p_WReflection = Eigen::Vector3d::Constant(kNaN);
};

// Which optional columns a log carried; lets consumers refuse early when a feature cannot be provided.
struct MeasurementColumns {
  bool t_s = false;
  bool anchor_id = false;
  bool range_m = false;
  bool rx_rssi_dbm = false;
  bool fp_rssi_dbm = false;
  bool range_std_m = false;
  bool anchor_position = false;
  bool los = false;
  bool condition = false;
  bool true_range_m = false;
  bool tag_position = false;
  bool tag_yaw = false;
  bool reflection = false;  // refl_x/y/z
  bool p_los = false;       // a classifier's P(LOS), as `uwbsim classify` adds it
};

// A whole log: measurements[i] and truth[i] describe the same report. `truth` has the same size as
// `measurements` (its fields unknown when the source has no ground truth).
struct MeasurementLog {
  std::string source;  // file the rows came from, for messages and model provenance
  MeasurementColumns columns;
  std::vector<Measurement> measurements;
  std::vector<GroundTruth> truth;
  // A classifier's P(LOS) per measurement, in [0, 1], when the log carries a p_los column (classify's
  // output); empty otherwise. Not ground truth: it is what an earlier `classify` estimated.
  std::vector<double> p_los;
};

}  // namespace uwb::core
