#include "idcal/kinematics/kinematic_model.h"

#include <stdexcept>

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
  return Position(params.data(), q.data());
}

Eigen::MatrixXd KinematicModel::Positions(const Eigen::VectorXd& params,
                                          const Eigen::MatrixXd& q) const {
  CheckSizes(*this, params.size(), q.cols(), "KinematicModel::Positions");
  Eigen::MatrixXd out(q.rows(), 3);
  Eigen::VectorXd row(q.cols());
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    row = q.row(i).transpose();
    out.row(i) = Position(params.data(), row.data()).transpose();
  }
  return out;
}

Eigen::MatrixXd KinematicModel::PositionJacobian(const Eigen::VectorXd& params,
                                                 const Eigen::VectorXd& q) const {
  CheckSizes(*this, params.size(), q.size(), "KinematicModel::PositionJacobian");
  std::unique_ptr<ceres::CostFunction> cost(NewPositionResidual(q, Eigen::Vector3d::Zero()));
  const std::vector<int> blocks = BlockSizes();
  std::vector<const double*> block_ptrs;
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac;
  std::vector<double*> jac_ptrs;
  int offset = 0;
  for (int size : blocks) {
    block_ptrs.push_back(params.data() + offset);
    jac.emplace_back(3, size);
    offset += size;
  }
  for (auto& j : jac) jac_ptrs.push_back(j.data());
  double residual[3];
  if (!cost->Evaluate(block_ptrs.data(), residual, jac_ptrs.data())) {
    throw std::runtime_error("PositionJacobian: model '" + Name() + "' failed to evaluate");
  }
  Eigen::MatrixXd out(3, NumParameters());
  offset = 0;
  for (size_t b = 0; b < blocks.size(); ++b) {
    out.middleCols(offset, blocks[b]) = jac[b];
    offset += blocks[b];
  }
  return out;
}

int KinematicModel::FindParameter(const std::string& name) const {
  const std::vector<ParameterInfo>& params = Parameters();
  for (size_t i = 0; i < params.size(); ++i) {
    if (params[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace idcal
