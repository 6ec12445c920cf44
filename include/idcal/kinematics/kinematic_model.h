// The interface every kinematic error model implements (DH, M-DH, POE, CPC, MCPC).
//
// A model is an immutable description: it maps a parameter vector and a joint vector to the
// position of the measured tool point in the robot base frame. It keeps no mutable state, so one
// model can serve many threads. Parameters are laid out as
//   [ base correction (6) | model-specific joint/link parameters | tool point (3) ]
// and named, with units, by Parameters(). Today a model has one parameter block; further blocks
// (e.g. joint compliances for an elasto-geometric model) will be appended to the layout, with
// BlockSizes() telling the solver where each block starts.
#ifndef IDCAL_KINEMATICS_KINEMATIC_MODEL_H_
#define IDCAL_KINEMATICS_KINEMATIC_MODEL_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ceres {
class CostFunction;
}

namespace idcal {

enum class ParameterUnit { kMillimetre, kRadian, kDimensionless };
const char* ParameterUnitToString(ParameterUnit unit);

struct ParameterInfo {
  std::string name;  // unique within a model, e.g. "a2", "base_rz", "tool_x"
  ParameterUnit unit = ParameterUnit::kMillimetre;
};

class KinematicModel {
 public:
  virtual ~KinematicModel() = default;

  // Factory name of the model: "dh", "mdh", "poe", "cpc", "mcpc".
  virtual const std::string& Name() const = 0;
  // Name of the robot geometry the nominal parameters came from.
  virtual const std::string& RobotName() const = 0;
  virtual int NumJoints() const = 0;
  virtual const std::vector<ParameterInfo>& Parameters() const = 0;
  int NumParameters() const { return static_cast<int>(Parameters().size()); }
  // Sizes of the parameter blocks, in layout order; they sum to NumParameters().
  virtual std::vector<int> BlockSizes() const { return {NumParameters()}; }
  virtual const Eigen::VectorXd& NominalParameters() const = 0;
  // Parameter indices in the order the identifiability rule prefers to keep them free (most
  // wanted first). Redundant parameters late in this list are the ones that get fixed.
  virtual std::vector<int> IdentificationPriority() const = 0;

  // Tool-point position [mm] in the base frame. params has NumParameters() entries, q
  // NumJoints() entries [rad].
  virtual Eigen::Vector3d Position(const double* params, const double* q) const = 0;

  // Ceres residual  r = Position(params, q) - measured  (3 values) over the parameter blocks of
  // BlockSizes(), differentiated by automatic differentiation through the model's templated
  // forward kinematics. The caller owns the result (a ceres::Problem takes it over).
  virtual ceres::CostFunction* NewPositionResidual(const Eigen::VectorXd& q,
                                                   const Eigen::Vector3d& measured) const = 0;

  virtual std::unique_ptr<KinematicModel> Clone() const = 0;

  // Convenience forms; throw std::invalid_argument on a size mismatch.
  Eigen::Vector3d Position(const Eigen::VectorXd& params, const Eigen::VectorXd& q) const;
  // One row per row of q (m x NumJoints()) -> m x 3.
  Eigen::MatrixXd Positions(const Eigen::VectorXd& params, const Eigen::MatrixXd& q) const;
  // J_p_params (3 x NumParameters()) by automatic differentiation.
  Eigen::MatrixXd PositionJacobian(const Eigen::VectorXd& params, const Eigen::VectorXd& q) const;
  // Index of the parameter with this name, or -1.
  int FindParameter(const std::string& name) const;
};

}  // namespace idcal

#endif  // IDCAL_KINEMATICS_KINEMATIC_MODEL_H_
