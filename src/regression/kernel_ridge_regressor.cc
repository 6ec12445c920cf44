#include "idcal/regression/kernel_ridge_regressor.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "idcal/core/error.h"

namespace idcal {

const EnumNames<KernelRidgeKernel>& KernelRidgeKernelNames() {
  static const EnumNames<KernelRidgeKernel> names = {{KernelRidgeKernel::kRbf, "rbf"},
                                                     {KernelRidgeKernel::kLaplacian, "laplacian"},
                                                     {KernelRidgeKernel::kPolynomial, "polynomial"},
                                                     {KernelRidgeKernel::kLinear, "linear"}};
  return names;
}

void KernelRidgeOptions::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("alpha", "ridge strength").Above(0), &alpha);
  VisitEnum(v, Field("kernel", "kernel"), KernelRidgeKernelNames(), &kernel);
  v->Visit(Field("gamma", "kernel coefficient (0 = 1 / number of inputs)").Min(0), &gamma);
  v->Visit(Field("degree", "polynomial kernel degree").Range(1, 10), &degree);
  v->Visit(Field("coef0", "polynomial kernel offset"), &coef0);
}

bool KernelRidgeOptions::IsValid(std::string* error) const {
  const std::string message = ValidateObject(*this);
  if (error != nullptr) *error = message.empty() ? "" : "kernel_ridge: " + message;
  return message.empty();
}

KernelRidgeOptions KernelRidgeOptions::FromParams(const ParamMap& params) {
  KernelRidgeOptions o;
  ReadParams("learner 'kernel_ridge'", params, FieldsOf(&o));
  return o;
}

namespace {

class KernelRidgeRegressor final : public SingleOutputRegressor {
 public:
  explicit KernelRidgeRegressor(const KernelRidgeOptions& options) : options_(options) {
    std::string error;
    if (!options_.IsValid(&error)) throw std::invalid_argument(error);
  }
  std::string Name() const override { return "kernel_ridge"; }
  std::unique_ptr<Regressor> Clone() const override {
    return std::make_unique<KernelRidgeRegressor>(options_);
  }

 protected:
  void Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& w) override {
    X_ = X;
    gamma_ = options_.gamma > 0 ? options_.gamma : 1.0 / static_cast<double>(X.cols());
    const Eigen::VectorXd root = w.cwiseSqrt();
    Eigen::MatrixXd A = root.asDiagonal() * Gram(X, X) * root.asDiagonal();
    A.diagonal().array() += options_.alpha;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
    if (ldlt.info() != Eigen::Success) {
      throw std::runtime_error("kernel_ridge: the regularised Gram matrix is not positive definite");
    }
    dual_ = root.cwiseProduct(ldlt.solve(root.cwiseProduct(y)));
  }

  Eigen::VectorXd PredictColumn(const Eigen::MatrixXd& X) const override {
    return Gram(X, X_) * dual_;
  }

 private:
  Eigen::MatrixXd Gram(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) const {
    Eigen::MatrixXd K(A.rows(), B.rows());
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
      for (Eigen::Index j = 0; j < B.rows(); ++j) {
        const auto a = A.row(i), b = B.row(j);
        double k = 0.0;
        switch (options_.kernel) {
          case KernelRidgeKernel::kRbf:
            k = std::exp(-gamma_ * (a - b).squaredNorm());
            break;
          case KernelRidgeKernel::kLaplacian:
            k = std::exp(-gamma_ * (a - b).cwiseAbs().sum());
            break;
          case KernelRidgeKernel::kPolynomial:
            k = std::pow(gamma_ * a.dot(b) + options_.coef0, options_.degree);
            break;
          case KernelRidgeKernel::kLinear:
            k = a.dot(b);
            break;
        }
        K(i, j) = k;
      }
    }
    return K;
  }

  KernelRidgeOptions options_;
  Eigen::MatrixXd X_;
  Eigen::VectorXd dual_;
  double gamma_ = 1.0;
};

}  // namespace

std::unique_ptr<Regressor> NewKernelRidgeRegressor(const KernelRidgeOptions& options) {
  return std::make_unique<KernelRidgeRegressor>(options);
}

}  // namespace idcal
