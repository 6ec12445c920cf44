#include "idcal/regression/sgd_regressor.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "idcal/core/error.h"
#include "idcal/core/random.h"

namespace idcal {

const EnumNames<SgdPenalty>& SgdPenaltyNames() {
  static const EnumNames<SgdPenalty> names = {{SgdPenalty::kL2, "l2"},
                                              {SgdPenalty::kL1, "l1"},
                                              {SgdPenalty::kElasticNet, "elasticnet"},
                                              {SgdPenalty::kNone, "none"}};
  return names;
}

const EnumNames<SgdLearningRate>& SgdLearningRateNames() {
  static const EnumNames<SgdLearningRate> names = {{SgdLearningRate::kInvScaling, "invscaling"},
                                                   {SgdLearningRate::kConstant, "constant"},
                                                   {SgdLearningRate::kOptimal, "optimal"},
                                                   {SgdLearningRate::kAdaptive, "adaptive"}};
  return names;
}

void SgdOptions::DeclareFields(FieldVisitor* v) {
  VisitEnum(v, Field("penalty", "regulariser of the weights"), SgdPenaltyNames(), &penalty);
  v->Visit(Field("alpha", "regularisation strength (> 0 for learning_rate optimal)").Min(0), &alpha);
  v->Visit(Field("l1_ratio", "L1 share of elasticnet").Range(0, 1), &l1_ratio);
  VisitEnum(v, Field("learning_rate", "step-size schedule"), SgdLearningRateNames(),
            &learning_rate);
  v->Visit(Field("eta0", "initial step size (> 0 unless optimal)").Min(0), &eta0);
  v->Visit(Field("power_t", "exponent of invscaling: eta = eta0 / t^power_t"), &power_t);
  v->Visit(Field("max_iter", "maximum number of epochs").Range(1, 10000000), &max_iter);
  v->Visit(Field("tol",
                 "stop when the epoch loss improves by less than tol * sum(w) (negative = off)"),
           &tol);
  v->Visit(Field("n_iter_no_change", "epochs without improvement before stopping")
               .Range(1, 1000000),
           &n_iter_no_change);
  v->Visit(Field("shuffle", "reshuffle the rows every epoch"), &shuffle);
  v->Visit(Field("fit_intercept", "fit an intercept"), &fit_intercept);
  v->Visit(Field("average", "return the average of the SGD iterates"), &average);
  v->Visit(Field("seed", "seed of the shuffle").Range(0, INT_MAX), &seed);
}

bool SgdOptions::IsValid(std::string* error) const {
  std::string message = ValidateObject(*this);
  if (message.empty() && learning_rate == SgdLearningRate::kOptimal && !(alpha > 0.0)) {
    message = "learning_rate 'optimal' needs alpha > 0";
  }
  if (message.empty() && learning_rate != SgdLearningRate::kOptimal && !(eta0 > 0.0)) {
    message = "eta0 must be > 0 for learning_rate '" +
              EnumToName(SgdLearningRateNames(), learning_rate) + "'";
  }
  if (error != nullptr) *error = message.empty() ? "" : "sgd: " + message;
  return message.empty();
}

SgdOptions SgdOptions::FromParams(const ParamMap& params) {
  SgdOptions o;
  ReadParams("learner 'sgd'", params, FieldsOf(&o));
  std::string error;
  if (!o.IsValid(&error)) throw InputError("learner 'sgd': " + error.substr(5));
  return o;
}

namespace {

class SgdRegressor final : public SingleOutputRegressor {
 public:
  explicit SgdRegressor(const SgdOptions& options) : options_(options) {}

  std::string Name() const override { return "sgd"; }
  std::unique_ptr<Regressor> Clone() const override {
    return std::make_unique<SgdRegressor>(options_);
  }

 protected:
  void Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& w) override;
  Eigen::VectorXd PredictColumn(const Eigen::MatrixXd& X) const override {
    return (X * coef_).array() + intercept_;
  }

 private:
  SgdOptions options_;
  Eigen::VectorXd coef_;
  double intercept_ = 0.0;
};

void SgdRegressor::Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                       const Eigen::VectorXd& w) {
  const SgdOptions& o = options_;
  const int m = static_cast<int>(X.rows());
  const Eigen::Index d = X.cols();
  const bool shrink_l2 = o.penalty == SgdPenalty::kL2 || o.penalty == SgdPenalty::kElasticNet;
  const bool truncate_l1 = o.penalty == SgdPenalty::kL1 || o.penalty == SgdPenalty::kElasticNet;
  const double l1_ratio = o.penalty == SgdPenalty::kL1           ? 1.0
                          : o.penalty == SgdPenalty::kElasticNet ? o.l1_ratio
                                                                 : 0.0;
  constexpr double kMaxGradient = 1e12;

  // Bottou's "optimal" schedule: typw = sqrt(1 / sqrt(alpha)), eta0' = typw / max(1, dL/dp at
  // p = -typw, y = 1) = typw for the squared loss, and t0 = 1 / (eta0' alpha) so that the first
  // step uses eta0'.
  double optimal_t0 = 0.0;
  if (o.learning_rate == SgdLearningRate::kOptimal) {
    const double typw = std::sqrt(1.0 / std::sqrt(o.alpha));
    const double initial_eta = typw / std::max(1.0, -typw - 1.0);
    optimal_t0 = 1.0 / (initial_eta * o.alpha);
  }

  Eigen::VectorXd coef = Eigen::VectorXd::Zero(d), coef_avg = Eigen::VectorXd::Zero(d);
  double b = 0.0, b_avg = 0.0;
  // Truncated L1: u = total L1 penalty per weight so far, q_j = penalty actually applied to coef_j.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(d);
  double u = 0.0;

  std::vector<int> order(static_cast<size_t>(m));
  std::iota(order.begin(), order.end(), 0);
  Rng rng(o.seed);
  const double weight_sum = w.sum();
  double eta = o.eta0;
  double t = 1.0;
  double best_loss = std::numeric_limits<double>::infinity();
  int no_improvement = 0;

  for (int epoch = 0; epoch < o.max_iter; ++epoch) {
    if (o.shuffle) rng.Shuffle(order);
    double epoch_loss = 0.0;
    for (const int i : order) {
      const double p = X.row(i).dot(coef) + b;
      if (o.learning_rate == SgdLearningRate::kOptimal) {
        eta = 1.0 / (o.alpha * (optimal_t0 + t - 1.0));
      } else if (o.learning_rate == SgdLearningRate::kInvScaling) {
        eta = o.eta0 / std::pow(t, o.power_t);
      }
      const double r = p - y(i);
      epoch_loss += w(i) * 0.5 * r * r;
      // Step -eta w_i dL/dp, with dL/dp = p - y clipped to +-1e12.
      const double step = -eta * std::clamp(r, -kMaxGradient, kMaxGradient) * w(i);
      if (shrink_l2) coef *= std::max(0.0, 1.0 - (1.0 - l1_ratio) * eta * o.alpha);
      if (step != 0.0) {
        coef += step * X.row(i).transpose();
        if (o.fit_intercept) b += step;
      }
      if (o.average) {
        // Running mean of the iterates: avg_t = avg_{t-1} + (theta_t - avg_{t-1}) / t.
        coef_avg += (coef - coef_avg) / t;
        b_avg += (b - b_avg) / t;
      }
      if (truncate_l1) {
        // Move each weight towards 0 by what it still owes of u, never across 0.
        u += l1_ratio * eta * o.alpha;
        for (Eigen::Index j = 0; j < d; ++j) {
          const double before = coef(j);
          if (before > 0.0) {
            coef(j) = std::max(0.0, before - (u + q(j)));
          } else if (before < 0.0) {
            coef(j) = std::min(0.0, before + (u - q(j)));
          }
          q(j) += coef(j) - before;
        }
      }
      t += 1.0;
    }
    if (!coef.allFinite() || !std::isfinite(b)) {
      throw std::runtime_error("sgd: floating-point overflow in epoch " +
                               std::to_string(epoch + 1) +
                               " (standardise the inputs or lower eta0)");
    }
    if (o.tol >= 0.0) {
      if (epoch_loss > best_loss - o.tol * weight_sum) {
        ++no_improvement;
      } else {
        no_improvement = 0;
      }
      best_loss = std::min(best_loss, epoch_loss);
    }
    if (no_improvement >= o.n_iter_no_change) {
      if (o.learning_rate == SgdLearningRate::kAdaptive && eta > 1e-6) {
        eta /= 5.0;
        no_improvement = 0;
      } else {
        break;
      }
    }
  }
  coef_ = o.average ? coef_avg : coef;
  intercept_ = o.average ? b_avg : b;
}

}  // namespace

std::unique_ptr<Regressor> NewSgdRegressor(const SgdOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  return std::make_unique<SgdRegressor>(options);
}

}  // namespace idcal
