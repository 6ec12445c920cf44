#include "idcal/kinematics/kinematic_model.h"

#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include <ceres/cost_function.h>

namespace idcal {

const char* ParameterUnitToString(ParameterUnit unit) {
  switch (unit) {
    case ParameterUnit::kMillimetre:
      return "mm";
    case ParameterUnit::kRadian:
      return "rad";
    case ParameterUnit::kDimensionless:
      return "1";
    case ParameterUnit::kRadianPerNewtonMetre:
      return "rad/(N m)";
    case ParameterUnit::kKilogram:
      return "kg";
  }
  return "?";
}

namespace {
void CheckSizes(const KinematicModel& model, Eigen::Index num_params, Eigen::Index num_joints,
                const char* caller) {
  if (num_params != model.NumParameters() || num_joints != model.NumJoints()) {
    throw std::invalid_argument(std::string(caller) + ": model '" + model.Name() + "' takes " +
                                std::to_string(model.NumParameters()) + " parameters and " +
                                std::to_string(model.NumJoints()) + " joints, got " +
                                std::to_string(num_params) + " and " + std::to_string(num_joints));
  }
}
}  // namespace

Eigen::Vector3d KinematicModel::Position(const Eigen::VectorXd& params,
                                         const Eigen::VectorXd& q) const {
  CheckSizes(*this, params.size(), q.size(), "KinematicModel::Position");
  return Point(params.data(), q.data(), 0);
}

Eigen::MatrixXd KinematicModel::Positions(const Eigen::VectorXd& params, const Eigen::MatrixXd& q,
                                          int k) const {
  CheckSizes(*this, params.size(), q.cols(), "KinematicModel::Positions");
  if (k < 0 || k >= Layout().points) {
    throw std::invalid_argument("KinematicModel::Positions: no tool point " + std::to_string(k + 1));
  }
  Eigen::MatrixXd out(q.rows(), 3);
  Eigen::VectorXd row(q.cols());
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    row = q.row(i).transpose();
    out.row(i) = Point(params.data(), row.data(), k).transpose();
  }
  return out;
}

void KinematicModel::CheckObservation(const PoseObservation& observation) const {
  const MeasurementLayout& layout = Layout();
  if (observation.q.size() != NumJoints() || observation.points.rows() != layout.points ||
      (observation.point_weights.rows() != 0 &&
       observation.point_weights.rows() != layout.points)) {
    throw std::invalid_argument("model '" + Name() + "': an observation needs " +
                                std::to_string(NumJoints()) + " joints and " +
                                std::to_string(layout.points) + " points (weights alike), got " +
                                std::to_string(observation.q.size()) + " and " +
                                std::to_string(observation.points.rows()));
  }
}

namespace {

// Evaluate() behind the Ceres interface: one parameter block per BlockSizes() entry.
class ModelResidual final : public ceres::CostFunction {
 public:
  ModelResidual(std::shared_ptr<const KinematicModel> model, PoseObservation observation)
      : model_(std::move(model)), observation_(std::move(observation)) {
    set_num_residuals(model_->Layout().NumResiduals());
    for (int size : model_->BlockSizes()) mutable_parameter_block_sizes()->push_back(size);
  }

  bool Evaluate(double const* const* blocks, double* residuals, double** jacobians) const override {
    const std::vector<int>& sizes = parameter_block_sizes();
    const double* params = blocks[0];
    std::vector<double> joined;
    if (sizes.size() > 1) {
      for (size_t b = 0; b < sizes.size(); ++b) joined.insert(joined.end(), blocks[b], blocks[b] + sizes[b]);
      params = joined.data();
    }
    const bool want = jacobians != nullptr;
    const int n = model_->NumParameters();
    if (want && sizes.size() == 1) {
      if (jacobians[0] == nullptr) return Evaluate(blocks, residuals, nullptr);
      model_->Evaluate(params, observation_, residuals, jacobians[0]);
      return true;
    }
    std::vector<double> jacobian(want ? static_cast<size_t>(num_residuals()) * n : 0);
    model_->Evaluate(params, observation_, residuals, want ? jacobian.data() : nullptr);
    if (!want) return true;
    int offset = 0;
    for (size_t b = 0; b < sizes.size(); ++b) {
      if (jacobians[b] != nullptr) {
        for (int r = 0; r < num_residuals(); ++r) {
          for (int c = 0; c < sizes[b]; ++c) {
            jacobians[b][r * sizes[b] + c] = jacobian[r * n + offset + c];
          }
        }
      }
      offset += sizes[b];
    }
    return true;
  }

 private:
  std::shared_ptr<const KinematicModel> model_;
  PoseObservation observation_;
};

PoseObservation PositionObservation(const KinematicModel& model, const Eigen::VectorXd& q) {
  PoseObservation observation;
  observation.q = q;
  observation.points = Eigen::MatrixX3d::Zero(model.Layout().points, 3);
  return observation;
}

}  // namespace

ceres::CostFunction* NewModelResidual(std::shared_ptr<const KinematicModel> model,
                                      const PoseObservation& observation) {
  model->CheckObservation(observation);
  return new ModelResidual(std::move(model), observation);
}

ceres::CostFunction* KinematicModel::NewResidual(const PoseObservation& observation) const {
  return NewModelResidual(Clone(), observation);
}

Eigen::MatrixXd KinematicModel::PositionJacobian(const Eigen::VectorXd& params,
                                                 const Eigen::VectorXd& q) const {
  CheckSizes(*this, params.size(), q.size(), "KinematicModel::PositionJacobian");
  const int rows = Layout().NumResiduals();
  std::vector<double> residual(rows);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jacobian(rows,
                                                                                  NumParameters());
  Evaluate(params.data(), PositionObservation(*this, q), residual.data(), jacobian.data());
  return jacobian.topRows(3);
}

Eigen::MatrixXd KinematicModel::AutoDiffPositionJacobian(const Eigen::VectorXd& params,
                                                         const Eigen::VectorXd& q) const {
  CheckSizes(*this, params.size(), q.size(), "KinematicModel::AutoDiffPositionJacobian");
  std::unique_ptr<ceres::CostFunction> cost(NewAutoDiffPositionResidual(q, Eigen::Vector3d::Zero()));
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jacobian(3,
                                                                                  NumParameters());
  const double* blocks[] = {params.data()};
  double* jacobians[] = {jacobian.data()};
  double residual[3];
  if (!cost->Evaluate(blocks, residual, jacobians)) {
    throw std::runtime_error("AutoDiffPositionJacobian: model '" + Name() + "' failed to evaluate");
  }
  return jacobian;
}

void KinematicModel::EvaluateWithJoints(const double* params, const PoseObservation& observation,
                                        double* residual, double* jacobian,
                                        double* joint_jacobian) const {
  Evaluate(params, observation, residual, jacobian);
  const int rows = Layout().NumResiduals(), n = NumJoints();
  PoseObservation moved = observation;
  std::vector<double> plus(rows), minus(rows);
  const double h = 1e-6;
  for (int j = 0; j < n; ++j) {
    moved.q = observation.q;
    moved.q(j) += h;
    Evaluate(params, moved, plus.data(), nullptr);
    moved.q(j) = observation.q(j) - h;
    Evaluate(params, moved, minus.data(), nullptr);
    for (int r = 0; r < rows; ++r) joint_jacobian[r * n + j] = (plus[r] - minus[r]) / (2 * h);
  }
}

Eigen::Vector3d RotationLog(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd aa(rotation);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d RotationExp(const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix();
}

int KinematicModel::FindParameter(const std::string& name) const {
  const std::vector<ParameterInfo>& params = Parameters();
  for (size_t i = 0; i < params.size(); ++i) {
    if (params[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace idcal
