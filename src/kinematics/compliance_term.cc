// The error term "compliance": gravity torques from the link masses times a compliance per joint.
#include <cmath>
#include <memory>
#include <string>

#include "error_term_support.h"
#include "idcal/core/error.h"

namespace idcal {
namespace internal {
namespace {

class ComplianceTerm final : public TermBase {
 public:
  ComplianceTerm(const ErrorTermSpec& spec, const RobotGeometry& robot)
      : TermBase(spec, robot.NumJoints()), robot_(robot) {
    if (!robot.HasMasses()) {
      throw InputError("calibration.terms: compliance needs the link masses and centres of mass "
                       "of robot '" + robot.name + "' (its file has no `links`); gravity_shape "
                       "needs none");
    }
    if (spec.payload && !(spec.start > 0)) {
      throw InputError("calibration.terms: compliance with payload: true needs start > 0 (the "
                       "payload's columns are k_i times the lever arm and vanish at k = 0)");
    }
    if (spec.gravity.norm() < 1e-9) throw InputError("calibration.terms: gravity direction is zero");
    gravity_ = spec.gravity.normalized();
    joints_ = CheckedJoints(spec, n_, Range(2, n_));
    for (int j : joints_) Add("k" + std::to_string(j), ParameterUnit::kRadianPerNewtonMetre, spec.start);
    if (spec.payload) {
      payload_ = NumParameters();
      Add("payload_mass", ParameterUnit::kKilogram, robot.payload.mass);
      Add("payload_cx", ParameterUnit::kMillimetre, robot.payload.com(0));
      Add("payload_cy", ParameterUnit::kMillimetre, robot.payload.com(1));
      Add("payload_cz", ParameterUnit::kMillimetre, robot.payload.com(2));
      robot_.payload = LinkInertia();  // the parameters carry it
    }
  }

  void Offsets(const double* theta, const double* q, double* dq, double* jacobian) const override {
    ZeroJacobian(jacobian);
    const GravityFrames f = FramesAt(robot_, q);
    const int m = NumParameters();
    Eigen::Vector3d payload_com = Eigen::Vector3d::Zero();
    double payload_mass = 0.0;
    if (payload_ >= 0) {
      payload_mass = theta[payload_];
      payload_com = f.flange * Eigen::Vector3d(theta[payload_ + 1], theta[payload_ + 2],
                                               theta[payload_ + 3]);
    }
    for (size_t c = 0; c < joints_.size(); ++c) {
      const int i = joints_[c] - 1;
      const Eigen::Vector3d w = TorqueArm(gravity_, f.axis[i]);
      double tau = LinkTorque(robot_, f, i, w);
      if (payload_ >= 0) tau += payload_mass * (payload_com - f.origin[i]).dot(w);
      dq[i] += theta[c] * tau;
      if (jacobian == nullptr) continue;
      double* row = jacobian + i * m;
      row[c] = tau;
      if (payload_ >= 0) {
        row[payload_] = theta[c] * (payload_com - f.origin[i]).dot(w);
        const Eigen::Vector3d dc = theta[c] * payload_mass * (f.flange.linear().transpose() * w);
        for (int a = 0; a < 3; ++a) row[payload_ + 1 + a] = dc(a);
      }
    }
  }

  std::unique_ptr<JointErrorTerm> Clone() const override {
    return std::make_unique<ComplianceTerm>(*this);
  }

 private:
  RobotGeometry robot_;
  Eigen::Vector3d gravity_;
  int payload_ = -1;
};

}  // namespace

std::unique_ptr<JointErrorTerm> NewComplianceTerm(const ErrorTermSpec& spec,
                                                  const RobotGeometry& robot) {
  return std::make_unique<ComplianceTerm>(spec, robot);
}

}  // namespace internal
}  // namespace idcal
