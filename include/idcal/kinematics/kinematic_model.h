// The interface every kinematic error model implements (DH, M-DH, POE, CPC, MCPC).
//
// A model is an immutable description: it maps a parameter vector and a joint vector to the
// measured frame of the tool in the robot base frame. It keeps no mutable state, so one model can
// serve many threads. Parameters are laid out as
//   [ base correction (6) | model-specific joint/link parameters |
//     tool point 1 (3) ... tool point k (3) | tool rotation (3, with orientation) ]
// and named, with units, by Parameters(). What is measured per pose (how many tool points, and
// whether the orientation) is the model's MeasurementLayout, fixed at construction. Further blocks
// (e.g. joint compliances for an elasto-geometric model) will be appended to the layout, with
// BlockSizes() telling the solver where each block starts.
//
// Every model is a chain  F(q) = Base * L_1(q_1) * ... * L_n(q_n)  of one transform per joint
// ("the last frame": DH frame n for the DH family; the base frame at q = 0 for POE, whose tool
// points are given there). Tool point k is t_k in that frame, p_k = F(q) t_k, and the measured
// orientation is  R(q) = F(q).R * R_tool0 * Rz(tool_rz) Ry(tool_ry) Rx(tool_rx), where R_tool0 is
// the nominal tool orientation (fixed at construction) and tool_r* a correction (nominal 0).
//
// Residual of one pose (Evaluate, NewResidual): the point residuals  w_k ∘ (p_k - p_meas_k)  then,
// with orientation,  w_r ∘ log(R_meas R(q)^T)  (angle-axis vector, rad), with per-component weights
// from the observation. Its Jacobian is analytic: one small forward-mode pass per joint over the
// joint's own link parameters, combined with prefix and suffix products of the chain
// (O(n) per pose). NewAutoDiffPositionResidual differentiates the whole position by Ceres'
// dynamic autodiff instead; it is the reference the analytic Jacobian is tested against.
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

enum class ParameterUnit {
  kMillimetre,
  kRadian,
  kDimensionless,
  kRadianPerNewtonMetre,  // a joint compliance
  kKilogram,              // a payload mass
};
const char* ParameterUnitToString(ParameterUnit unit);

struct ParameterInfo {
  std::string name;  // unique within a model, e.g. "a2", "base_rz", "tool_x"
  ParameterUnit unit = ParameterUnit::kMillimetre;
};

// What one measured pose holds.
struct MeasurementLayout {
  int points = 1;            // measured points on the tool (reflectors), >= 1
  bool orientation = false;  // the orientation of the tool frame is measured (6-DoF probe)

  int NumResiduals() const { return 3 * points + (orientation ? 3 : 0); }
  bool operator==(const MeasurementLayout& o) const {
    return points == o.points && orientation == o.orientation;
  }
  bool operator!=(const MeasurementLayout& o) const { return !(*this == o); }
};

// One measured pose, as the residual compares it with the model.
struct PoseObservation {
  Eigen::VectorXd q;                                 // NumJoints() [rad]
  Eigen::Matrix<double, Eigen::Dynamic, 3> points;   // layout.points x 3 [mm]
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // measured orientation
  // Weights multiplying each residual component: points x 3 (empty = 1), and the orientation's
  // (mm per rad, or 1/sigma when residuals are whitened).
  Eigen::Matrix<double, Eigen::Dynamic, 3> point_weights;
  Eigen::Vector3d rotation_weights = Eigen::Vector3d::Ones();
};

class KinematicModel {
 public:
  virtual ~KinematicModel() = default;

  // Factory name of the model: "dh", "mdh", "poe", "cpc", "mcpc".
  virtual const std::string& Name() const = 0;
  // Name of the robot geometry the nominal parameters came from.
  virtual const std::string& RobotName() const = 0;
  virtual int NumJoints() const = 0;
  virtual const MeasurementLayout& Layout() const = 0;
  virtual const std::vector<ParameterInfo>& Parameters() const = 0;
  int NumParameters() const { return static_cast<int>(Parameters().size()); }
  // Sizes of the parameter blocks, in layout order; they sum to NumParameters().
  virtual std::vector<int> BlockSizes() const { return {NumParameters()}; }
  virtual const Eigen::VectorXd& NominalParameters() const = 0;
  // Parameter indices in the order the identifiability rule prefers to keep them free (most
  // wanted first). Redundant parameters late in this list are the ones that get fixed.
  virtual std::vector<int> IdentificationPriority() const = 0;
  // Index of the first parameter of tool point k (0-based), and of tool_rx (-1 without
  // orientation).
  virtual int ToolPointIndex(int k) const = 0;
  virtual int ToolRotationIndex() const = 0;
  // The nominal tool orientation R_tool0 in the last frame.
  virtual const Eigen::Matrix3d& NominalToolRotation() const = 0;

  // Tool point k [mm] in the base frame. params has NumParameters() entries, q NumJoints()
  // entries [rad].
  virtual Eigen::Vector3d Point(const double* params, const double* q, int k) const = 0;
  Eigen::Vector3d Position(const double* params, const double* q) const {
    return Point(params, q, 0);
  }
  // The last frame F(q) (rotation and origin [mm]) in the base frame: the tool points of the
  // parameter vector are given in it.
  virtual void LastFrame(const double* params, const double* q, Eigen::Matrix3d* rotation,
                         Eigen::Vector3d* origin) const = 0;
  // The orientation R(q) of the measured tool frame (R_tool0 and the tool rotation correction
  // when the layout has orientation, R_tool0 alone otherwise).
  virtual Eigen::Matrix3d Orientation(const double* params, const double* q) const = 0;

  // The residual of one pose (Layout().NumResiduals() values, see the file comment) and, when
  // jacobian is not null, its derivative by the parameters (row-major, NumResiduals() x
  // NumParameters()).
  virtual void Evaluate(const double* params, const PoseObservation& observation,
                        double* residual, double* jacobian) const = 0;
  // Evaluate, and in `joint_jacobian` (not null; row-major, NumResiduals() x NumJoints()) the
  // derivative of the residual by the joint angles at observation.q: what a joint-space error
  // term (error_terms.h) chains with. `jacobian` may be null. The chain models compute it
  // analytically; this default by central differences of Evaluate.
  virtual void EvaluateWithJoints(const double* params, const PoseObservation& observation,
                                  double* residual, double* jacobian,
                                  double* joint_jacobian) const;
  // A Ceres cost function over BlockSizes() computing Evaluate, holding its own copy of the
  // model. The caller owns the result (a ceres::Problem takes it over). Throws
  // std::invalid_argument on an observation of the wrong shape.
  ceres::CostFunction* NewResidual(const PoseObservation& observation) const;
  // Ceres residual  r = Position(params, q) - measured  (3 values) differentiated by dynamic
  // automatic differentiation through the model's templated forward kinematics: the reference
  // for tests of the analytic Jacobian.
  virtual ceres::CostFunction* NewAutoDiffPositionResidual(const Eigen::VectorXd& q,
                                                           const Eigen::Vector3d& measured) const = 0;

  virtual std::unique_ptr<KinematicModel> Clone() const = 0;

  // Convenience forms; throw std::invalid_argument on a size mismatch.
  Eigen::Vector3d Position(const Eigen::VectorXd& params, const Eigen::VectorXd& q) const;
  // One row per row of q (m x NumJoints()) -> m x 3, tool point k.
  Eigen::MatrixXd Positions(const Eigen::VectorXd& params, const Eigen::MatrixXd& q,
                            int k = 0) const;
  // J_p_params (3 x NumParameters()) of tool point 1, analytic.
  Eigen::MatrixXd PositionJacobian(const Eigen::VectorXd& params, const Eigen::VectorXd& q) const;
  // The same by Ceres autodiff (NewAutoDiffPositionResidual), for tests.
  Eigen::MatrixXd AutoDiffPositionJacobian(const Eigen::VectorXd& params,
                                           const Eigen::VectorXd& q) const;
  // Index of the parameter with this name, or -1.
  int FindParameter(const std::string& name) const;
  // Throws std::invalid_argument unless the observation fits the layout and joint count.
  void CheckObservation(const PoseObservation& observation) const;
};

// The cost function of KinematicModel::NewResidual sharing `model` (one copy for the many
// residuals of a problem).
ceres::CostFunction* NewModelResidual(std::shared_ptr<const KinematicModel> model,
                                      const PoseObservation& observation);

// The angle-axis vector of a rotation matrix (log map), |result| in [0, pi].
Eigen::Vector3d RotationLog(const Eigen::Matrix3d& rotation);
// Its inverse (Rodrigues).
Eigen::Matrix3d RotationExp(const Eigen::Vector3d& rotation_vector);

}  // namespace idcal

#endif  // IDCAL_KINEMATICS_KINEMATIC_MODEL_H_
