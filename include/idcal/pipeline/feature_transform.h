// Input features of a residual learner, computed per pose from the pose's own columns: nothing is
// fitted, so a transform sees training and test poses alike and cannot leak. A learner names its
// features in YAML (`learners: [{name: gbdt, features: [q]}]`); the columns of the named
// transforms are concatenated in that order.
#ifndef IDCAL_PIPELINE_FEATURE_TRANSFORM_H_
#define IDCAL_PIPELINE_FEATURE_TRANSFORM_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "idcal/data/dataset.h"
#include "idcal/kinematics/robot_geometry.h"

namespace idcal {

// What a transform may use besides the poses: the robot of the pipeline.
struct FeatureContext {
  const RobotGeometry* robot = nullptr;
};

class FeatureTransform {
 public:
  virtual ~FeatureTransform() = default;
  // Factory name ("q", ...).
  virtual const std::string& Name() const = 0;
  // n x Width(data) features of the poses of `data`.
  virtual Eigen::MatrixXd Compute(const PoseDataset& data, const FeatureContext& context) const = 0;
  // One name per column, e.g. "q1".."q6".
  virtual std::vector<std::string> ColumnNames(const PoseDataset& data,
                                               const FeatureContext& context) const = 0;
};

// The prefix of the features that are an extra column of the poses: "extra:temperature".
constexpr char kExtraFeaturePrefix[] = "extra:";

// "q" (the joint angles, rad): the paper's input; "gravity_torques" (N m per joint, from the
// robot's masses at the commanded q); "joint_sum_trig" (sin, cos of each q_i and of q2 + .. + qk);
// "temperature" (= extra:temperature); "extra:<column>" (for the documentation): an extra numeric column the poses carry (e.g.
// extra:temperature, read through a data dialect).
std::vector<std::string> FeatureTransformNames();
// Every feature with what it is: "q (the joint angles [rad]); gravity_torques (...); ...", from
// the registry (the documentation of learners[].features).
std::string DescribeFeatures();
// "" when `name` is a feature (q, or extra: with a column name), else what is wrong.
std::string CheckFeatureName(const std::string& name);
// Throws InputError on an unknown name, listing the valid ones.
std::unique_ptr<FeatureTransform> CreateFeatureTransform(const std::string& name);

// The named transforms' columns side by side (n x total width). Throws InputError when a
// transform cannot be computed from the data (a missing column).
Eigen::MatrixXd ComputeFeatures(const std::vector<std::string>& names, const PoseDataset& data,
                                const FeatureContext& context);

}  // namespace idcal

#endif  // IDCAL_PIPELINE_FEATURE_TRANSFORM_H_
