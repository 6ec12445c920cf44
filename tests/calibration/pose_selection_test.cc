// Observability-optimal pose selection: better calibrations from fewer poses on a synthetic robot,
// determinism, kept poses, every criterion beating random sets, exchange never worse, errors.
#include "idcal/calibration/pose_selection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "idcal/calibration/calibrator.h"
#include "idcal/core/error.h"
#include "idcal/core/random.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/synthetic_robot.h"

namespace idcal {
namespace {

class PoseSelection : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = CreateKinematicModel("mcpc", Ur10Geometry());
    candidates_ = RandomJointAngles(400, 6, -2.5, 2.5, 1);
  }
  std::vector<int> RandomRows(int count, uint64_t seed) const {
    Rng rng(seed);
    std::vector<int> rows = rng.Permutation(static_cast<int>(candidates_.rows()));
    rows.resize(count);
    return rows;
  }
  std::unique_ptr<KinematicModel> model_;
  Eigen::MatrixXd candidates_;
};

// Held-out RMS error [mm] of a calibration on the chosen rows of the candidates.
double HeldOutRms(const KinematicModel& model, const SyntheticRobot& truth, const Eigen::MatrixXd& q,
                  const std::vector<int>& rows, const PoseDataset& test) {
  const PoseDataset train = MeasureSyntheticPoses(model, truth.true_parameters, q(rows, Eigen::all), 0.05, 77);
  CalibratorOptions options;
  options.compute_covariance = false;
  const CalibrationSummary fit = Calibrate(model, train.q, train.measured, options);
  if (!fit.usable) return 1e9;
  const Eigen::MatrixXd p = model.Positions(fit.parameters, test.q);
  return std::sqrt((p - test.measured).rowwise().squaredNorm().mean());
}

TEST_F(PoseSelection, DOptimalPosesCalibrateBetterThanRandomOnesAtEqualNoise) {
  SyntheticRobotOptions synthetic;
  synthetic.seed = 3;
  const SyntheticRobot truth = MakeSyntheticRobot(*model_, synthetic, 1);
  const PoseDataset test =
      MeasureSyntheticPoses(*model_, truth.true_parameters, RandomJointAngles(300, 6, -2.5, 2.5, 2), 0.0, 1);
  PoseSelectionOptions options;
  options.count = 15;
  const PoseSelectionResult d = SelectPoses(*model_, model_->NominalParameters(), candidates_,
                                            Eigen::MatrixXd(), options);
  ASSERT_EQ(d.chosen.size(), 15u);
  const double optimal = HeldOutRms(*model_, truth, candidates_, d.chosen, test);
  double random = 0;
  const int draws = 10;
  for (int r = 0; r < draws; ++r) random += HeldOutRms(*model_, truth, candidates_, RandomRows(15, 100 + r), test);
  random /= draws;
  // Fewer poses suffice: 15 D-optimal ones beat 18 random ones on average (measured: 0.084 mm
  // against 0.091; random 15: 0.123, 20: 0.077).
  double random18 = 0;
  for (int r = 0; r < draws; ++r) random18 += HeldOutRms(*model_, truth, candidates_, RandomRows(18, 200 + r), test);
  random18 /= draws;
  std::printf("held-out RMS: D-optimal 15 poses %.4f mm, random 15 %.4f, random 18 %.4f\n", optimal,
              random, random18);
  EXPECT_LT(optimal, 0.75 * random);
  EXPECT_LT(optimal, random18);
}

// The set's criterion through the same free set and scaling as the selection.
double Score(const KinematicModel& model, const Eigen::MatrixXd& q, PoseCriterion criterion,
             const PoseSelectionResult& like) {
  return PoseSetCriterion(model, model.NominalParameters(), q, criterion, like.free, like.scale,
                          like.joint_scale);
}

TEST_F(PoseSelection, EveryCriterionBeatsRandomSetsOnItsOwnScoreAndIsDeterministic) {
  for (const auto& entry : PoseCriterionNames()) {
    PoseSelectionOptions options;
    options.criterion = entry.first;
    options.count = 20;
    const PoseSelectionResult a = SelectPoses(*model_, model_->NominalParameters(), candidates_,
                                              Eigen::MatrixXd(), options);
    const PoseSelectionResult b = SelectPoses(*model_, model_->NominalParameters(), candidates_,
                                              Eigen::MatrixXd(), options);
    EXPECT_EQ(a.chosen, b.chosen) << entry.second;
    ASSERT_EQ(a.criterion.size(), 20u);
    std::vector<int> sorted = a.chosen;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end()) << entry.second;
    const double chosen = Score(*model_, candidates_(a.chosen, Eigen::all), entry.first, a);
    for (int r = 0; r < 10; ++r) {
      const double random = Score(*model_, candidates_(RandomRows(20, 300 + r), Eigen::all), entry.first, a);
      EXPECT_GT(chosen, random) << entry.second << " draw " << r;
    }
  }
}

TEST_F(PoseSelection, ExchangeNeverMakesTheSetWorse) {
  for (PoseCriterion criterion : {PoseCriterion::kD, PoseCriterion::kE, PoseCriterion::kMaximin}) {
    PoseSelectionOptions greedy;
    greedy.criterion = criterion;
    greedy.count = 18;
    greedy.exchange = false;
    PoseSelectionOptions exchanged = greedy;
    exchanged.exchange = true;
    const PoseSelectionResult g = SelectPoses(*model_, model_->NominalParameters(), candidates_,
                                              Eigen::MatrixXd(), greedy);
    const PoseSelectionResult x = SelectPoses(*model_, model_->NominalParameters(), candidates_,
                                              Eigen::MatrixXd(), exchanged);
    EXPECT_EQ(g.exchanges, 0);
    EXPECT_GE(Score(*model_, candidates_(x.chosen, Eigen::all), criterion, x),
              Score(*model_, candidates_(g.chosen, Eigen::all), criterion, g) - 1e-12);
  }
}

// Sequential design: with 12 poses already measured, the 8 added ones complete them; the kept
// ones are not chosen again and the result beats adding 8 random ones.
TEST_F(PoseSelection, KeptPosesAreHonoured) {
  const Eigen::MatrixXd keep = candidates_.topRows(12);
  PoseSelectionOptions options;
  options.count = 8;
  const PoseSelectionResult r =
      SelectPoses(*model_, model_->NominalParameters(), candidates_.bottomRows(388), keep, options);
  ASSERT_EQ(r.chosen.size(), 8u);
  Eigen::MatrixXd all(20, 6);
  all << keep, candidates_.bottomRows(388)(r.chosen, Eigen::all);
  Eigen::MatrixXd random(20, 6);
  random << keep, candidates_.bottomRows(8);
  EXPECT_GT(Score(*model_, all, PoseCriterion::kD, r), Score(*model_, random, PoseCriterion::kD, r));
  // Without the kept poses the choice differs.
  const PoseSelectionResult alone = SelectPoses(*model_, model_->NominalParameters(),
                                                candidates_.bottomRows(388), Eigen::MatrixXd(), options);
  EXPECT_NE(alone.chosen, r.chosen);
  EXPECT_GT(r.criterion.front(), alone.criterion.front());  // 13 poses of information vs 1
}

TEST_F(PoseSelection, ImpossibleRequestsAreInputErrors) {
  PoseSelectionOptions options;
  options.count = 0;
  EXPECT_THROW(SelectPoses(*model_, model_->NominalParameters(), candidates_, Eigen::MatrixXd(), options),
               InputError);
  options.count = 401;
  EXPECT_THROW(SelectPoses(*model_, model_->NominalParameters(), candidates_, Eigen::MatrixXd(), options),
               InputError);
  options.count = 5;
  EXPECT_THROW(SelectPoses(*model_, model_->NominalParameters(), candidates_.leftCols(5),
                           Eigen::MatrixXd(), options),
               InputError);
  EXPECT_THROW(SelectPoses(*model_, model_->NominalParameters(), candidates_,
                           Eigen::MatrixXd::Zero(3, 4), options),
               InputError);
}

TEST_F(PoseSelection, PredictedStddevShrinksWithBetterPoses) {
  PoseSelectionOptions options;
  options.count = 20;
  const PoseSelectionResult d = SelectPoses(*model_, model_->NominalParameters(), candidates_,
                                            Eigen::MatrixXd(), options);
  IdentifiabilityReport a, b;
  const Eigen::VectorXd sd_d = PredictedParameterStddev(*model_, model_->NominalParameters(),
                                                        candidates_(d.chosen, Eigen::all), 0.05, &a);
  const Eigen::VectorXd sd_r = PredictedParameterStddev(
      *model_, model_->NominalParameters(), candidates_(RandomRows(20, 9), Eigen::all), 0.05, &b);
  EXPECT_EQ(a.rank, b.rank);
  EXPECT_LT(sd_d.sum(), sd_r.sum());
  EXPECT_GT(sd_d.maxCoeff(), 0.0);
  // Linear in the noise.
  IdentifiabilityReport c;
  const Eigen::VectorXd twice = PredictedParameterStddev(*model_, model_->NominalParameters(),
                                                         candidates_(d.chosen, Eigen::all), 0.1, &c);
  EXPECT_LT((twice - 2 * sd_d).cwiseAbs().maxCoeff(), 1e-12 * twice.maxCoeff() + 1e-15);
}

}  // namespace
}  // namespace idcal
