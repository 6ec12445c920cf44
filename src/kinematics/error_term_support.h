// What the joint error terms (error_terms.h) share: their base class, the joint list of a spec,
// and the gravity torques of a robot's links. Internal to idcal::kinematics; one file per term
// (compliance_term.cc, gravity_shape_term.cc, harmonics_term.cc).
#ifndef IDCAL_SRC_KINEMATICS_ERROR_TERM_SUPPORT_H_
#define IDCAL_SRC_KINEMATICS_ERROR_TERM_SUPPORT_H_

#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "idcal/kinematics/error_terms.h"
#include "idcal/kinematics/robot_geometry.h"

namespace idcal {
namespace internal {

// The nominal chain at q: axis and origin of every joint, every link's centre of mass and the
// flange frame, in the base frame [mm].
struct GravityFrames {
  std::vector<Eigen::Vector3d> axis, origin, com;
  Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();
};
GravityFrames FramesAt(const RobotGeometry& robot, const double* q);

// w_i = g0 (g x z_i) / 1000: tau_i = m (c - o_i) . w_i [N m] for a mass m [kg] at c [mm].
Eigen::Vector3d TorqueArm(const Eigen::Vector3d& gravity, const Eigen::Vector3d& axis);

// Torque [N m] about joint i (0-based) of the links beyond it and the payload of `robot`, with
// TorqueArm w of that joint.
double LinkTorque(const RobotGeometry& robot, const GravityFrames& f, int i,
                  const Eigen::Vector3d& w);

// The spec's joints (1-based, ascending; `defaults` when it names none). Throws InputError on a
// joint the n-joint robot does not have, a repeated one, or none.
std::vector<int> CheckedJoints(const ErrorTermSpec& spec, int n, std::vector<int> defaults);
// from, from + 1, ..., to.
std::vector<int> Range(int from, int to);

class TermBase : public JointErrorTerm {
 public:
  TermBase(ErrorTermSpec spec, int num_joints) : spec_(std::move(spec)), n_(num_joints) {}
  const ErrorTermSpec& Spec() const override { return spec_; }
  const std::vector<ParameterInfo>& Parameters() const override { return params_; }
  Eigen::VectorXd NominalParameters() const override { return nominal_; }

 protected:
  void Add(const std::string& name, ParameterUnit unit, double nominal = 0.0) {
    params_.push_back({name, unit});
    nominal_.conservativeResize(nominal_.size() + 1);
    nominal_(nominal_.size() - 1) = nominal;
  }
  // Clears the n x m Jacobian.
  void ZeroJacobian(double* jacobian) const {
    if (jacobian != nullptr) std::fill(jacobian, jacobian + n_ * NumParameters(), 0.0);
  }

  ErrorTermSpec spec_;
  int n_;
  std::vector<int> joints_;  // 1-based, ascending
  std::vector<ParameterInfo> params_;
  Eigen::VectorXd nominal_;
};

// The terms, one file each.
std::unique_ptr<JointErrorTerm> NewComplianceTerm(const ErrorTermSpec& spec,
                                                  const RobotGeometry& robot);
std::unique_ptr<JointErrorTerm> NewGravityShapeTerm(const ErrorTermSpec& spec, int num_joints);
std::unique_ptr<JointErrorTerm> NewHarmonicsTerm(const ErrorTermSpec& spec, int num_joints);
std::unique_ptr<JointErrorTerm> NewJointMapTerm(const ErrorTermSpec& spec, int num_joints);

}  // namespace internal
}  // namespace idcal

#endif  // IDCAL_SRC_KINEMATICS_ERROR_TERM_SUPPORT_H_
