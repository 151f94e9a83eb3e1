#pragma once
// Localizing a whole log: epochs, per-method weights and the initial-guess chain. Estimation only: the
// inputs are what a module reports (core::Measurement) plus a classifier's P(LOS); ground truth never
// enters. Errors against truth are evaluation's (localization/evaluation.h).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/estimate.h"
#include "core/measurement.h"
#include "localization/epoch_solver.h"
#include "localization/epochs.h"
#include "localization/method.h"

namespace uwb::localization {

struct LocalizeOptions {
  std::vector<Method> methods = {Method::kNwls, Method::kRobust};
  SolverOptions solver;         // solver.dims selects 2-D or 3-D
  double epoch_window_s = 0.0;  // see GroupEpochs: 0 = identical t_s, > 0 = time window in seconds
  // The log's tick schedule, when it is known (a simulated run's metadata records it). With one, every
  // tick is an epoch (GroupEpochsByTick), including ticks where no anchor was heard: those get status
  // too_few_anchors and n_anchors 0 from every method, so availability counts them. Without one (real
  // logs), the epochs are those the rows form (GroupEpochs). Needs epoch_window_s == 0.
  std::optional<TickSchedule> ticks;
  // Known start position (W, metres) seeding the first epoch of every method, as in the paper. Without one,
  // the first solvable epoch is seeded by LinearizedMultilateration. Afterwards each method's last "ok"
  // estimate seeds its next epoch; epochs with another status leave the seed unchanged. 2-D: z ignored.
  std::optional<Eigen::Vector3d> p_WT_start;
  // 2-D only, required there: the known tag height in W, metres (a tag on a ground robot sits at a
  // constant height known in advance; `generate` records it in the run's metadata). Ignored in 3-D.
  double tag_z_m = core::kNaN;

  // False with the reason for no or repeated methods, invalid solver options, a negative / non-finite
  // window, an invalid tick schedule or one given with a window > 0, a non-finite start, or (2-D) a
  // missing or non-finite tag height.
  bool IsValid(std::string* why) const;
};

// The weights the weighted methods use, one per measurement (same order and size), in [0, 1].
struct RangeWeights {
  std::vector<double> p_los;   // a classifier's P(LOS): wls-paper, wls; empty when there is no model
  // oracle only: 1 for a true LOS range, 0 for NLOS, from the ground truth the caller holds. The one
  // place truth reaches the localizer, explicitly and only as this method's weights.
  std::vector<double> oracle;
};

struct LocalizeRun {
  // Epoch-major: for each epoch, one row per method in options.methods order. error_m is NaN (see
  // Evaluate).
  std::vector<core::EpochEstimate> estimates;
  // The epochs solved, in order; estimates[e * methods + k] is epoch e. With a tick schedule, one per tick
  // (an epoch without rows is a tick where no anchor was heard).
  std::vector<Epoch> epochs;
  int dims = 2;
};

// Localizes every epoch with every method. `source` names the data in messages. Validates everything
// before solving: throws core::InputError for invalid options, a measurement without a finite t_s or
// anchor position, a NaN / infinite / negative range, a duplicate anchor id in an epoch, a row outside
// the tick schedule, wls-paper / wls without P(LOS), oracle without its weights, weights of the wrong
// size or outside [0, 1].
LocalizeRun Localize(const std::string& source, const std::vector<core::Measurement>& measurements,
                     const RangeWeights& weights, const LocalizeOptions& options);

}  // namespace uwb::localization
