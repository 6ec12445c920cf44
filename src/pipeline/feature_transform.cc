#include "idcal/pipeline/feature_transform.h"

#include <functional>
#include <utility>

#include <cmath>

#include "idcal/core/error.h"
#include "idcal/core/fields.h"
#include "idcal/kinematics/error_terms.h"

namespace idcal {
namespace {

// q: the joint angles.
class JointAngles final : public FeatureTransform {
 public:
  const std::string& Name() const override { return name_; }
  Eigen::MatrixXd Compute(const PoseDataset& data, const FeatureContext&) const override {
    return data.q;
  }
  std::vector<std::string> ColumnNames(const PoseDataset& data,
                                       const FeatureContext&) const override {
    std::vector<std::string> names;
    for (int j = 1; j <= data.NumJoints(); ++j) names.push_back("q" + std::to_string(j));
    return names;
  }

 private:
  std::string name_ = "q";
};

// extra:NAME: one numeric column the poses carry besides q and the measurements (temperature).
class ExtraColumn final : public FeatureTransform {
 public:
  explicit ExtraColumn(std::string column) : name_(kExtraFeaturePrefix + column), column_(std::move(column)) {}
  const std::string& Name() const override { return name_; }
  Eigen::MatrixXd Compute(const PoseDataset& data, const FeatureContext&) const override {
    const int index = data.FindExtra(column_);
    if (index < 0) {
      std::string have;
      for (const std::string& n : data.extra_names) have += (have.empty() ? "" : ", ") + n;
      throw InputError(data.source, 1, column_,
                       "feature '" + name_ + "': the poses have no extra column '" + column_ +
                           "' (they have: " + (have.empty() ? "none" : have) + ")");
    }
    return data.extra.col(index);
  }
  std::vector<std::string> ColumnNames(const PoseDataset&, const FeatureContext&) const override {
    return {column_};
  }

 private:
  std::string name_, column_;
};

// gravity_torques: the gravity torque [N m] about every joint at the commanded q, from the
// pipeline robot's link masses and centres (error_terms.h): what a compliant joint deflects by.
class GravityTorqueFeatures final : public FeatureTransform {
 public:
  const std::string& Name() const override { return name_; }
  Eigen::MatrixXd Compute(const PoseDataset& data, const FeatureContext& context) const override {
    const RobotGeometry& robot = Robot(context);
    Eigen::MatrixXd out(data.NumPoses(), data.NumJoints());
    for (int i = 0; i < data.NumPoses(); ++i) {
      out.row(i) = GravityTorques(robot, data.q.row(i).transpose()).transpose();
    }
    return out;
  }
  std::vector<std::string> ColumnNames(const PoseDataset& data,
                                       const FeatureContext&) const override {
    std::vector<std::string> names;
    for (int j = 1; j <= data.NumJoints(); ++j) names.push_back("tau" + std::to_string(j));
    return names;
  }

 private:
  const RobotGeometry& Robot(const FeatureContext& context) const {
    if (context.robot == nullptr || !context.robot->HasMasses()) {
      throw InputError("feature 'gravity_torques' needs the link masses of the robot (its file "
                       "has no `links`)");
    }
    return *context.robot;
  }
  std::string name_ = "gravity_torques";
};

// joint_sum_trig: sin and cos of every joint angle and of the partial sums q2 + ... + qk
// (k = 3..n), the arguments of the gravity terms of an arm whose first axis is vertical.
class JointSumTrig final : public FeatureTransform {
 public:
  const std::string& Name() const override { return name_; }
  Eigen::MatrixXd Compute(const PoseDataset& data, const FeatureContext&) const override {
    const int n = data.NumJoints();
    const int width = 2 * n + 2 * std::max(0, n - 2);
    Eigen::MatrixXd out(data.NumPoses(), width);
    for (int i = 0; i < data.NumPoses(); ++i) {
      int c = 0;
      for (int j = 0; j < n; ++j) {
        out(i, c++) = std::sin(data.q(i, j));
        out(i, c++) = std::cos(data.q(i, j));
      }
      double sum = n > 1 ? data.q(i, 1) : 0.0;
      for (int k = 2; k < n; ++k) {
        sum += data.q(i, k);
        out(i, c++) = std::sin(sum);
        out(i, c++) = std::cos(sum);
      }
    }
    return out;
  }
  std::vector<std::string> ColumnNames(const PoseDataset& data,
                                       const FeatureContext&) const override {
    std::vector<std::string> names;
    const int n = data.NumJoints();
    for (int j = 1; j <= n; ++j) {
      names.push_back("sin_q" + std::to_string(j));
      names.push_back("cos_q" + std::to_string(j));
    }
    for (int k = 3; k <= n; ++k) {
      names.push_back("sin_q2_" + std::to_string(k));
      names.push_back("cos_q2_" + std::to_string(k));
    }
    return names;
  }

 private:
  std::string name_ = "joint_sum_trig";
};

using Creator = std::function<std::unique_ptr<FeatureTransform>()>;

struct Entry {
  std::string first;  // the name
  Creator second;
  std::string brief;  // for the documentation
};

const std::vector<Entry>& Table() {
  static const std::vector<Entry> table = {
      {"q", [] { return std::make_unique<JointAngles>(); }, "the joint angles [rad]"},
      {"gravity_torques", [] { return std::make_unique<GravityTorqueFeatures>(); },
       "the gravity torque about each joint [N m] from the robot file's masses at the commanded q"},
      {"joint_sum_trig", [] { return std::make_unique<JointSumTrig>(); },
       "sin and cos of each q_i and of the sums q2 + ... + qk of the parallel joints"},
      {"temperature", [] { return std::make_unique<ExtraColumn>("temperature"); },
       "the poses' temperature column, as extra:temperature"},
  };
  return table;
}

}  // namespace

std::vector<std::string> FeatureTransformNames() {
  std::vector<std::string> names;
  for (const auto& entry : Table()) names.push_back(entry.first);
  names.push_back(std::string(kExtraFeaturePrefix) + "<column>");
  return names;
}

std::string DescribeFeatures() {
  std::string out;
  for (const auto& entry : Table()) {
    out += (out.empty() ? "" : "; ") + entry.first + " (" + entry.brief + ")";
  }
  return out + "; " + kExtraFeaturePrefix + "<column> (an extra numeric column of the poses, e.g. "
               "extra:temperature, read through a data dialect)";
}

std::string CheckFeatureName(const std::string& name) {
  if (name.rfind(kExtraFeaturePrefix, 0) == 0) {
    return name.size() > std::string(kExtraFeaturePrefix).size() ? "" : "extra: needs a column name";
  }
  for (const auto& entry : Table()) {
    if (entry.first == name) return "";
  }
  return "unknown feature '" + name + "' (valid: " + JoinNames(FeatureTransformNames()) + ")";
}

std::unique_ptr<FeatureTransform> CreateFeatureTransform(const std::string& name) {
  const std::string problem = CheckFeatureName(name);
  if (!problem.empty()) throw InputError(problem);
  if (name.rfind(kExtraFeaturePrefix, 0) == 0) {
    return std::make_unique<ExtraColumn>(name.substr(std::string(kExtraFeaturePrefix).size()));
  }
  for (const auto& entry : Table()) {
    if (entry.first == name) return entry.second();
  }
  throw std::logic_error("feature table");
}

Eigen::MatrixXd ComputeFeatures(const std::vector<std::string>& names, const PoseDataset& data,
                                const FeatureContext& context) {
  std::vector<Eigen::MatrixXd> blocks;
  Eigen::Index width = 0;
  for (const std::string& name : names) {
    blocks.push_back(CreateFeatureTransform(name)->Compute(data, context));
    width += blocks.back().cols();
  }
  Eigen::MatrixXd out(data.NumPoses(), width);
  Eigen::Index column = 0;
  for (const Eigen::MatrixXd& block : blocks) {
    out.middleCols(column, block.cols()) = block;
    column += block.cols();
  }
  return out;
}

}  // namespace idcal
