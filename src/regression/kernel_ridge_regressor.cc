#include "idcal/regression/kernel_ridge_regressor.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "idcal/core/error.h"

namespace idcal {

void KernelRidgeOptions::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("alpha", "ridge strength").Above(0), &alpha);
  v->Visit(Field("kernel", "kernel").Choices({"rbf", "laplacian", "polynomial", "linear"}), &kernel);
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
    const char* kinds[] = {"rbf", "laplacian", "polynomial", "linear"};
    for (int k = 0; k < 4; ++k) {
      if (options_.kernel == kinds[k]) kind_ = k;
    }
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
        if (kind_ == 0) {
          k = std::exp(-gamma_ * (a - b).squaredNorm());
        } else if (kind_ == 1) {
          k = std::exp(-gamma_ * (a - b).cwiseAbs().sum());
        } else if (kind_ == 2) {
          k = std::pow(gamma_ * a.dot(b) + options_.coef0, options_.degree);
        } else {
          k = a.dot(b);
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
  int kind_ = 0;  // rbf, laplacian, polynomial, linear
};

}  // namespace

std::unique_ptr<Regressor> NewKernelRidgeRegressor(const KernelRidgeOptions& options) {
  return std::make_unique<KernelRidgeRegressor>(options);
}

}  // namespace idcal
