#include "localization/evaluation.h"

#include "core/error.h"

namespace uwb::localization {

std::vector<Eigen::Vector3d> EpochTruePositions(const std::vector<Epoch>& epochs,
                                                const std::vector<core::GroundTruth>& truth) {
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(epochs.size());
  for (const Epoch& epoch : epochs) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    for (int r : epoch.rows) {
      UWB_CHECK(r >= 0 && static_cast<size_t>(r) < truth.size());
      if (truth[r].p_WT.allFinite()) {
        sum += truth[r].p_WT;
        ++count;
      }
    }
    positions.push_back(count > 0 ? Eigen::Vector3d(sum / count) : Eigen::Vector3d::Constant(core::kNaN));
  }
  return positions;
}

std::vector<core::EpochEstimate> Evaluate(const LocalizeRun& run, const std::vector<core::GroundTruth>& truth) {
  const std::vector<Eigen::Vector3d> p_true = EpochTruePositions(run.epochs, truth);
  std::vector<core::EpochEstimate> out = run.estimates;
  const size_t per_epoch = run.epochs.empty() ? 0 : out.size() / run.epochs.size();
  UWB_CHECK(per_epoch * run.epochs.size() == out.size());
  for (size_t i = 0; i < out.size(); ++i) {
    core::EpochEstimate& e = out[i];
    const Eigen::Vector3d& t = p_true[i / per_epoch];
    e.error_m = core::kNaN;
    if (e.status != SolveStatus::kOk || !t.allFinite()) continue;
    e.error_m = run.dims == 2 ? (e.p_WT.head<2>() - t.head<2>()).norm() : (e.p_WT - t).norm();
  }
  return out;
}

std::vector<double> OracleWeights(const std::string& source, const std::vector<core::GroundTruth>& truth) {
  std::vector<double> w(truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    if (truth[i].los != 0 && truth[i].los != 1) {
      core::ThrowInputError(source + ": data row " + std::to_string(i + 1),
                            "oracle: expected a true LOS label (column los or nlos), the log has none");
    }
    w[i] = truth[i].los == 1 ? 1.0 : 0.0;
  }
  return w;
}

}  // namespace uwb::localization
