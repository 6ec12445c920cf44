#include "idcal/regression/svr_regressor.h"

#include <libsvm/svm.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "idcal/core/error.h"

namespace idcal {

namespace {

const std::vector<std::string>& KernelNames() {
  static const std::vector<std::string> names = {"rbf", "linear", "poly", "sigmoid"};
  return names;
}

const std::vector<std::string>& GammaModeNames() {
  static const std::vector<std::string> names = {"scale", "auto", "value"};
  return names;
}

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

bool SvrOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& message) {
    *error = "svr: " + message;
    return false;
  };
  if (!Contains(KernelNames(), kernel)) {
    return fail("unknown kernel '" + kernel + "' (valid: rbf, linear, poly, sigmoid)");
  }
  if (!(c > 0.0) || !std::isfinite(c)) return fail("C must be finite and > 0");
  if (!(epsilon >= 0.0) || !std::isfinite(epsilon)) return fail("epsilon must be finite, >= 0");
  if (!Contains(GammaModeNames(), gamma_mode)) {
    return fail("unknown gamma_mode '" + gamma_mode + "' (valid: scale, auto, value)");
  }
  if (gamma_mode == "value" && (!(gamma > 0.0) || !std::isfinite(gamma))) {
    return fail("gamma_mode 'value' needs a finite gamma > 0");
  }
  if (gamma_mode != "value" && gamma != 0.0) {
    return fail("gamma = " + ParamValueToString(gamma) + " conflicts with gamma_mode '" +
                gamma_mode + "' (use gamma_mode 'value')");
  }
  if (degree < 0) return fail("degree must be >= 0");
  if (!std::isfinite(coef0)) return fail("coef0 must be finite");
  if (!(tol > 0.0) || !std::isfinite(tol)) return fail("tol must be finite and > 0");
  if (!(cache_size > 0.0) || !std::isfinite(cache_size)) return fail("cache_size must be > 0");
  return true;
}

SvrOptions SvrOptions::FromParams(const ParamMap& params, std::vector<ParamSpec>* specs) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  ParamReader reader("learner 'svr'", params);
  SvrOptions o;
  o.kernel = reader.Choice("kernel", o.kernel, KernelNames(), "kernel function");
  o.c = reader.Double("C", o.c, 0.0, kInf, "penalty on errors beyond epsilon (> 0)");
  o.epsilon = reader.Double("epsilon", o.epsilon, 0.0, kInf, "half-width of the insensitive tube");
  o.gamma_mode = reader.Choice("gamma_mode", o.gamma_mode, GammaModeNames(),
                               "scale = 1 / (d Var(X)), auto = 1 / d, value = gamma");
  o.gamma = reader.Double("gamma", o.gamma, 0.0, kInf,
                          "kernel coefficient for gamma_mode value (given alone it implies value)");
  o.degree = reader.Int("degree", o.degree, 0, 100, "degree of the poly kernel");
  o.coef0 = reader.Double("coef0", o.coef0, -kInf, kInf, "constant of the poly/sigmoid kernels");
  o.tol = reader.Double("tol", o.tol, 0.0, kInf, "SMO stopping tolerance (> 0)");
  o.shrinking = reader.Bool("shrinking", o.shrinking, "use the shrinking heuristic");
  o.cache_size = reader.Double("cache_size", o.cache_size, 0.0, 1e6, "kernel cache size [MB]");
  reader.Finish();
  if (params.Has("gamma") && !params.Has("gamma_mode")) o.gamma_mode = "value";
  if (specs != nullptr) *specs = reader.specs();
  std::string error;
  if (!o.IsValid(&error)) throw InputError(error);
  return o;
}

namespace {

void DiscardLibsvmOutput(const char* /*text*/) {}

// libsvm's print hook is a process-wide global: set it once.
void SilenceLibsvm() {
  static std::once_flag once;
  std::call_once(once, [] { svm_set_print_string_function(&DiscardLibsvmOutput); });
}

int LibsvmKernel(const std::string& kernel) {
  if (kernel == "linear") return LINEAR;
  if (kernel == "poly") return POLY;
  if (kernel == "sigmoid") return SIGMOID;
  return RBF;
}

// Row x as a libsvm node list: (1, x_1), ..., (d, x_d), then the terminator (-1, 0). Zeros are
// kept, which libsvm's sparse dot products handle like any other value.
void FillNodes(const Eigen::MatrixXd& X, Eigen::Index i, svm_node* nodes) {
  const Eigen::Index d = X.cols();
  for (Eigen::Index j = 0; j < d; ++j) {
    nodes[j].index = static_cast<int>(j + 1);
    nodes[j].value = X(i, j);
  }
  nodes[d].index = -1;
  nodes[d].value = 0.0;
}

class SvrRegressor final : public SingleOutputRegressor {
 public:
  explicit SvrRegressor(const SvrOptions& options) : options_(options) {}
  ~SvrRegressor() override { FreeModel(); }
  SvrRegressor(const SvrRegressor&) = delete;
  SvrRegressor& operator=(const SvrRegressor&) = delete;

  std::string Name() const override { return "svr"; }
  std::unique_ptr<Regressor> Clone() const override {
    return std::make_unique<SvrRegressor>(options_);
  }
  bool SupportsWeights() const override { return false; }

 protected:
  void Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& w) override;
  Eigen::VectorXd PredictColumn(const Eigen::MatrixXd& X) const override;

 private:
  void FreeModel() {
    if (model_ != nullptr) svm_free_and_destroy_model(&model_);
    model_ = nullptr;
  }
  double Gamma(const Eigen::MatrixXd& X) const;

  SvrOptions options_;
  // The training rows as libsvm nodes, (d + 1) per row. The model's support vectors point into
  // this buffer (svm_train does not copy them), so it lives, unreallocated, as long as model_.
  std::vector<svm_node> nodes_;
  svm_model* model_ = nullptr;
};

double SvrRegressor::Gamma(const Eigen::MatrixXd& X) const {
  const double d = static_cast<double>(X.cols());
  if (options_.gamma_mode == "value") return options_.gamma;
  if (options_.gamma_mode == "auto") return 1.0 / d;
  // scale: 1 / (d Var(X)) over all entries, 1 for a constant X.
  const double var = (X.array() - X.mean()).square().mean();
  return var != 0.0 ? 1.0 / (d * var) : 1.0;
}

void SvrRegressor::Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                       const Eigen::VectorXd& /*w*/) {
  SilenceLibsvm();
  const Eigen::Index m = X.rows(), d = X.cols();
  if (m > std::numeric_limits<int>::max() / (d + 1)) {
    throw std::invalid_argument("svr: too many training values for libsvm");
  }
  std::vector<svm_node> nodes(static_cast<size_t>(m * (d + 1)));
  std::vector<svm_node*> rows(static_cast<size_t>(m));
  std::vector<double> targets(y.data(), y.data() + m);
  for (Eigen::Index i = 0; i < m; ++i) {
    rows[static_cast<size_t>(i)] = &nodes[static_cast<size_t>(i * (d + 1))];
    FillNodes(X, i, rows[static_cast<size_t>(i)]);
  }
  svm_problem problem;
  problem.l = static_cast<int>(m);
  problem.y = targets.data();
  problem.x = rows.data();

  svm_parameter param{};
  param.svm_type = EPSILON_SVR;
  param.kernel_type = LibsvmKernel(options_.kernel);
  param.degree = options_.degree;
  param.gamma = Gamma(X);
  param.coef0 = options_.coef0;
  param.cache_size = options_.cache_size;
  param.eps = options_.tol;
  param.C = options_.c;
  param.nr_weight = 0;
  param.weight_label = nullptr;
  param.weight = nullptr;
  param.nu = 0.5;  // unused by epsilon-SVR
  param.p = options_.epsilon;
  param.shrinking = options_.shrinking ? 1 : 0;
  param.probability = 0;
  if (const char* message = svm_check_parameter(&problem, &param)) {
    throw std::invalid_argument(std::string("svr: libsvm rejected the parameters: ") + message);
  }
  svm_model* model = svm_train(&problem, &param);
  if (model == nullptr) throw std::runtime_error("svr: libsvm's svm_train failed");
  // Release the old model before the buffer its support vectors point into; moving the new
  // vector in keeps its buffer (and so the new model's pointers) in place.
  FreeModel();
  nodes_ = std::move(nodes);
  model_ = model;
}

Eigen::VectorXd SvrRegressor::PredictColumn(const Eigen::MatrixXd& X) const {
  std::vector<svm_node> row(static_cast<size_t>(X.cols() + 1));
  Eigen::VectorXd out(X.rows());
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    FillNodes(X, i, row.data());
    // Epsilon-SVR: sum_i sv_coef_i K(sv_i, x) - rho.
    out(i) = svm_predict(model_, row.data());
  }
  return out;
}

}  // namespace

std::unique_ptr<Regressor> NewSvrRegressor(const SvrOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  return std::make_unique<SvrRegressor>(options);
}

}  // namespace idcal
