#include "idcal/regression/gpr_regressor.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <exception>
#include <iterator>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <nlopt.hpp>

#include "idcal/core/error.h"
#include "idcal/core/random.h"
#include "idcal/regression/standardized_regressor.h"

namespace idcal {

namespace {

// Indexed by GprKernel.
const EnumNames<GprKernel>& KernelNames() {
  static const EnumNames<GprKernel> names = {{GprKernel::kRbf, "rbf"},
                                             {GprKernel::kMatern52, "matern52"}};
  return names;
}

const EnumNames<GprApproximation>& ApproximationNames() {
  static const EnumNames<GprApproximation> names = {{GprApproximation::kAuto, "auto"},
                                                    {GprApproximation::kExact, "exact"},
                                                    {GprApproximation::kSparse, "sparse"}};
  return names;
}

// Bounds of the hyper-parameters, relative to the references c_j (inputs) and v (targets).
constexpr double kLengthLower = 1e-2, kLengthUpper = 1e3;
constexpr double kSignalLower = 1e-5, kSignalUpper = 1e5;
constexpr double kNoiseLower = 1e-8, kNoiseUpper = 10;

constexpr double kSqrt5 = 2.23606797749978969641;
constexpr double kLog2Pi = 1.83787706640934548356;

// L-BFGS correction pairs (scipy's maxcor).
constexpr unsigned kLbfgsMemory = 10;

// Cholesky jitter ladder, relative to mean(diag Ky).
constexpr double kFirstJitter = 1e-10, kLastJitter = 1e-4;

// Sparse GP: the jitter always added to Kmm, relative to s2.
constexpr double kInducingJitter = 1e-8;

// Sparse GP: the restarts run on the first 1 / kScreenDivisor of the hyper-parameter subset (at
// least kMinScreenRows rows).
constexpr Eigen::Index kScreenDivisor = 4, kMinScreenRows = 50;

// Sparse GP: the Rng streams of the hyper-parameter subset and of the inducing inputs, apart from
// the restart points' Rng(seed).
constexpr uint64_t kSubsetStream = 0x9E3779B97F4A7C15ULL;
constexpr uint64_t kInducingStream = 0xC2B2AE3D27D4EB4FULL;

// R2(a, b) = sum_j ((A(a, j) - B(b, j)) / l_j)^2.
Eigen::MatrixXd ScaledSquaredDistances(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                       const Eigen::VectorXd& length_scales) {
  const Eigen::ArrayXXd As = A.array().rowwise() / length_scales.transpose().array();
  const Eigen::ArrayXXd Bs = B.array().rowwise() / length_scales.transpose().array();
  Eigen::MatrixXd r2 = Eigen::MatrixXd::Zero(A.rows(), B.rows());
  for (Eigen::Index j = 0; j < A.cols(); ++j) {
    for (Eigen::Index b = 0; b < B.rows(); ++b) {
      r2.col(b).array() += (As.col(j) - Bs(b, j)).square();
    }
  }
  return r2;
}

// k = s2 * g(r) elementwise from r^2.
Eigen::MatrixXd KernelFromSquaredDistances(GprKernel kernel, double s2, const Eigen::MatrixXd& r2) {
  if (kernel == GprKernel::kRbf) return (s2 * (-0.5 * r2.array()).exp()).matrix();
  const Eigen::ArrayXXd r = r2.array().sqrt();
  return (s2 * (1.0 + kSqrt5 * r + (5.0 / 3.0) * r2.array()) * (-kSqrt5 * r).exp()).matrix();
}

// G such that dk/d(log l_j) = G .* ((x_j - x'_j) / l_j)^2:
//   rbf:      G = k
//   matern52: G = s2 (5/3) (1 + sqrt(5) r) exp(-sqrt(5) r)
Eigen::MatrixXd LengthScaleFactor(GprKernel kernel, double s2, const Eigen::MatrixXd& r2,
                                  const Eigen::MatrixXd& k) {
  if (kernel == GprKernel::kRbf) return k;
  const Eigen::ArrayXXd r = r2.array().sqrt();
  return (s2 * (5.0 / 3.0) * (1.0 + kSqrt5 * r) * (-kSqrt5 * r).exp()).matrix();
}

// Factorises Ky, adding the jitter ladder of the header when needed; returns the jitter used.
double FactorWithJitter(const Eigen::MatrixXd& ky, Eigen::LLT<Eigen::MatrixXd>* llt) {
  auto good = [llt]() {
    return llt->info() == Eigen::Success && llt->matrixLLT().diagonal().allFinite() &&
           llt->matrixLLT().diagonal().minCoeff() > 0;
  };
  llt->compute(ky);
  if (good()) return 0.0;
  const double scale = ky.diagonal().mean();
  if (std::isfinite(scale) && scale > 0) {
    for (double jitter = kFirstJitter * scale; jitter <= kLastJitter * scale * 1.0001;
         jitter *= 10) {
      Eigen::MatrixXd shifted = ky;
      shifted.diagonal().array() += jitter;
      llt->compute(shifted);
      if (good()) return jitter;
    }
  }
  throw std::runtime_error(
      "gpr: K + noise is not positive definite even with a jitter of 1e-4 * mean(diag) "
      "(non-finite inputs or hyper-parameters?)");
}

// Everything the LML and the posterior need at one theta.
struct GpState {
  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::VectorXd alpha;  // Ky^-1 t
  double jitter = 0;
  double lml = 0;
};

// theta = (log l_1 .. log l_d, log s2, log sn2). Fills *gradient (d + 2) when non-null.
GpState Evaluate(GprKernel kernel, const Eigen::MatrixXd& X, const Eigen::VectorXd& t,
                 const Eigen::VectorXd& w, const double* theta, double* gradient) {
  const Eigen::Index m = X.rows(), d = X.cols();
  const Eigen::VectorXd length_scales = Eigen::Map<const Eigen::VectorXd>(theta, d).array().exp();
  const double s2 = std::exp(theta[d]), sn2 = std::exp(theta[d + 1]);
  const Eigen::MatrixXd r2 = ScaledSquaredDistances(X, X, length_scales);
  const Eigen::MatrixXd k = KernelFromSquaredDistances(kernel, s2, r2);
  const Eigen::VectorXd noise = sn2 * w.cwiseInverse();
  Eigen::MatrixXd ky = k;
  ky.diagonal() += noise;

  GpState state;
  state.jitter = FactorWithJitter(ky, &state.llt);
  state.alpha = state.llt.solve(t);
  const double log_det_half = state.llt.matrixLLT().diagonal().array().log().sum();
  state.lml = -0.5 * t.dot(state.alpha) - log_det_half - 0.5 * static_cast<double>(m) * kLog2Pi;
  if (gradient == nullptr) return state;

  // dLML/dtheta = tr(W dKy/dtheta) / 2 = sum(W .* dKy/dtheta) / 2 (W symmetric),
  // W = a a^T - Ky^-1.
  const Eigen::MatrixXd W =
      state.alpha * state.alpha.transpose() - state.llt.solve(Eigen::MatrixXd::Identity(m, m));
  const Eigen::MatrixXd wg = (W.array() * LengthScaleFactor(kernel, s2, r2, k).array()).matrix();
  const Eigen::VectorXd row_sums = wg.rowwise().sum();
  for (Eigen::Index j = 0; j < d; ++j) {
    // sum_ab WG_ab (u_a - u_b)^2 / 2 = u^2 . rowsum(WG) - u^T WG u, u = centred x_j / l_j.
    const Eigen::VectorXd u = (X.col(j).array() - X.col(j).mean()).matrix() / length_scales(j);
    gradient[j] = u.cwiseAbs2().dot(row_sums) - u.dot(wg * u);
  }
  gradient[d] = 0.5 * (W.array() * k.array()).sum();
  gradient[d + 1] = 0.5 * W.diagonal().dot(noise);
  return state;
}

// --- Hyper-parameter search through NLopt: minimise -LML. ---

struct LmlProblem {
  GprKernel kernel = GprKernel::kRbf;
  const Eigen::MatrixXd* X = nullptr;
  const Eigen::VectorXd* t = nullptr;
  const Eigen::VectorXd* w = nullptr;
  nlopt::opt* opt = nullptr;
  // Hyper-prior: log theta_i ~ N(centre_i, sd^2) when sd > 0 (MAP instead of ML).
  const Eigen::VectorXd* prior_centre = nullptr;
  double prior_sd = 0.0;
  double best_lml = -std::numeric_limits<double>::infinity();
  std::vector<double> best_theta;
  std::exception_ptr error;
};

// Never lets an exception reach NLopt: it is recorded, the run stopped, and Fit rethrows it.
double NegativeLml(unsigned n, const double* theta, double* grad, void* data) {
  LmlProblem* problem = static_cast<LmlProblem*>(data);
  try {
    double lml = Evaluate(problem->kernel, *problem->X, *problem->t, *problem->w, theta, grad).lml;
    if (problem->prior_sd > 0) {
      const double inv = 1.0 / (problem->prior_sd * problem->prior_sd);
      for (unsigned i = 0; i < n; ++i) {
        const double z = theta[i] - (*problem->prior_centre)(i);
        lml -= 0.5 * z * z * inv;
        if (grad != nullptr) grad[i] -= z * inv;
      }
    }
    if (grad != nullptr) {
      for (unsigned i = 0; i < n; ++i) grad[i] = -grad[i];
    }
    // Report a non-finite LML as very bad (with a finite gradient) so the line search backs off.
    if (!std::isfinite(lml)) {
      if (grad != nullptr) std::fill(grad, grad + n, 0.0);
      return std::numeric_limits<double>::max();
    }
    if (lml > problem->best_lml) {
      problem->best_lml = lml;
      problem->best_theta.assign(theta, theta + n);
    }
    return -lml;
  } catch (...) {
    problem->error = std::current_exception();
    problem->opt->force_stop();
    return std::numeric_limits<double>::max();
  }
}

// The log hyper-prior (up to a constant) at theta: 0 without one.
double LogHyperPrior(const GprOptions& options, const Eigen::VectorXd& theta,
                     const Eigen::VectorXd& centre) {
  if (!(options.hyper_prior_sd > 0)) return 0.0;
  return -0.5 * (theta - centre).squaredNorm() / (options.hyper_prior_sd * options.hyper_prior_sd);
}

// The start and the n_restarts restart points of the header.
std::vector<Eigen::VectorXd> StartPoints(const GprOptions& options, const Eigen::VectorXd& lower,
                                         const Eigen::VectorXd& upper,
                                         const Eigen::VectorXd& start) {
  std::vector<Eigen::VectorXd> starts = {start};
  Rng rng(options.seed);
  for (int r = 0; r < options.n_restarts; ++r) {
    Eigen::VectorXd theta(start.size());
    for (Eigen::Index i = 0; i < start.size(); ++i) theta(i) = rng.Uniform(lower(i), upper(i));
    starts.push_back(theta);
  }
  return starts;
}

// The hyper-parameters theta (d + 2) with the highest LML over one L-BFGS run from each of
// `starts` within [lower, upper]; *lml (when given) receives that LML.
Eigen::VectorXd SearchHyperParameters(const GprOptions& options, const Eigen::MatrixXd& X,
                                      const Eigen::VectorXd& t, const Eigen::VectorXd& w,
                                      const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                      const std::vector<Eigen::VectorXd>& starts,
                                      const Eigen::VectorXd& prior_centre,
                                      double* lml = nullptr) {
  const Eigen::Index n = lower.size();
  Eigen::VectorXd best = starts.front();
  const std::vector<double> lower_bounds(lower.data(), lower.data() + n);
  const std::vector<double> upper_bounds(upper.data(), upper.data() + n);
  double best_lml = -std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& theta0 : starts) {
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(n));
    LmlProblem problem;
    problem.kernel = options.kernel;
    problem.X = &X;
    problem.t = &t;
    problem.w = &w;
    problem.opt = &opt;
    problem.prior_centre = &prior_centre;
    problem.prior_sd = options.hyper_prior_sd;
    opt.set_lower_bounds(lower_bounds);
    opt.set_upper_bounds(upper_bounds);
    opt.set_min_objective(NegativeLml, &problem);
    opt.set_maxeval(options.max_iter);
    opt.set_ftol_rel(options.tol);
    opt.set_vector_storage(kLbfgsMemory);
    std::vector<double> x(theta0.data(), theta0.data() + n);
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const std::runtime_error&) {
      // nlopt::forced_stop (a recorded error), roundoff_limited or a failed line search: keep
      // the best point seen, unless an error was recorded.
    }
    if (problem.error) std::rethrow_exception(problem.error);
    if (!problem.best_theta.empty() && problem.best_lml > best_lml) {
      best_lml = problem.best_lml;
      best = Eigen::Map<const Eigen::VectorXd>(problem.best_theta.data(), n);
    }
  }
  if (!std::isfinite(best_lml)) {
    throw std::runtime_error("gpr: no optimiser start reached a finite log marginal likelihood");
  }
  if (lml != nullptr) *lml = best_lml;
  return best;
}

// `count` of the rows 0 .. m-1 drawn without replacement from rng, in the order drawn (so every
// leading part is a random subset too).
std::vector<int> RandomSubset(int m, int count, Rng* rng) {
  std::vector<int> rows = rng->Permutation(m);
  rows.resize(static_cast<size_t>(count));
  return rows;
}

// k-means++ seeding: up to `count` rows of Xs, the first uniformly, each next one with
// probability D(x)^2 / sum D^2, D = distance to the nearest row picked. Stops early when every
// remaining row is at distance 0.
std::vector<int> KMeansPlusPlusRows(const Eigen::MatrixXd& Xs, int count, Rng* rng) {
  const Eigen::Index m = Xs.rows();
  std::vector<int> picked = {static_cast<int>(rng->UniformInt(static_cast<uint64_t>(m)))};
  Eigen::VectorXd d2 = (Xs.rowwise() - Xs.row(picked[0])).rowwise().squaredNorm();
  while (static_cast<int>(picked.size()) < count) {
    const double total = d2.sum();
    if (!(total > 0)) break;
    const double u = rng->Uniform() * total;
    double cumulative = 0;
    Eigen::Index next = -1;
    for (Eigen::Index i = 0; i < m; ++i) {
      if (d2(i) <= 0) continue;
      next = i;  // the last row of positive distance, should round-off leave u unreached
      cumulative += d2(i);
      if (cumulative > u) break;
    }
    picked.push_back(static_cast<int>(next));
    d2 = d2.cwiseMin((Xs.rowwise() - Xs.row(next)).rowwise().squaredNorm());
    d2(next) = 0;
  }
  return picked;
}

}  // namespace

const char* GprKernelName(GprKernel kernel) { return EnumToName(KernelNames(), kernel).c_str(); }

const char* GprApproximationName(GprApproximation approximation) {
  return EnumToName(ApproximationNames(), approximation).c_str();
}

void GprOptions::DeclareFields(FieldVisitor* v) {
  VisitEnum(v, Field("kernel", "ARD covariance: rbf or matern52"), KernelNames(), &kernel);
  v->Visit(Field("normalize_y", "subtract the weighted mean of y and divide by its std"),
           &normalize_y);
  v->Visit(Field("optimize", "fit the hyper-parameters by maximising the log marginal likelihood"),
           &optimize);
  v->Visit(Field("n_restarts", "extra optimiser starts drawn in the log-bounds").Range(0, 1000),
           &n_restarts);
  v->Visit(Field("hyper_prior_sd", "log-normal hyper-prior: std of every log hyper-parameter "
                                   "around its initial value (0 = maximum likelihood)")
               .Min(0),
           &hyper_prior_sd);
  v->Visit(Field("length_scale", "initial length scale / input column std")
               .Range(kLengthLower, kLengthUpper),
           &length_scale);
  v->Visit(Field("signal_variance", "initial signal variance / target variance")
               .Range(kSignalLower, kSignalUpper),
           &signal_variance);
  v->Visit(Field("noise_variance", "initial noise variance / target variance")
               .Range(kNoiseLower, kNoiseUpper),
           &noise_variance);
  v->Visit(Field("include_noise", "predictive variance includes the noise variance"),
           &include_noise);
  v->Visit(Field("max_iter", "maximum LML evaluations per optimiser start").Range(1, 1000000),
           &max_iter);
  v->Visit(Field("tol", "relative LML change that ends an optimiser start").Range(0, 1), &tol);
  v->Visit(Field("seed", "seed of the restart points, the sparse subset and inducing inputs")
               .Range(0, INT_MAX),
           &seed);
  VisitEnum(v,
            Field("approximation",
                  "auto = exact GP up to exact_max_rows rows, else sparse (hyper-parameters on "
                  "hyper_rows rows, FITC with inducing_points inducing inputs); exact; sparse"),
            ApproximationNames(), &approximation);
  v->Visit(Field("exact_max_rows", "largest training set (rows of positive weight) that "
                                   "approximation auto fits with the exact GP")
               .Range(1, INT_MAX),
           &exact_max_rows);
  v->Visit(Field("hyper_rows", "sparse GP: rows of the random subset the hyper-parameters are "
                               "fitted on (restarts on its first quarter)")
               .Range(1, INT_MAX),
           &hyper_rows);
  v->Visit(Field("inducing_points", "sparse GP: inducing inputs, chosen by k-means++ seeding "
                                    "in the length-scaled inputs")
               .Range(1, INT_MAX),
           &inducing_points);
}

GprOptions GprOptions::FromParams(const ParamMap& params) {
  GprOptions o;
  ReadParams("learner 'gpr'", params, FieldsOf(&o));
  return o;
}

bool GprOptions::IsValid(std::string* error) const {
  const std::string message = ValidateObject(*this);
  if (error != nullptr) *error = message.empty() ? "" : "GprOptions::" + message;
  return message.empty();
}

GprRegressor::GprRegressor(const GprOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
}

std::unique_ptr<Regressor> GprRegressor::Clone() const {
  return std::make_unique<GprRegressor>(options_);
}

void GprRegressor::Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                       const Eigen::VectorXd& w) {
  std::vector<int> keep;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    if (w(i) > 0) keep.push_back(static_cast<int>(i));
  }
  const Eigen::MatrixXd Xk = X(keep, Eigen::all);
  const Eigen::VectorXd yk = y(keep), wk = w(keep);
  const Eigen::Index d = X.cols();

  Eigen::RowVectorXd mean, scale;
  if (options_.normalize_y) {
    ColumnMeanAndScale(Eigen::MatrixXd(yk), wk, &mean, &scale);
  } else {
    mean = Eigen::RowVectorXd::Zero(1);
    scale = Eigen::RowVectorXd::Ones(1);
  }
  const double y_mean = mean(0), y_scale = scale(0);
  const Eigen::VectorXd t = (yk.array() - y_mean) / y_scale;
  // References of the bounds: v = weighted mean of t^2, c_j = weighted std of input j.
  double v = (wk.array() * t.array().square()).sum() / wk.sum();
  if (!(v > 0)) v = 1;
  Eigen::RowVectorXd x_mean, c;
  ColumnMeanAndScale(Xk, wk, &x_mean, &c);

  const Eigen::Index n = d + 2;
  Eigen::VectorXd lower(n), upper(n), start(n);
  lower.head(d) = (kLengthLower * c.array()).log();
  upper.head(d) = (kLengthUpper * c.array()).log();
  start.head(d) = (options_.length_scale * c.array()).log();
  lower(d) = std::log(kSignalLower * v);
  upper(d) = std::log(kSignalUpper * v);
  start(d) = std::log(options_.signal_variance * v);
  lower(d + 1) = std::log(kNoiseLower * v);
  upper(d + 1) = std::log(kNoiseUpper * v);
  start(d + 1) = std::log(options_.noise_variance * v);
  start = start.cwiseMax(lower).cwiseMin(upper);  // round-off in log(exp(...))

  const Eigen::Index m = Xk.rows();
  sparse_ = options_.approximation == GprApproximation::kSparse ||
            (options_.approximation == GprApproximation::kAuto && m > options_.exact_max_rows);
  y_mean_ = y_mean;
  y_scale_ = y_scale;
  if (sparse_) {
    // The hyper-parameter subset: min(m, hyper_rows) rows in a random order.
    Rng rng(options_.seed ^ kSubsetStream);
    const std::vector<int> rows = RandomSubset(
        static_cast<int>(m), static_cast<int>(std::min<Eigen::Index>(m, options_.hyper_rows)),
        &rng);
    const Eigen::MatrixXd Xs = Xk(rows, Eigen::all);
    const Eigen::VectorXd ts = t(rows), ws = wk(rows);
    // The first start on the whole subset; each restart on its first quarter, refined on the
    // whole subset only when its end point already beats the best LML there.
    Eigen::VectorXd best = start;
    if (options_.optimize) {
      const std::vector<Eigen::VectorXd> starts = StartPoints(options_, lower, upper, start);
      double best_lml = 0;
      best = SearchHyperParameters(options_, Xs, ts, ws, lower, upper, {start}, start, &best_lml);
      const Eigen::Index screen = std::min<Eigen::Index>(
          Xs.rows(), std::max<Eigen::Index>(Xs.rows() / kScreenDivisor, kMinScreenRows));
      const Eigen::MatrixXd Xq = Xs.topRows(screen);
      const Eigen::VectorXd tq = ts.head(screen), wq = ws.head(screen);
      for (size_t r = 1; r < starts.size(); ++r) {
        const Eigen::VectorXd screened =
            SearchHyperParameters(options_, Xq, tq, wq, lower, upper, {starts[r]}, start);
        const double lml = Evaluate(options_.kernel, Xs, ts, ws, screened.data(), nullptr).lml +
                           LogHyperPrior(options_, screened, start);
        if (!(lml > best_lml)) continue;
        double refined_lml = 0;
        const Eigen::VectorXd refined =
            SearchHyperParameters(options_, Xs, ts, ws, lower, upper, {screened}, start, &refined_lml);
        if (refined_lml > best_lml) {
          best_lml = refined_lml;
          best = refined;
        }
      }
    }
    log_marginal_likelihood_ = Evaluate(options_.kernel, Xs, ts, ws, best.data(), nullptr).lml;
    FitSparse(Xk, t, wk, best);
    return;
  }

  const Eigen::VectorXd best =
      options_.optimize ? SearchHyperParameters(options_, Xk, t, wk, lower, upper,
                                                StartPoints(options_, lower, upper, start), start)
                        : start;
  GpState state = Evaluate(options_.kernel, Xk, t, wk, best.data(), nullptr);
  X_ = Xk;
  alpha_ = std::move(state.alpha);
  cholesky_ = state.llt.matrixL();
  cholesky_a_.resize(0, 0);
  length_scales_ = best.head(d).array().exp();
  signal_variance_ = std::exp(best(d));
  noise_variance_ = std::exp(best(d + 1));
  log_marginal_likelihood_ = state.lml;
  jitter_ = state.jitter;
}

void GprRegressor::FitSparse(const Eigen::MatrixXd& X, const Eigen::VectorXd& t,
                             const Eigen::VectorXd& w, const Eigen::VectorXd& theta) {
  const Eigen::Index m = X.rows(), d = X.cols();
  length_scales_ = theta.head(d).array().exp();
  signal_variance_ = std::exp(theta(d));
  noise_variance_ = std::exp(theta(d + 1));
  const double s2 = signal_variance_;

  // Inducing inputs: every row, or k-means++ rows in the metric of the kernel.
  const int count = static_cast<int>(std::min<Eigen::Index>(options_.inducing_points, m));
  if (count == m) {
    X_ = X;
  } else {
    const Eigen::MatrixXd scaled = X.array().rowwise() / length_scales_.transpose().array();
    Rng rng(options_.seed ^ kInducingStream);
    X_ = X(KMeansPlusPlusRows(scaled, count, &rng), Eigen::all);
  }

  Eigen::MatrixXd kmm = KernelFromSquaredDistances(
      options_.kernel, s2, ScaledSquaredDistances(X_, X_, length_scales_));
  kmm.diagonal().array() += kInducingJitter * s2;
  Eigen::LLT<Eigen::MatrixXd> llt_m;
  jitter_ = kInducingJitter * s2 + FactorWithJitter(kmm, &llt_m);
  cholesky_ = llt_m.matrixL();
  const auto Lm = cholesky_.triangularView<Eigen::Lower>();

  // V = Lm^-1 Kmn (M x m), Q_ii = ||V_:i||^2, Lambda_ii = s2 - Q_ii + sn2 / w_i.
  Eigen::MatrixXd V = KernelFromSquaredDistances(options_.kernel, s2,
                                                 ScaledSquaredDistances(X_, X, length_scales_));
  Lm.solveInPlace(V);
  const Eigen::ArrayXd lambda = (s2 - V.colwise().squaredNorm().transpose().array()).max(0.0) +
                                noise_variance_ * w.array().inverse();
  const Eigen::ArrayXd inv_sqrt_lambda = lambda.rsqrt();
  // Vs = V Lambda^-1/2; A = I + Vs Vs^T = La La^T.
  V.array().rowwise() *= inv_sqrt_lambda.transpose();
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(X_.rows(), X_.rows());
  a.selfadjointView<Eigen::Lower>().rankUpdate(V);
  Eigen::LLT<Eigen::MatrixXd> llt_a(a.selfadjointView<Eigen::Lower>());
  if (llt_a.info() != Eigen::Success) {
    throw std::runtime_error("gpr: the sparse GP's I + V Lambda^-1 V^T is not positive definite");
  }
  cholesky_a_ = llt_a.matrixL();
  // alpha = S^-1 Kmn Lambda^-1 t = Lm^-T A^-1 V Lambda^-1 t.
  const Eigen::VectorXd scaled_t = (t.array() * inv_sqrt_lambda).matrix();
  alpha_ = llt_a.solve(V * scaled_t);
  cholesky_.triangularView<Eigen::Lower>().transpose().solveInPlace(alpha_);
}

Eigen::VectorXd GprRegressor::PredictColumn(const Eigen::MatrixXd& X) const {
  const Eigen::MatrixXd k_star = KernelFromSquaredDistances(
      options_.kernel, signal_variance_, ScaledSquaredDistances(X, X_, length_scales_));
  return (y_mean_ + y_scale_ * (k_star * alpha_).array()).matrix();
}

Eigen::VectorXd GprRegressor::PredictColumnVariance(const Eigen::MatrixXd& X) const {
  const Eigen::MatrixXd k_star = KernelFromSquaredDistances(
      options_.kernel, signal_variance_, ScaledSquaredDistances(X, X_, length_scales_));
  // Exact: k*^T Ky^-1 k* = ||L^-1 k*||^2. Sparse: k*m Kmm^-1 km* - k*m S^-1 km*
  // = ||Lm^-1 km*||^2 - ||La^-1 Lm^-1 km*||^2.
  const Eigen::MatrixXd v = cholesky_.triangularView<Eigen::Lower>().solve(k_star.transpose());
  Eigen::ArrayXd explained = v.colwise().squaredNorm().transpose().array();
  if (sparse_) {
    const Eigen::MatrixXd va = cholesky_a_.triangularView<Eigen::Lower>().solve(v);
    explained -= va.colwise().squaredNorm().transpose().array();
  }
  Eigen::ArrayXd variance = (signal_variance_ - explained).max(0.0);
  if (options_.include_noise) variance += noise_variance_;
  return (y_scale_ * y_scale_ * variance).matrix();
}

std::unique_ptr<Regressor> NewGprRegressor(const GprOptions& options) {
  return std::make_unique<GprRegressor>(options);
}

double GprLogMarginalLikelihood(GprKernel kernel, const Eigen::MatrixXd& X,
                                const Eigen::VectorXd& t, const Eigen::VectorXd& w,
                                const Eigen::VectorXd& log_params, Eigen::VectorXd* gradient) {
  if (X.rows() == 0 || t.size() != X.rows() || w.size() != X.rows() ||
      log_params.size() != X.cols() + 2) {
    throw std::invalid_argument("GprLogMarginalLikelihood: inconsistent sizes");
  }
  if (!(w.array() > 0).all()) {
    throw std::invalid_argument("GprLogMarginalLikelihood: weights must be > 0");
  }
  if (gradient != nullptr) gradient->resize(log_params.size());
  return Evaluate(kernel, X, t, w, log_params.data(),
                  gradient == nullptr ? nullptr : gradient->data())
      .lml;
}

}  // namespace idcal
