// GPR on few, small residuals: on 42 UR10 poses the maximum-likelihood fit of the calibration
// residuals mostly ends on a bound (some length scale at 1e3 input stds: the input is dropped;
// the noise near zero: the GP interpolates) rather than at the noise-only optimum; the log-normal
// hyper-prior keeps every length scale inside and a few per cent of noise, and predicts the held-out
// residuals no worse.
#include <cstdio>

#include <gtest/gtest.h>

#include "idcal/data/csv_reader.h"
#include "idcal/data/split.h"
#include "idcal/pipeline/fitted_pipeline.h"
#include "idcal/regression/gpr_regressor.h"

namespace idcal {
namespace {

struct Fit {
  double signal_fraction;  // s2 / (s2 + sn2)
  double max_length;       // largest length scale, in units of the input std
  double test_mse;
};

// Standardised joint angles, as the factory's step would give them.
Eigen::MatrixXd Standardise(const Eigen::MatrixXd& X, const Eigen::RowVectorXd& mean,
                            const Eigen::RowVectorXd& scale) {
  return (X.rowwise() - mean).array().rowwise() / scale.array();
}

std::vector<Fit> FitSplits(double prior_sd, int splits) {
  const PoseDataset data =
      ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
  const std::vector<TrainTestSplit> parts = RandomSplits(data.NumPoses(), 42, splits, 0);
  PipelineConfig config;
  std::vector<Fit> fits;
  for (const TrainTestSplit& part : parts) {
    const PoseDataset train = data.Subset(part.train), test = data.Subset(part.test);
    const GeometricFit stage = GeometricFit::Fit(config.Geometry(), train);
    const Eigen::MatrixXd e_train = stage.Residuals(train), e_test = stage.Residuals(test);
    const Eigen::RowVectorXd mean = train.q.colwise().mean();
    const Eigen::RowVectorXd scale =
        ((train.q.rowwise() - mean).array().square().colwise().mean()).sqrt().max(1e-12);
    for (int axis = 0; axis < 3; ++axis) {
      GprOptions options;
      options.hyper_prior_sd = prior_sd;
      GprRegressor gpr(options);
      gpr.Train(Standardise(train.q, mean, scale), e_train.col(axis));
      const Eigen::VectorXd p = gpr.Predict(Standardise(test.q, mean, scale)).col(0);
      fits.push_back({gpr.signal_variance() / (gpr.signal_variance() + gpr.noise_variance()),
                      gpr.length_scales().maxCoeff(), (p - e_test.col(axis)).squaredNorm() / p.size()});
    }
  }
  return fits;
}

int AtLengthBound(const std::vector<Fit>& fits) {
  int n = 0;
  for (const Fit& f : fits) n += f.max_length > 999.0 ? 1 : 0;
  return n;
}

double MeanOf(const std::vector<Fit>& fits, double Fit::*field) {
  double sum = 0;
  for (const Fit& f : fits) sum += f.*field;
  return sum / fits.size();
}

TEST(GprHyperPrior, KeepsHyperParametersOffTheBoundsOnFewSmallResiduals) {
  const std::vector<Fit> ml = FitSplits(0.0, 10), map = FitSplits(1.0, 10);
  std::printf("ML: %d of %zu fits with a length scale at the bound, mean noise fraction %.4f, "
              "test MSE %.4f; MAP (sd 1): %d, %.4f, %.4f\n",
              AtLengthBound(ml), ml.size(), 1 - MeanOf(ml, &Fit::signal_fraction),
              MeanOf(ml, &Fit::test_mse), AtLengthBound(map), 1 - MeanOf(map, &Fit::signal_fraction),
              MeanOf(map, &Fit::test_mse));
  EXPECT_GE(AtLengthBound(ml), 15);
  EXPECT_EQ(AtLengthBound(map), 0);
  EXPECT_GT(1 - MeanOf(map, &Fit::signal_fraction), 2 * (1 - MeanOf(ml, &Fit::signal_fraction)));
  EXPECT_LE(MeanOf(map, &Fit::test_mse), MeanOf(ml, &Fit::test_mse));
}

}  // namespace
}  // namespace idcal
