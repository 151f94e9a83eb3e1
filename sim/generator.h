#pragma once
// The tick loop: move the robot and the people, cast every anchor path, run the channel model, and hand
// out labelled measurements one tick at a time (memory stays flat however long the run).
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/measurement.h"
#include "core/range_std.h"
#include "sim/channel_model.h"
#include "sim/robot.h"
#include "sim/scene.h"
#include "sim/trajectory.h"
#include "sim/world.h"

namespace uwb::sim {

// The longest run and the fastest tick rate a generator takes (every caller's limit: core/measurement.h).
inline constexpr double kMaxDurationS = core::kMaxRunDurationS;
inline constexpr double kMaxRateHz = core::kMaxTickRateHz;

struct GeneratorOptions {
  std::string layout;        // anchor layout; empty = the scene's default_layout
  std::string trajectory;    // empty = the scene's default_trajectory
  double duration_s = 0.0;   // 0 = one lap of a looping trajectory, or the whole path of a non-looping one
  double rate_hz = 50.0;     // tick rate; the paper's LinkTrack ranges at 50 Hz (Section IV-A1)
  uint64_t seed = 1;         // channel noise seed; the same seed gives the same output bytes
  double std_window_s = 0.5; // range_std_m window; the paper's 0.5 s (Section III-B)
  bool diffraction = true;   // blocked paths may diffract around vertical edges (false: reflections only)
  // An operator walks with the robot: a person (capsule radius 0.22 m, height 1.75 m, the scenes'
  // walkers; material "human") standing at escort_offset_R in the robot base frame, so the tag is shadowed
  // for anchors behind them at short and long range alike. Off by default.
  bool escort = false;
  Eigen::Vector2d escort_offset_R = Eigen::Vector2d(-0.5, 0.45);  // metres, base frame (x forward, y left)
  // Survey error: the anchor positions the module is told (each row's Measurement::p_WA, what a
  // localizer sees) are the true ones moved horizontally by exactly this distance, metres, each anchor in
  // its own direction drawn from `seed` (SurveyedAnchors). The rays still run to the true anchors. 0 = exact.
  double anchor_position_error_m = 0.0;
  // Threads that cast the rays, 1..kMaxThreads: with more than one, the ticks' paths are cast in batches
  // ahead of the channel model (each thread with a world of its own; the calling thread joins in when it
  // has run the channel on the batch before), and the channel model runs on them in tick order, so the
  // output is the same whatever the count. Not recorded: it changes nothing but the speed.
  int threads = 1;

  bool IsValid(std::string* why) const;
};

inline constexpr int kMaxThreads = 64;

// One labelled report, as written to the measurement CSV.
struct GeneratedRow {
  core::Measurement measurement;
  core::GroundTruth truth;  // truth.p_WReflection: where the nlos_hard first path turned (bounce or edge)
};

// Everything that happened in one tick.
struct Tick {
  double t_s = 0.0;
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();  // robot base pose
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();          // tag position
  std::vector<GeneratedRow> rows;                          // anchors heard, in layout order
  std::vector<int> lost_anchor_ids;                        // anchors not heard this tick
};

struct GeneratorSummary {
  long ticks = 0;
  long rows = 0;
  long lost = 0;  // anchor-ticks with no signal (nothing detectable, out of range, or random loss)
  std::map<core::Condition, long> rows_by_condition;
  std::map<int, long> rows_by_anchor;
  std::map<int, long> lost_by_anchor;
  // Ticks (moments, not anchor-ticks) at which >= 3 anchors were heard (a range written), and at which >= 3
  // of the anchors heard were LOS (core::Condition::kLos): the share of time a 2-D fix (known tag height) is
  // possible at all, and possible from LOS ranges alone.
  long ticks_3_heard = 0;
  long ticks_3_los = 0;
};

class Generator {
 public:
  // Throws core::InputError for an unknown layout or trajectory, invalid options, or invalid channel
  // options (naming the offending key). `scene` and `robot` must outlive the generator.
  Generator(const Scene& scene, const RobotModel& robot, const ChannelOptions& channel,
            const GeneratorOptions& options);
  ~Generator();

  // Number of ticks the run will produce.
  long num_ticks() const { return num_ticks_; }
  // Time of tick k (0 <= k < num_ticks()), seconds: k / rate_hz, so tick 0 is at t = 0. Every tick is
  // produced, whether or not any anchor is heard at it.
  double tick_time_s(long k) const { return static_cast<double>(k) / options_.rate_hz; }
  double duration_s() const { return duration_s_; }
  const AnchorLayout& layout() const { return *layout_; }
  // The anchors as surveyed (what rows report in p_WA): the layout's, moved by anchor_position_error_m.
  const std::vector<core::Anchor>& surveyed_anchors() const { return surveyed_anchors_; }
  const Trajectory& trajectory() const { return *trajectory_; }
  // The world of the calling thread; with threads = 1 it stands as at the last tick produced.
  const World& world() const { return *worlds_.front(); }

  // Produces the next tick into *tick (reusing its storage). Returns false when the run is over.
  bool Next(Tick* tick);

  const GeneratorSummary& summary() const { return summary_; }

 private:
  // The world's side of one tick: where the robot is and every anchor's paths (no randomness, so any
  // thread may cast it).
  struct AnchorPaths {
    DirectPath direct;
    bool reflected = false, diffracted = false;
    ReflectedPath reflection;
    DiffractedPath diffraction;
  };
  struct TickPaths {
    PlanarPose pose;
    Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
    Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();
    std::vector<AnchorPaths> anchors;  // layout order
  };
  void CastTick(World* world, long k, TickPaths* paths) const;
  // The paths of tick k: cast now with one thread, else from the batch that holds k (cast when needed).
  const TickPaths& PathsOf(long k);

  const RobotModel& robot_;
  GeneratorOptions options_;
  const AnchorLayout* layout_ = nullptr;
  const Trajectory* trajectory_ = nullptr;
  std::vector<Material> materials_;  // scene materials + robot_body
  std::vector<std::unique_ptr<World>> worlds_;  // one per thread; the first is the calling thread's
  TickPaths paths_;                              // threads = 1: the tick being produced
  std::unique_ptr<ChannelModel> channel_;
  std::unique_ptr<TrajectoryFollower> follower_;
  core::RangeStdTracker std_tracker_;
  double duration_s_ = 0.0;
  long num_ticks_ = 0;
  long next_tick_ = 0;
  long escort_ = -1;  // companion index in the world, -1 without an escort
  GeneratorSummary summary_;
  std::vector<core::Anchor> surveyed_anchors_;  // layout order
  // threads > 1: the threads that cast batches of ticks ahead of the channel (generator.cc). Last, so it
  // stops its threads before anything they use is destroyed.
  struct Caster;
  std::unique_ptr<Caster> caster_;
};

// The anchors as a survey with error `error_m` (metres, >= 0) reports them: each moved in the horizontal
// plane by exactly error_m, in a direction drawn uniformly per anchor (layout order) from `seed`; z kept.
// The directions depend only on the seed and the anchor's place in the list, so a larger error moves every
// anchor further along the same line (a sweep over error_m stays one family of layouts).
std::vector<core::Anchor> SurveyedAnchors(const std::vector<core::Anchor>& anchors, double error_m, uint64_t seed);

}  // namespace uwb::sim
