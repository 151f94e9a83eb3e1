#pragma once
// Evaluation of a localization run against ground truth, kept apart from estimation: the estimator never
// sees truth, and this never changes an estimate, only fills in its error.
#include <Eigen/Core>
#include <vector>

#include "core/estimate.h"
#include "core/measurement.h"
#include "localization/epochs.h"
#include "localization/error_statistics.h"
#include "localization/localizer.h"

namespace uwb::localization {

// The true tag position of each epoch: the mean of its rows' truth tag positions (NaN when none of its
// rows has one). `truth` is row for row with the measurements the epochs index.
std::vector<Eigen::Vector3d> EpochTruePositions(const std::vector<Epoch>& epochs,
                                                const std::vector<core::GroundTruth>& truth);

// The run's estimates with error_m set: the distance of each "ok" fix to its epoch's true position,
// horizontal (x, y) in 2-D, full 3-D in 3-D; NaN where the epoch has no truth or the fix is not "ok".
std::vector<core::EpochEstimate> Evaluate(const LocalizeRun& run, const std::vector<core::GroundTruth>& truth);

// The true LOS labels as oracle weights (1 LOS, 0 NLOS), for RangeWeights::oracle. Throws
// core::InputError naming `source` and the data row when a row has no true label.
std::vector<double> OracleWeights(const std::string& source, const std::vector<core::GroundTruth>& truth);

}  // namespace uwb::localization
