// The pipeline rule (campaign_selection.h): its one-pose updates against the variance computed
// from scratch, its use of what was measured, its input checks, and that it calibrates better
// than random poses on a synthetic robot.
#include "idcal/calibration/campaign_selection.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "idcal/calibration/calibrator.h"
#include "idcal/core/error.h"
#include "idcal/core/random.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/synthetic_robot.h"
#include "../../src/calibration/pose_rows.h"

namespace idcal {
namespace {

class CampaignSelection : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = CreateKinematicModel("mcpc", Ur10Geometry());
    candidates_ = RandomJointAngles(300, 6, -2.5, 2.5, 1);
    workspace_ = RandomJointAngles(200, 6, -2.5, 2.5, 2);
    measured_ = RandomJointAngles(8, 6, -2.5, 2.5, 3);
  }
  std::unique_ptr<KinematicModel> model_;
  Eigen::MatrixXd candidates_, workspace_, measured_;
};

// The mean predicted variance at the workspace of the measured poses plus `chosen`, computed
// from scratch: geometry as the header defines it, the residual as a GP posterior.
double FromScratch(const KinematicModel& model, const Eigen::MatrixXd& candidates,
                   const Eigen::MatrixXd& measured, const Eigen::MatrixXd& workspace,
                   const std::vector<int>& chosen, const PipelineSelectionOptions& o) {
  const Eigen::VectorXd params = model.NominalParameters();
  std::vector<int> free;
  Eigen::VectorXd scale;
  internal::PoolScaling(model, params, candidates, o.identifiability, &free, &scale);
  Eigen::MatrixXd q(measured.rows() + static_cast<Eigen::Index>(chosen.size()), 6);
  q << measured, candidates(chosen, Eigen::all);
  const double noise2 = o.noise_mm * o.noise_mm;
  const Eigen::MatrixXd A = internal::ScaledRows(model, params, q, free, scale);
  const Eigen::Index f = A.cols();
  const Eigen::MatrixXd H = A.transpose() * A / noise2 +
                            Eigen::MatrixXd::Identity(f, f) * o.prior_weight /
                                (static_cast<double>(candidates.rows()) * noise2);
  const Eigen::MatrixXd Ar = internal::ScaledRows(model, params, workspace, free, scale);
  const double geometry =
      (Ar * H.ldlt().solve(Ar.transpose())).trace() / static_cast<double>(Ar.rows());
  // Residual: GP posterior variance at the workspace.
  Eigen::MatrixXd all(workspace.rows() + candidates.rows(), 6);
  all << workspace, candidates;
  Eigen::VectorXd range = all.colwise().maxCoeff() - all.colwise().minCoeff();
  const auto z = [&](const Eigen::MatrixXd& x) -> Eigen::MatrixXd {
    return x.array().rowwise() / range.transpose().array();
  };
  const double s2 = o.residual_std_mm * o.residual_std_mm, l2 = o.length_scale * o.length_scale;
  const Eigen::MatrixXd Zq = z(q), Zw = z(workspace);
  const auto k = [&](const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& b) {
    return s2 * std::exp(-0.5 * (a - b).squaredNorm() / l2);
  };
  Eigen::MatrixXd K(Zq.rows(), Zq.rows()), Kw(Zq.rows(), Zw.rows());
  for (Eigen::Index i = 0; i < Zq.rows(); ++i) {
    for (Eigen::Index j = 0; j < Zq.rows(); ++j) K(i, j) = k(Zq.row(i), Zq.row(j)) + (i == j ? noise2 : 0);
    for (Eigen::Index j = 0; j < Zw.rows(); ++j) Kw(i, j) = k(Zq.row(i), Zw.row(j));
  }
  const double residual =
      s2 - (Kw.array() * K.ldlt().solve(Kw).array()).colwise().sum().mean();
  return geometry + residual;
}

TEST_F(CampaignSelection, OnePoseUpdatesEqualTheVarianceComputedFromScratch) {
  PipelineSelectionOptions options;
  options.count = 12;
  options.residual_std_mm = 0.2;
  const PipelineSelectionResult r = SelectPosesForPipeline(
      *model_, model_->NominalParameters(), candidates_, measured_, workspace_, options);
  ASSERT_EQ(r.chosen.size(), 12u);
  for (size_t k = 0; k < r.chosen.size(); ++k) {
    const std::vector<int> prefix(r.chosen.begin(), r.chosen.begin() + k + 1);
    const double expected =
        std::sqrt(FromScratch(*model_, candidates_, measured_, workspace_, prefix, options));
    EXPECT_NEAR(r.predicted_std_mm[k], expected, 1e-6 * expected) << "after " << k + 1;
    if (k > 0) {
      EXPECT_LE(r.predicted_std_mm[k], r.predicted_std_mm[k - 1] + 1e-12);
    }
  }
  EXPECT_NEAR(r.initial_std_mm,
              std::sqrt(FromScratch(*model_, candidates_, measured_, workspace_, {}, options)),
              1e-6 * r.initial_std_mm);
  // Each pick is the best single addition: no other candidate gives a lower variance.
  const double first = FromScratch(*model_, candidates_, measured_, workspace_, {r.chosen[0]}, options);
  for (int c = 0; c < candidates_.rows(); c += 7) {
    EXPECT_GE(FromScratch(*model_, candidates_, measured_, workspace_, {c}, options), first - 1e-9);
  }
}

TEST_F(CampaignSelection, WhatWasMeasuredChangesWhatComesNext) {
  PipelineSelectionOptions options;
  options.count = 5;
  options.residual_std_mm = 0.3;
  const auto chosen = [&](const Eigen::MatrixXd& measured) {
    return SelectPosesForPipeline(*model_, model_->NominalParameters(), candidates_, measured,
                                  workspace_, options)
        .chosen;
  };
  const std::vector<int> none = chosen(Eigen::MatrixXd(0, 6));
  const std::vector<int> after = chosen(candidates_(none, Eigen::all));
  for (int c : none) EXPECT_EQ(std::count(after.begin(), after.end(), c), 0) << c;
  EXPECT_NE(chosen(measured_), none);
}

TEST_F(CampaignSelection, BadInputIsRefused) {
  PipelineSelectionOptions options;
  options.count = 0;
  const Eigen::VectorXd p = model_->NominalParameters();
  EXPECT_THROW(SelectPosesForPipeline(*model_, p, candidates_, measured_, workspace_, options),
               InputError);
  options.count = 3;
  EXPECT_THROW(SelectPosesForPipeline(*model_, p, candidates_.leftCols(5), measured_, workspace_,
                                      options),
               InputError);
  EXPECT_THROW(SelectPosesForPipeline(*model_, p, candidates_, measured_, Eigen::MatrixXd(0, 6),
                                      options),
               InputError);
  options.noise_mm = 0;
  EXPECT_THROW(SelectPosesForPipeline(*model_, p, candidates_, measured_, workspace_, options),
               InputError);
}

// On a synthetic robot with known errors, 30 poses by the rule calibrate better at the workspace
// than 30 random ones (mean over 10 random draws).
TEST_F(CampaignSelection, ChosenPosesCalibrateBetterThanRandomOnes) {
  SyntheticRobotOptions synthetic;
  synthetic.seed = 5;
  const SyntheticRobot truth = MakeSyntheticRobot(*model_, synthetic, 1);
  const PoseDataset test = MeasureSyntheticPoses(*model_, truth.true_parameters, workspace_, 0.0, 9);
  const auto held_out = [&](const std::vector<int>& rows) {
    const PoseDataset train =
        MeasureSyntheticPoses(*model_, truth.true_parameters, candidates_(rows, Eigen::all), 0.05, 77);
    CalibratorOptions options;
    options.compute_covariance = false;
    const CalibrationSummary fit = Calibrate(*model_, train.q, train.measured, options);
    const Eigen::MatrixXd p = model_->Positions(fit.parameters, test.q);
    return std::sqrt((p - test.measured).rowwise().squaredNorm().mean());
  };
  PipelineSelectionOptions options;
  options.count = 30;
  const double chosen = held_out(SelectPosesForPipeline(*model_, model_->NominalParameters(),
                                                        candidates_, Eigen::MatrixXd(0, 6),
                                                        workspace_, options)
                                     .chosen);
  double random = 0;
  for (uint64_t seed = 0; seed < 10; ++seed) {
    Rng rng(seed);
    std::vector<int> rows = rng.Permutation(static_cast<int>(candidates_.rows()));
    rows.resize(30);
    random += held_out(rows) / 10;
  }
  EXPECT_LT(chosen, random);
}

}  // namespace
}  // namespace idcal
