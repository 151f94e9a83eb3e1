#pragma once
// Localizing a whole log: epochs, per-method weights, the initial-guess chain and errors vs ground truth.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/measurement.h"
#include "localization/epoch_solver.h"
#include "localization/method.h"

namespace uwb::localization {

struct LocalizeOptions {
  SolverOptions solver;         // solver.dims selects 2-D or 3-D
  double epoch_window_s = 0.0;  // see GroupEpochs: 0 = identical t_s, > 0 = time window in seconds
  // Known start position (W, metres) seeding the first epoch of every method, as in the paper. Without one,
  // the first solvable epoch is seeded by LinearizedMultilateration. Afterwards each method's last "ok"
  // estimate seeds its next epoch; epochs with another status leave the seed unchanged.
  bool has_start = false;
  Eigen::Vector3d p_WT_start = Eigen::Vector3d::Zero();  // 2-D: z ignored
  // 2-D only: the known tag height in W, metres. NaN = the median of the log's ground-truth tag z when the
  // log has tag positions (the height of a tag on a ground robot is a constant known in advance), else 0.
  double tag_z_m = core::kNaN;

  // False with the reason for invalid solver options, a negative / non-finite window or a non-finite start.
  bool IsValid(std::string* why) const;
};

// One row of the results: one epoch solved by one method.
struct EpochResult {
  double t_s = 0.0;  // epoch time (mean of its rows), seconds
  Method method = Method::kNwls;
  SolveStatus status = SolveStatus::kOk;
  Eigen::Vector3d p_WT = Eigen::Vector3d::Constant(core::kNaN);  // W, metres; NaN unless status == kOk
  int n_anchors = 0;
  // Distance to the epoch's ground truth (the mean of its rows' truth tag positions), metres: horizontal
  // (x, y) in 2-D, full 3-D in 3-D. NaN when the log has no ground truth or status != kOk.
  double error_m = core::kNaN;
  double condition_number = core::kNaN;  // see EpochSolution; NaN when read back from a results CSV
};

struct LocalizeRun {
  std::vector<EpochResult> results;  // epoch-major: for each epoch, one row per method in `methods` order
  int n_epochs = 0;
  double tag_z_m = core::kNaN;       // the tag height used (2-D)
};

// Localizes every epoch of `log` with every method. `p_los` is the classifier's P(LOS) per measurement
// (same size as log.measurements), or empty when there is no model. Validates everything before solving:
// throws core::InputError for invalid options, a log without t_s or anchor positions, a NaN / infinite /
// negative range, a duplicate anchor id in an epoch, wls-paper / wls without p_los, p_los of the wrong size
// or outside [0, 1], oracle on a log without true LOS labels.
LocalizeRun Localize(const core::MeasurementLog& log, const std::vector<Method>& methods,
                     const std::vector<double>& p_los, const LocalizeOptions& options);

}  // namespace uwb::localization
