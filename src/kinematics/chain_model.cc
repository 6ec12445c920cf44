#include "chain_model.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "idcal/core/error.h"

namespace idcal {
namespace internal {

ChainModelBase::ChainModelBase(std::string name, const RobotGeometry& geometry)
    : name_(std::move(name)), robot_name_(geometry.name), num_joints_(geometry.NumJoints()) {
  std::string error;
  if (!geometry.IsValid(&error)) throw InputError(error);
}

int ChainModelBase::AddParameter(const std::string& name, ParameterUnit unit, double nominal) {
  params_.push_back({name, unit});
  nominal_.conservativeResize(static_cast<Eigen::Index>(params_.size()));
  nominal_(nominal_.size() - 1) = nominal;
  return static_cast<int>(params_.size()) - 1;
}

int ChainModelBase::AddBaseParameters() {
  const int first = AddParameter("base_tx", ParameterUnit::kMillimetre, 0.0);
  AddParameter("base_ty", ParameterUnit::kMillimetre, 0.0);
  AddParameter("base_tz", ParameterUnit::kMillimetre, 0.0);
  AddParameter("base_rx", ParameterUnit::kRadian, 0.0);
  AddParameter("base_ry", ParameterUnit::kRadian, 0.0);
  AddParameter("base_rz", ParameterUnit::kRadian, 0.0);
  return first;
}

int ChainModelBase::AddToolParameters(const std::string& prefix, const Eigen::Vector3d& nominal) {
  const int first = AddParameter(prefix + "_x", ParameterUnit::kMillimetre, nominal(0));
  AddParameter(prefix + "_y", ParameterUnit::kMillimetre, nominal(1));
  AddParameter(prefix + "_z", ParameterUnit::kMillimetre, nominal(2));
  return first;
}

void ChainModelBase::SetPriority(std::vector<int> priority) {
  std::vector<int> sorted = priority;
  std::sort(sorted.begin(), sorted.end());
  if (sorted != Range(0, NumParameters())) {
    throw std::logic_error("model '" + name_ + "': identification priority is not a permutation");
  }
  priority_ = std::move(priority);
}

std::vector<int> ChainModelBase::Range(int begin, int end) {
  std::vector<int> out(std::max(0, end - begin));
  std::iota(out.begin(), out.end(), begin);
  return out;
}

}  // namespace internal
}  // namespace idcal
