// Gaussian-process regression with an ARD kernel, a white-noise term and hyper-parameters fitted
// by maximising the log marginal likelihood.
//
// Model (m training rows x_i, targets t_i, weights w_i > 0):
//   t = (y - mu) / s_y                       mu, s_y = weighted mean and std of y when
//                                            normalize_y, else mu = 0, s_y = 1
//   t_i = f(x_i) + e_i,  f ~ GP(0, k),  e_i ~ N(0, sn2 / w_i)
//   k(x, x') = s2 * g(r),  r^2 = sum_j ((x_j - x'_j) / l_j)^2
//     rbf:      g(r) = exp(-r^2 / 2)
//     matern52: g(r) = (1 + sqrt(5) r + 5 r^2 / 3) exp(-sqrt(5) r)
// With Ky = K + D, D = diag(sn2 / w_i) (+ a jitter, see below), L = chol(Ky), a = Ky^-1 t:
//   LML = -t^T a / 2 - sum_i log L_ii - (m / 2) log(2 pi)
//   dLML/dtheta = tr((a a^T - Ky^-1) dKy/dtheta) / 2, for theta in
//   (log l_1 .. log l_d, log s2, log sn2), maximised by NLopt's L-BFGS within the bounds
//   l_j in [1e-2, 1e3] * c_j,  s2 in [1e-5, 1e5] * v,  sn2 in [1e-8, 10] * v
// where c_j = weighted population std of input column j (1 for a constant column), so the bounds
// are [1e-2, 1e3] on standardised inputs, and v = weighted mean of t^2 (1 when normalize_y, or
// when t is all zero). The first start is the options' initial values; n_restarts more are drawn
// uniformly in the log-bounds with Rng(seed); the highest LML wins. With hyper_prior_sd > 0 the
// objective is the log posterior LML - sum_i (theta_i - theta0_i)^2 / (2 sd^2), theta0 = the
// log initial values (MAP); log_marginal_likelihood() still reports the LML alone.
// Prediction at x* (k* = k(X, x*)):  mean = mu + s_y k*^T a,
//   variance = s_y^2 (s2 - k*^T Ky^-1 k*)   (+ s_y^2 sn2 when include_noise).
//
// Weights: a row of weight w has noise sn2 / w. Rows of weight 0 carry no information and are
// dropped. For fixed hyper-parameters a row of weight 2 gives exactly the posterior of that row
// duplicated (two observations of f(x) with noise sn2 equal one with noise sn2 / 2); the LML
// differs by a term that depends on sn2, so the fitted hyper-parameters, and hence the
// predictions, are not exactly those of duplicated data.
//
// Cholesky: when Ky is not numerically positive definite, jitter 1e-10 * mean(diag Ky) is added
// to the diagonal, growing x10 up to 1e-4 * mean(diag Ky); beyond that std::runtime_error.
//
// Large training sets: the exact GP costs O(m^3) time and O(m^2) memory per LML evaluation, so
// above exact_max_rows rows (of positive weight; default 500) the default approximation "auto"
// switches to a sparse GP; "exact" and "sparse" force either path. The default threshold keeps
// an exact fit (3 starts) near 25 s per axis: measured on a 6-joint residual set with 2.1 GHz
// cores, 24 s CPU at 500 rows, 49 s at 700, about 100 s at 1,000 (m^3 beyond). The sparse GP:
//   1. hyper-parameters: the LML above on a random subset of min(m, hyper_rows) rows (mu, s_y, v
//      and c_j still come from every row), maximised from the first start on the whole subset;
//      each restart runs on the subset's first quarter (at least 50 rows) and is refined on the
//      whole subset only when its end point already has a higher LML there (an LML evaluation
//      on a quarter of the rows costs about 1/64 of one on all of them);
//   2. inducing inputs z_1 .. z_M, M = min(inducing_points, m): training rows picked by k-means++
//      seeding in the length-scaled inputs x_j / l_j (the first uniformly, each next one with
//      probability proportional to its squared distance to the nearest one picked; rows at
//      distance 0 are never picked twice, so M can end smaller on duplicated inputs);
//   3. FITC (fully independent training conditional) on every row: with Kmm = k(Z, Z) + e I
//      (e = 1e-8 s2, grown as the jitter above when needed), Kmn = k(Z, X), Q = Knm Kmm^-1 Kmn,
//        Lambda = diag(s2 - Q_ii) + D,   S = Kmm + Kmn Lambda^-1 Knm,
//        mean     = mu + s_y k*m S^-1 Kmn Lambda^-1 t,
//        variance = s_y^2 (s2 - k*m Kmm^-1 km* + k*m S^-1 km*)   (+ s_y^2 sn2 when include_noise),
//      computed through V = Lm^-1 Kmn (Kmm = Lm Lm^T) and A = I + V Lambda^-1 V^T, in
//      O(m M^2) time and O(m M) memory (FITC as in Quinonero-Candela & Rasmussen, "A unifying
//      view of sparse approximate Gaussian process regression", JMLR 6, 2005; Snelson &
//      Ghahramani's SPGP, NIPS 2005, with the inducing inputs kept fixed).
// The subset, and the first k-means++ pick and each draw, come from Rng(seed) streams apart from
// the restart points', so a seed gives one model. With M = m and the subset = every row, FITC is
// the exact posterior (up to e and rounding).
#ifndef IDCAL_REGRESSION_GPR_REGRESSOR_H_
#define IDCAL_REGRESSION_GPR_REGRESSOR_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "idcal/core/fields.h"
#include "idcal/regression/regressor.h"

namespace idcal {

enum class GprKernel { kRbf, kMatern52 };
// How Fit computes the GP (see above).
enum class GprApproximation { kAuto, kExact, kSparse };

struct GprOptions {
  // Covariance shape; both have one length scale per input (ARD).
  GprKernel kernel = GprKernel::kRbf;
  // Subtract the weighted mean of y and divide by its weighted std before fitting.
  bool normalize_y = true;
  // Fit the hyper-parameters by maximising the LML; false keeps the initial values below.
  bool optimize = true;
  // Extra optimiser starts after the first (0 = only the initial values).
  int n_restarts = 2;
  // Hyper-prior (MAP): each log hyper-parameter ~ N(log of its initial value, sd^2); 0 = plain
  // maximum likelihood. Keeps few, small residuals from the noise-only optimum (s2 -> 0, or
  // length scales at their upper bound: a constant predictor).
  double hyper_prior_sd = 0.0;
  // Initial length scale of every input, in units of that column's std c_j, in [1e-2, 1e3].
  double length_scale = 1.0;
  // Initial signal variance s2, in units of v, in [1e-5, 1e5].
  double signal_variance = 1.0;
  // Initial noise variance sn2, in units of v, in [1e-8, 10].
  double noise_variance = 0.1;
  // PredictVariance adds the noise variance sn2 (of a weight-1 row) to the latent variance.
  bool include_noise = false;
  // Maximum LML + gradient evaluations per optimiser start.
  int max_iter = 500;
  // Relative LML change that ends an optimiser start (NLopt ftol_rel).
  double tol = 1e-9;
  // Seeds the restart points, and for the sparse GP the subset and the inducing inputs.
  uint64_t seed = 0;
  // auto: exact up to exact_max_rows rows of positive weight, sparse above; exact; sparse.
  GprApproximation approximation = GprApproximation::kAuto;
  // The largest training set (rows of positive weight) "auto" fits with the exact GP.
  int exact_max_rows = 500;
  // Sparse GP: rows of the random subset the hyper-parameters are fitted on.
  int hyper_rows = 800;
  // Sparse GP: inducing inputs M (at most the number of rows; with M = m, FITC is the exact
  // posterior, so auto between exact_max_rows and inducing_points rows only searches the
  // hyper-parameters the cheaper way). Measured on 10,000 rows of a 6-joint function (one axis):
  // M = 1000, 1500, 2000 gave held-out RMSE 0.0305, 0.0281, 0.0263 in 10.2, 11.1, 14.0 s.
  int inducing_points = 1500;

  // The declaration of every option above (key = field name).
  void DeclareFields(FieldVisitor* v);
  // Reads the options from `params`; throws InputError on unknown keys or bad values.
  static GprOptions FromParams(const ParamMap& params);
  bool IsValid(std::string* error) const;
};

const char* GprKernelName(GprKernel kernel);
const char* GprApproximationName(GprApproximation approximation);

// Factory name "gpr". Throws std::invalid_argument on invalid options.
std::unique_ptr<Regressor> NewGprRegressor(const GprOptions& options);

class GprRegressor final : public SingleOutputRegressor {
 public:
  explicit GprRegressor(const GprOptions& options);

  std::string Name() const override { return "gpr"; }
  std::unique_ptr<Regressor> Clone() const override;
  bool HasVariance() const override { return true; }

  const GprOptions& options() const { return options_; }
  // Fitted hyper-parameters, in the units of the inputs given to Train and of the normalised
  // targets t; valid after Train.
  const Eigen::VectorXd& length_scales() const { return length_scales_; }
  double signal_variance() const { return signal_variance_; }
  double noise_variance() const { return noise_variance_; }
  // LML of t at the fitted hyper-parameters (sparse GP: of the hyper-parameter subset).
  double log_marginal_likelihood() const { return log_marginal_likelihood_; }
  // Jitter that had to be added to the diagonal of Ky in the final factorisation (usually 0);
  // sparse GP: the jitter e added to Kmm.
  double jitter() const { return jitter_; }
  // Whether the last Train used the sparse GP, and its inducing inputs (M x d, empty when exact).
  bool sparse() const { return sparse_; }
  const Eigen::MatrixXd& inducing_inputs() const { return sparse_ ? X_ : empty_; }

 protected:
  void Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& w) override;
  Eigen::VectorXd PredictColumn(const Eigen::MatrixXd& X) const override;
  Eigen::VectorXd PredictColumnVariance(const Eigen::MatrixXd& X) const override;

 private:
  void FitSparse(const Eigen::MatrixXd& X, const Eigen::VectorXd& t, const Eigen::VectorXd& w,
                 const Eigen::VectorXd& theta);

  GprOptions options_;
  bool sparse_ = false;
  // Exact: the training inputs with positive weight, alpha = Ky^-1 t, L with Ky = L L^T.
  // Sparse: the inducing inputs Z, alpha = S^-1 Kmn Lambda^-1 t, L = Lm with Kmm = Lm Lm^T, and
  // La with A = La La^T.
  Eigen::MatrixXd X_;
  Eigen::VectorXd alpha_;
  Eigen::MatrixXd cholesky_;
  Eigen::MatrixXd cholesky_a_;
  Eigen::MatrixXd empty_;
  Eigen::VectorXd length_scales_;
  double signal_variance_ = 0, noise_variance_ = 0;
  double log_marginal_likelihood_ = 0, jitter_ = 0;
  double y_mean_ = 0, y_scale_ = 1;
};

// The LML above of targets t under the zero-mean GP with
// log_params = (log l_1 .. log l_d, log s2, log sn2) and row noise sn2 / w_i (w_i > 0); fills
// *gradient (size d + 2) when non-null. Exposed for gradient checks.
double GprLogMarginalLikelihood(GprKernel kernel, const Eigen::MatrixXd& X,
                                const Eigen::VectorXd& t, const Eigen::VectorXd& w,
                                const Eigen::VectorXd& log_params, Eigen::VectorXd* gradient);

}  // namespace idcal

#endif  // IDCAL_REGRESSION_GPR_REGRESSOR_H_
