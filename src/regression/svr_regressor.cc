#include "idcal/regression/svr_regressor.h"

#include <libsvm/svm.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "idcal/core/error.h"

namespace idcal {

const EnumNames<SvrKernel>& SvrKernelNames() {
  static const EnumNames<SvrKernel> names = {{SvrKernel::kRbf, "rbf"},
                                             {SvrKernel::kLinear, "linear"},
                                             {SvrKernel::kPoly, "poly"},
                                             {SvrKernel::kSigmoid, "sigmoid"}};
  return names;
}

const EnumNames<SvrGammaMode>& SvrGammaModeNames() {
  static const EnumNames<SvrGammaMode> names = {{SvrGammaMode::kScale, "scale"},
                                                {SvrGammaMode::kAuto, "auto"},
                                                {SvrGammaMode::kValue, "value"}};
  return names;
}

void SvrOptions::DeclareFields(FieldVisitor* v) {
  VisitEnum(v, Field("kernel", "kernel function"), SvrKernelNames(), &kernel);
  v->Visit(Field("C", "penalty on errors beyond epsilon").Above(0), &c);
  v->Visit(Field("epsilon", "half-width of the insensitive tube").Min(0), &epsilon);
  VisitEnum(v, Field("gamma_mode", "scale = 1 / (d Var(X)), auto = 1 / d, value = gamma"),
            SvrGammaModeNames(), &gamma_mode);
  v->Visit(Field("gamma", "kernel coefficient for gamma_mode value (given alone it implies value)")
               .Min(0),
           &gamma);
  v->Visit(Field("degree", "degree of the poly kernel").Range(0, 100), &degree);
  v->Visit(Field("coef0", "constant of the poly/sigmoid kernels"), &coef0);
  v->Visit(Field("tol", "SMO stopping tolerance").Above(0), &tol);
  v->Visit(Field("shrinking", "use the shrinking heuristic"), &shrinking);
  v->Visit(Field("cache_size", "kernel cache size [MB]").Above(0).Max(1e6), &cache_size);
}

bool SvrOptions::IsValid(std::string* error) const {
  std::string message = ValidateObject(*this);
  if (message.empty() && gamma_mode == SvrGammaMode::kValue && !(gamma > 0.0)) {
    message = "gamma_mode 'value' needs a gamma > 0";
  }
  if (message.empty() && gamma_mode != SvrGammaMode::kValue && gamma != 0.0) {
    message = "gamma = " + ParamValueToString(gamma) + " conflicts with gamma_mode '" +
              EnumToName(SvrGammaModeNames(), gamma_mode) + "' (use gamma_mode 'value')";
  }
  if (error != nullptr) *error = message.empty() ? "" : "svr: " + message;
  return message.empty();
}

SvrOptions SvrOptions::FromParams(const ParamMap& params) {
  SvrOptions o;
  ReadParams("learner 'svr'", params, FieldsOf(&o));
  if (params.Has("gamma") && !params.Has("gamma_mode")) o.gamma_mode = SvrGammaMode::kValue;
  std::string error;
  if (!o.IsValid(&error)) throw InputError("learner 'svr': " + error.substr(5));
  return o;
}

namespace {

void DiscardLibsvmOutput(const char* /*text*/) {}

// libsvm's print hook is a process-wide global: set it once.
void SilenceLibsvm() {
  static std::once_flag once;
  std::call_once(once, [] { svm_set_print_string_function(&DiscardLibsvmOutput); });
}

int LibsvmKernel(SvrKernel kernel) {
  switch (kernel) {
    case SvrKernel::kLinear:
      return LINEAR;
    case SvrKernel::kPoly:
      return POLY;
    case SvrKernel::kSigmoid:
      return SIGMOID;
    case SvrKernel::kRbf:
      break;
  }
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
  if (options_.gamma_mode == SvrGammaMode::kValue) return options_.gamma;
  if (options_.gamma_mode == SvrGammaMode::kAuto) return 1.0 / d;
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

std::string LibsvmVersion() { return std::to_string(libsvm_version); }

}  // namespace idcal
