#include "localization/epoch_solver.h"

#include <ceres/ceres.h>
#include <ceres/tiny_solver.h>
#include <glog/logging.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <utility>

#include "core/error.h"

namespace uwb::localization {
namespace {

// The one residual kernel behind both solvers: r = s (t - |p - X|) for the anchor at p_WA = X, with the
// analytic gradient dr/dp = -s (p - X) / |p - X| written to grad[0..2] when grad is not null. Analytic
// rather than AutoDiff: one square root per residual and no Jet arithmetic, which matters at ~10 us per
// epoch (bench/localization). `z` is the solved z (3-D) or the known tag height (2-D).
inline double RangeResidual(const Eigen::Vector3d& p_WA, double x, double y, double z, double target_m, double scale,
                            double* grad) {
  const double dx = x - p_WA.x();
  const double dy = y - p_WA.y();
  const double dz = z - p_WA.z();
  const double rho = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (grad != nullptr) {
    // At the anchor itself the range is not differentiable; a zero row lets the other anchors move x.
    const double g = rho > 1e-12 ? -scale / rho : 0.0;
    grad[0] = g * dx;
    grad[1] = g * dy;
    grad[2] = g * dz;
  }
  return scale * (target_m - rho);
}

// RangeResidual for anchors [begin, begin + count) of an epoch as a Ceres cost function (row-major
// Jacobian, count x dims), for ceres::Solve.
class RangeResiduals final : public ceres::CostFunction {
 public:
  RangeResiduals(int dims, const Eigen::Vector3d* p_WA, const double* target_m, const double* scale,
                 const double* tag_z_m, int begin, int count)
      : dims_(dims), p_WA_(p_WA), target_m_(target_m), scale_(scale), tag_z_m_(tag_z_m), begin_(begin) {
    set_num_residuals(count);
    mutable_parameter_block_sizes()->push_back(dims);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    const double z = dims_ == 3 ? x[2] : *tag_z_m_;
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    const int count = num_residuals();
    for (int k = 0; k < count; ++k) {
      const int i = begin_ + k;
      double grad[3];
      residuals[k] = RangeResidual(p_WA_[i], x[0], x[1], z, target_m_[i], scale_[i], want_jacobian ? grad : nullptr);
      if (want_jacobian) {
        double* row = jacobians[0] + k * dims_;
        for (int j = 0; j < dims_; ++j) row[j] = grad[j];
      }
    }
    return true;
  }

 private:
  int dims_;
  const Eigen::Vector3d* p_WA_;
  const double* target_m_;
  const double* scale_;
  const double* tag_z_m_;
  int begin_;
};

// RangeResidual for ceres::TinySolver, Ceres' dense Levenberg-Marquardt for small problems: no Problem,
// no preprocessing and no allocation once sized, which is what makes a 9-anchor epoch cost ~1 us. The
// Jacobian is column-major (n x kDims).
template <int kDims>
struct TinyRanges {
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = kDims };
  const Eigen::Vector3d* p_WA = nullptr;
  const double* target_m = nullptr;
  const double* scale = nullptr;
  double tag_z_m = 0.0;
  int n = 0;

  int NumResiduals() const { return n; }
  bool operator()(const double* x, double* residuals, double* jacobian) const {
    const double z = kDims == 3 ? x[kDims - 1] : tag_z_m;
    for (int i = 0; i < n; ++i) {
      double grad[3];
      residuals[i] = RangeResidual(p_WA[i], x[0], x[1], z, target_m[i], scale[i], jacobian != nullptr ? grad : nullptr);
      if (jacobian != nullptr) {
        for (int j = 0; j < kDims; ++j) jacobian[j * n + i] = grad[j];
      }
    }
    return true;
  }
};

// The robust method's loss at options.robust_scale_m (Ceres' Huber or Cauchy rho).
std::unique_ptr<ceres::LossFunction> MakeLoss(const SolverOptions& options) {
  if (options.robust_loss == RobustLoss::kHuber) return std::make_unique<ceres::HuberLoss>(options.robust_scale_m);
  return std::make_unique<ceres::CauchyLoss>(options.robust_scale_m);
}

bool UsesWeights(Method method) { return method == Method::kWlsPaper || method == Method::kWls || method == Method::kOracle; }

void CheckProblem(Method method, const EpochProblem& problem) {
  UWB_CHECK_MSG(problem.p_WA.size() == problem.range_m.size(), "one range per anchor");
  if (UsesWeights(method)) {
    UWB_CHECK_MSG(problem.beta.size() == problem.range_m.size(), "one weight per range for weighted methods");
  }
}

// sqrt(lambda_min / lambda_max) of the symmetric positive semi-definite top-left dims x dims block of m:
// the ratio of the smallest to the largest singular value of any A with A^T A = m. Fixed-size, no allocation.
double SingularValueRatio(const Eigen::Matrix3d& m, int dims) {
  double lo = 0.0;
  double hi = 0.0;
  if (dims == 2) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(m.topLeftCorner<2, 2>(), Eigen::EigenvaluesOnly);
    lo = es.eigenvalues()(0);
    hi = es.eigenvalues()(1);
  } else {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m, Eigen::EigenvaluesOnly);
    lo = es.eigenvalues()(0);
    hi = es.eigenvalues()(2);
  }
  if (!(hi > 0.0)) return 0.0;
  return std::sqrt(std::max(lo, 0.0) / hi);
}

// sigma_min / sigma_max of the centred anchor coordinates in the solved dimensions: 0 when the anchors are
// collinear (2-D) or coplanar (3-D), or coincident.
double AnchorSpreadRatio(const std::vector<Eigen::Vector3d>& p_WA, int dims) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& a : p_WA) mean += a;
  mean /= static_cast<double>(p_WA.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& a : p_WA) scatter += (a - mean) * (a - mean).transpose();
  return SingularValueRatio(scatter, dims);
}

// oracle's labels are 0 / 1; anything above one half counts as LOS.
bool IsLos(double beta) { return beta > 0.5; }

// True when the epoch's LOS ranges alone give oracle a fix: at least dims + 1 of them, from anchors that
// are not collinear (2-D) / coplanar (3-D) by the solver's own spread test. Then oracle weighs the NLOS
// ranges 0, as a perfect classifier would; the weight floor exists only to keep the fix when they are needed.
bool LosRangesFix(const EpochProblem& problem, const SolverOptions& options) {
  std::vector<Eigen::Vector3d> los;
  for (size_t i = 0; i < problem.beta.size(); ++i) {
    if (IsLos(problem.beta[i])) los.push_back(problem.p_WA[i]);
  }
  return static_cast<int>(los.size()) >= options.dims + 1 &&
         AnchorSpreadRatio(los, options.dims) >= options.min_anchor_spread_ratio;
}

// Per-anchor residual target t_i and scale s_i for a method (see Objective in the header).
void ResidualForm(Method method, const EpochProblem& problem, const SolverOptions& options,
                  std::vector<double>* target_m, std::vector<double>* scale) {
  const size_t n = problem.range_m.size();
  target_m->resize(n);
  scale->resize(n);
  const bool drop_nlos = method == Method::kOracle && LosRangesFix(problem, options);
  for (size_t i = 0; i < n; ++i) {
    const double d = problem.range_m[i];
    switch (method) {
      case Method::kNwls:
      case Method::kRobust:
        (*target_m)[i] = d;
        (*scale)[i] = 1.0;
        break;
      case Method::kWlsPaper:
        // The paper's equation scales the range itself: beta_i * d_i - |x - X_i|.
        (*target_m)[i] = problem.beta[i] * d;
        (*scale)[i] = 1.0;
        break;
      case Method::kWls:
      case Method::kOracle:
        (*target_m)[i] = d;
        (*scale)[i] = drop_nlos && !IsLos(problem.beta[i]) ? 0.0
                                                           : std::sqrt(std::max(problem.beta[i], options.weight_floor));
        break;
    }
  }
}

// sum of squared (or, with a loss, 2 rho of squared) residuals s_i (t_i - |x - X_i|).
double SumOfSquares(const std::vector<Eigen::Vector3d>& p_WA, const std::vector<double>& target_m,
                    const std::vector<double>& scale, const ceres::LossFunction* loss, const Eigen::Vector3d& x) {
  double sum = 0.0;
  for (size_t i = 0; i < target_m.size(); ++i) {
    const double r = scale[i] * (target_m[i] - (x - p_WA[i]).norm());
    if (loss != nullptr) {
      double rho[3];
      loss->Evaluate(r * r, rho);
      sum += 2.0 * rho[0];
    } else {
      sum += r * r;
    }
  }
  return sum;
}

}  // namespace

bool SolverOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (dims != 2 && dims != 3) return fail("dims: expected 2 or 3, got " + std::to_string(dims));
  if (!(weight_floor > 0.0 && weight_floor <= 1.0)) return fail("weight_floor: expected a value in (0, 1]");
  if (!(robust_scale_m > 0.0 && std::isfinite(robust_scale_m))) return fail("robust_scale_m: expected > 0");
  if (max_iterations < 1) return fail("max_iterations: expected >= 1");
  if (!(function_tolerance > 0.0) || !(gradient_tolerance > 0.0) || !(parameter_tolerance > 0.0)) {
    return fail("tolerances: expected > 0");
  }
  if (!(max_condition_number > 1.0)) return fail("max_condition_number: expected > 1");
  if (!(min_anchor_spread_ratio >= 0.0 && min_anchor_spread_ratio < 1.0)) {
    return fail("min_anchor_spread_ratio: expected a value in [0, 1)");
  }
  return true;
}

struct EpochSolver::Impl {
  SolverOptions options;
  ceres::Solver::Options ceres_options;
  std::unique_ptr<ceres::LossFunction> loss;
  // Scratch reused between epochs; the cost functions point into these.
  std::vector<Eigen::Vector3d> p_WA;
  std::vector<double> target_m;
  std::vector<double> scale;
  double tag_z_m = 0.0;
  std::vector<std::unique_ptr<RangeResiduals>> costs;
  ceres::TinySolver<TinyRanges<2>> tiny2;
  ceres::TinySolver<TinyRanges<3>> tiny3;
};

namespace {

template <typename Tiny>
void ConfigureTiny(const SolverOptions& options, Tiny* tiny) {
  tiny->options.max_num_iterations = options.max_iterations + 1;  // its loop counts the first evaluation
  tiny->options.gradient_tolerance = options.gradient_tolerance;
  tiny->options.parameter_tolerance = options.parameter_tolerance;
  // TinySolver's cost-change test is absolute (m^2); convergence is left to the gradient and step tests.
  tiny->options.function_tolerance = 0.0;
  tiny->options.cost_threshold = 0.0;
}

// Runs the small-problem solver from x (in/out). Returns false when it hit the iteration limit.
template <int kDims>
bool SolveTiny(ceres::TinySolver<TinyRanges<kDims>>* tiny, const TinyRanges<kDims>& f, double* x, int* iterations) {
  Eigen::Matrix<double, kDims, 1> p;
  for (int j = 0; j < kDims; ++j) p[j] = x[j];
  const auto& summary = tiny->Solve(f, &p);
  for (int j = 0; j < kDims; ++j) x[j] = p[j];
  *iterations = summary.iterations;
  return summary.status != ceres::TinySolver<TinyRanges<kDims>>::HIT_MAX_ITERATIONS;
}

// Ceres reports through glog, which writes to stderr while nobody called InitGoogleLogging: a start far
// from the anchors (1e308 m) made it warn on every residual evaluation, 12,949 lines under `--quiet`. What
// it finds is in the Summary the solver reads, so only FATAL (a failed internal check) is left on.
void SilenceCeresLogOnce() {
  static std::once_flag once;
  std::call_once(once, [] { FLAGS_minloglevel = google::GLOG_FATAL; });
}

}  // namespace

EpochSolver::EpochSolver(const SolverOptions& options) : impl_(std::make_unique<Impl>()) {
  SilenceCeresLogOnce();
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("solver options", why);
  impl_->options = options;
  ceres::Solver::Options& o = impl_->ceres_options;
  // Levenberg-Marquardt is Ceres' trust-region strategy; the paper used SciPy's trust-region reflective.
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = options.max_iterations;
  o.function_tolerance = options.function_tolerance;
  o.gradient_tolerance = options.gradient_tolerance;
  o.parameter_tolerance = options.parameter_tolerance;
  o.num_threads = 1;
  o.minimizer_progress_to_stdout = false;
  o.logging_type = ceres::SILENT;
  ConfigureTiny(options, &impl_->tiny2);
  ConfigureTiny(options, &impl_->tiny3);
  impl_->loss = MakeLoss(options);
}

EpochSolver::~EpochSolver() = default;

const SolverOptions& EpochSolver::options() const { return impl_->options; }

EpochSolution EpochSolver::Solve(Method method, const EpochProblem& problem, const Eigen::Vector3d& p_WT_initial) {
  CheckProblem(method, problem);
  Impl& im = *impl_;
  const int dims = im.options.dims;
  const int n = static_cast<int>(problem.range_m.size());
  EpochSolution solution;
  solution.n_anchors = n;
  if (n < dims + 1) {
    solution.status = SolveStatus::kTooFewAnchors;
    return solution;
  }
  if (AnchorSpreadRatio(problem.p_WA, dims) < im.options.min_anchor_spread_ratio) {
    solution.status = SolveStatus::kDegenerate;
    return solution;
  }

  im.p_WA = problem.p_WA;
  im.tag_z_m = problem.tag_z_m;
  ResidualForm(method, problem, im.options, &im.target_m, &im.scale);

  double x[3] = {p_WT_initial.x(), p_WT_initial.y(), dims == 3 ? p_WT_initial.z() : problem.tag_z_m};
  UWB_CHECK_MSG(std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]), "initial guess must be finite");
  bool converged = false;
  if (method != Method::kRobust && im.options.small_problem_solver) {
    if (dims == 2) {
      const TinyRanges<2> f{im.p_WA.data(), im.target_m.data(), im.scale.data(), im.tag_z_m, n};
      converged = SolveTiny(&im.tiny2, f, x, &solution.iterations);
    } else {
      const TinyRanges<3> f{im.p_WA.data(), im.target_m.data(), im.scale.data(), im.tag_z_m, n};
      converged = SolveTiny(&im.tiny3, f, x, &solution.iterations);
    }
  } else {
    // A robust loss acts per residual, so it needs one residual block per anchor; the other methods use
    // one block holding every residual, which is cheaper for Ceres to evaluate.
    im.costs.clear();
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem ceres_problem(problem_options);
    if (method == Method::kRobust) {
      for (int i = 0; i < n; ++i) {
        im.costs.push_back(std::make_unique<RangeResiduals>(dims, im.p_WA.data(), im.target_m.data(),
                                                            im.scale.data(), &im.tag_z_m, i, 1));
        ceres_problem.AddResidualBlock(im.costs.back().get(), im.loss.get(), x);
      }
    } else {
      im.costs.push_back(std::make_unique<RangeResiduals>(dims, im.p_WA.data(), im.target_m.data(),
                                                          im.scale.data(), &im.tag_z_m, 0, n));
      ceres_problem.AddResidualBlock(im.costs.back().get(), nullptr, x);
    }
    ceres::Solver::Summary summary;
    ceres::Solve(im.ceres_options, &ceres_problem, &summary);
    solution.iterations = static_cast<int>(summary.iterations.size()) - 1;
    converged = summary.termination_type == ceres::CONVERGENCE;
  }
  const Eigen::Vector3d p_WT(x[0], x[1], dims == 3 ? x[2] : problem.tag_z_m);
  if (!converged || !p_WT.allFinite()) {
    solution.status = SolveStatus::kNotConverged;
    return solution;
  }

  // Conditioning of the fix: singular values of the weighted range Jacobian at the solution, from the
  // eigenvalues of J^T J (fixed size; cond(J) <= 1e4 keeps J^T J well inside double precision).
  Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d diff = p_WT - problem.p_WA[i];
    const double rho = diff.norm();
    if (dims == 2) diff.z() = 0.0;
    if (rho > 1e-12) {
      const Eigen::Vector3d row = (im.scale[i] / rho) * diff;
      jtj += row * row.transpose();
    }
  }
  const double ratio = SingularValueRatio(jtj, dims);
  solution.condition_number = ratio > 0.0 ? 1.0 / ratio : std::numeric_limits<double>::infinity();
  solution.objective = SumOfSquares(im.p_WA, im.target_m, im.scale, method == Method::kRobust ? im.loss.get() : nullptr, p_WT);
  if (!(solution.condition_number <= im.options.max_condition_number)) {
    solution.status = SolveStatus::kDegenerate;
    return solution;
  }
  solution.status = SolveStatus::kOk;
  solution.p_WT = p_WT;
  return solution;
}

double Objective(Method method, const EpochProblem& problem, const Eigen::Vector3d& p_WT, const SolverOptions& options) {
  CheckProblem(method, problem);
  std::vector<double> target_m;
  std::vector<double> scale;
  ResidualForm(method, problem, options, &target_m, &scale);
  const std::unique_ptr<ceres::LossFunction> loss = method == Method::kRobust ? MakeLoss(options) : nullptr;
  Eigen::Vector3d x = p_WT;
  if (options.dims == 2) x.z() = problem.tag_z_m;
  return SumOfSquares(problem.p_WA, target_m, scale, loss.get(), x);
}

bool LinearizedMultilateration(const EpochProblem& problem, int dims, Eigen::Vector3d* p_WT) {
  UWB_CHECK(dims == 2 || dims == 3);
  UWB_CHECK(problem.p_WA.size() == problem.range_m.size());
  const int n = static_cast<int>(problem.range_m.size());
  if (n < dims + 1) return false;
  // |x - X_i|^2 = D_i^2 with D_i^2 = d_i^2 - (z - Z_i)^2 in 2-D (known z); subtracting the mean equation
  // cancels |x|^2: 2 (X_i - Xbar) . x = (|X_i|^2 - mean|X|^2) - (D_i^2 - mean D^2).
  Eigen::MatrixXd anchors(n, dims);
  Eigen::VectorXd d2(n);
  for (int i = 0; i < n; ++i) {
    anchors.row(i) = problem.p_WA[i].head(dims).transpose();
    const double dz = dims == 2 ? problem.tag_z_m - problem.p_WA[i].z() : 0.0;
    d2(i) = problem.range_m[i] * problem.range_m[i] - dz * dz;
  }
  const Eigen::RowVectorXd mean = anchors.colwise().mean();
  const Eigen::VectorXd norms = anchors.rowwise().squaredNorm();
  const Eigen::MatrixXd a = 2.0 * (anchors.rowwise() - mean);
  const Eigen::VectorXd b = (norms.array() - norms.mean()).matrix() - (d2.array() - d2.mean()).matrix();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  if (!(sv(0) > 0.0) || sv(dims - 1) < 1e-9 * sv(0)) return false;
  const Eigen::VectorXd x = svd.solve(b);
  if (!x.allFinite()) return false;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  p.head(dims) = x;
  if (dims == 2) p.z() = problem.tag_z_m;
  *p_WT = p;
  return true;
}

}  // namespace uwb::localization
