#include "idcal/regression/gbdt_regressor.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fixture_table.h"
#include "idcal/core/error.h"
#include "idcal/data/csv_reader.h"

namespace idcal {
namespace {

using testing_util::FixturePath;
using testing_util::FixtureTable;
using testing_util::ReadFixtureTable;


using testing_util::kTrainRows;
using testing_util::LoadSplit;
using testing_util::Ur10Split;

Eigen::VectorXd TrainAndPredict(const GbdtOptions& options, const Eigen::MatrixXd& X,
                                const Eigen::VectorXd& y, const Eigen::MatrixXd& X_eval,
                                const Eigen::VectorXd& w = Eigen::VectorXd()) {
  std::unique_ptr<Regressor> model = NewGbdtRegressor(options);
  model->Train(X, y, w);
  return model->Predict(X_eval).col(0);
}

// Largest |prediction - scikit-learn's| over the fixture's rows and axes.
double FixtureDifference(const std::string& fixture, const Eigen::MatrixXd& X_eval,
                         const GbdtOptions& options) {
  const Ur10Split split = LoadSplit();
  const FixtureTable table = ReadFixtureTable(FixturePath(fixture));
  const char* columns[] = {"pred_x", "pred_y", "pred_z"};
  double max_diff = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::VectorXd prediction =
        TrainAndPredict(options, split.x_train, split.y_train.col(axis), X_eval);
    for (Eigen::Index i = 0; i < X_eval.rows(); ++i) {
      max_diff = std::max(max_diff, std::abs(prediction[i] - table.Number(i, columns[axis])));
    }
  }
  return max_diff;
}

void ExpectFixtureParity(const std::string& fixture, const Eigen::MatrixXd& X_eval) {
  const Ur10Split split = LoadSplit();
  const FixtureTable table = ReadFixtureTable(FixturePath(fixture));
  ASSERT_EQ(static_cast<Eigen::Index>(table.rows.size()), X_eval.rows());
  const char* columns[] = {"pred_x", "pred_y", "pred_z"};
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::VectorXd prediction =
        TrainAndPredict(GbdtOptions(), split.x_train, split.y_train.col(axis), X_eval);
    double max_diff = 0.0;
    for (Eigen::Index i = 0; i < X_eval.rows(); ++i) {
      max_diff = std::max(max_diff, std::abs(prediction[i] - table.Number(i, columns[axis])));
    }
    EXPECT_LE(max_diff, 1e-9) << fixture << " " << columns[axis];
  }
}

// scikit-learn 1.2.1 GradientBoostingRegressor(n_estimators=100, learning_rate=0.1, max_depth=3,
// random_state=0) per axis on the 42 training rows.
TEST(GbdtRegressorTest, TrainingPredictionsMatchScikitLearn) {
  ExpectFixtureParity("gbdt_train_predictions.csv", LoadSplit().x_train);
}

// The feature visiting order and the row order inside the splitter are scikit-learn's, so ties
// are broken the same way and the held-out predictions agree too.
TEST(GbdtRegressorTest, TestPredictionsMatchScikitLearn) {
  ExpectFixtureParity("gbdt_test_predictions.csv", LoadSplit().x_test);
}

// tie_order: rows orders tied joint values by row instead of scikit-learn's sort: the UR10
// joints repeat values, so sums are added in another order. Equally good splits (the same
// partition of the training rows) are then broken differently: the training predictions stay
// within round-off of scikit-learn's, held-out ones move where such a split separates them
// (0.011 mm here). This is what the faster mode costs.
TEST(GbdtRegressorTest, RowTieOrderKeepsTheTrainingPartition) {
  GbdtOptions rows;
  rows.tie_order = "rows";
  const Ur10Split split = LoadSplit();
  const double train = FixtureDifference("gbdt_train_predictions.csv", split.x_train, rows);
  const double test = FixtureDifference("gbdt_test_predictions.csv", split.x_test, rows);
  EXPECT_LE(train, 1e-9);
  EXPECT_GT(test, 0.0);  // not the exact mode under another name
  EXPECT_LE(test, 0.02);
}

// scikit-learn 1.2.1 on the 42 training rows, target residual_x, predictions on the first three
// test rows. Weighted cases use w_i = 0.5 + 0.25 (i mod 4); unweighted ones fit() without
// sample_weight (its absolute_error / huber init then interpolates the median).
TEST(GbdtRegressorTest, OtherLossesWeightsAndSubsamplingMatchScikitLearn) {
  const Ur10Split split = LoadSplit();
  const Eigen::MatrixXd X_eval = split.x_test.topRows(3);
  Eigen::VectorXd w(kTrainRows);
  for (int i = 0; i < kTrainRows; ++i) w[i] = 0.5 + 0.25 * (i % 4);
  struct Case {
    GbdtOptions options;
    bool weighted;
    double expected[3];
  };
  GbdtOptions absolute, huber, huber_alpha, subsampled;
  absolute.loss = "absolute_error";
  huber.loss = "huber";
  huber_alpha.loss = "huber";
  huber_alpha.alpha = 0.7;
  subsampled.subsample = 0.5;
  subsampled.max_features = 3;
  subsampled.seed = 3;
  const Case cases[] = {
      {absolute, false, {-0.32227627351957094, -0.32227627351957094, -0.47603228123603053}},
      {huber, false, {-0.3371785282133059, -0.3371785282133059, -0.40758900219094685}},
      {absolute, true, {-0.25525279411598134, -0.25525279411598134, -0.5273643402373582}},
      {huber_alpha, true, {-0.4003367840445527, -0.4003367840445527, -0.5087172210715095}},
      {subsampled, false, {-0.19400448644848034, -0.22286725600489612, -0.4339871635677033}},
  };
  for (const Case& c : cases) {
    const Eigen::VectorXd p = TrainAndPredict(c.options, split.x_train, split.y_train.col(0),
                                              X_eval, c.weighted ? w : Eigen::VectorXd());
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(p[i], c.expected[i], 1e-12) << c.options.loss << " weighted " << c.weighted;
    }
  }
}

double TrainingLoss(const std::string& loss, const Eigen::VectorXd& y, const Eigen::VectorXd& f) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    const double r = std::abs(y[i] - f[i]);
    if (loss == "squared_error") {
      sum += r * r;
    } else if (loss == "absolute_error") {
      sum += r;
    } else {
      sum += r <= 0.1 ? 0.5 * r * r : 0.1 * (r - 0.05);  // a Huber loss with a fixed delta
    }
  }
  return sum / static_cast<double>(y.size());
}

TEST(GbdtRegressorTest, EveryLossReducesItsTrainingLoss) {
  const Ur10Split split = LoadSplit();
  for (const std::string loss : {"squared_error", "absolute_error", "huber"}) {
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::VectorXd y = split.y_train.col(axis);
      GbdtOptions one;
      one.loss = loss;
      one.n_estimators = 1;
      GbdtOptions many = one;
      many.n_estimators = 100;
      const double before =
          TrainingLoss(loss, y, TrainAndPredict(one, split.x_train, y, split.x_train));
      const double after =
          TrainingLoss(loss, y, TrainAndPredict(many, split.x_train, y, split.x_train));
      EXPECT_LT(after, 0.5 * before) << loss << " axis " << axis;
    }
  }
}

// Integer weight 2 on a row fits the same model as that row given twice, up to rounding of sums
// taken in a different order. The other rows carry non-unit weights so that both fits use the
// weighted median (see the header). Compared on the training rows: where several splits tie, the
// rounding picks one, and tied splits differ only between training rows (scikit-learn 1.2.1 gives
// the same 1e-2 differences on held-out rows here). Not for huber: scikit-learn's huber leaf
// update averages the clipped residuals without weights.
TEST(GbdtRegressorTest, WeightTwoEqualsADuplicatedRow) {
  const Ur10Split split = LoadSplit();
  const int m = kTrainRows;
  const int doubled = 5;
  Eigen::MatrixXd X_dup(m + 1, split.x_train.cols());
  X_dup << split.x_train, split.x_train.row(doubled);
  for (const std::string loss : {"squared_error", "absolute_error"}) {
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::VectorXd y = split.y_train.col(axis);
      Eigen::VectorXd y_dup(m + 1);
      y_dup << y, y[doubled];
      Eigen::VectorXd w_dup(m + 1);
      for (int i = 0; i < m; ++i) w_dup[i] = 0.5 + 0.5 * (i % 3);
      w_dup[m] = w_dup[doubled];
      Eigen::VectorXd w = w_dup.head(m);
      w[doubled] *= 2.0;
      GbdtOptions options;
      options.loss = loss;
      const Eigen::VectorXd weighted = TrainAndPredict(options, split.x_train, y, split.x_train, w);
      const Eigen::VectorXd duplicated =
          TrainAndPredict(options, X_dup, y_dup, split.x_train, w_dup);
      EXPECT_LE((weighted - duplicated).cwiseAbs().maxCoeff(), 1e-9) << loss << " axis " << axis;
    }
  }
}

// Doubling every weight doubles every weighted sum exactly, so the model is bit-identical.
TEST(GbdtRegressorTest, ScalingAllWeightsByTwoChangesNothing) {
  const Ur10Split split = LoadSplit();
  Eigen::VectorXd w(kTrainRows);
  for (int i = 0; i < kTrainRows; ++i) w[i] = 0.5 + 0.25 * (i % 4);
  for (const std::string loss : {"squared_error", "absolute_error", "huber"}) {
    GbdtOptions options;
    options.loss = loss;
    options.subsample = 0.8;
    const Eigen::VectorXd y = split.y_train.col(1);
    const Eigen::VectorXd a = TrainAndPredict(options, split.x_train, y, split.x_test, w);
    const Eigen::VectorXd b = TrainAndPredict(options, split.x_train, y, split.x_test, 2.0 * w);
    EXPECT_EQ(a, b) << loss;
  }
}

TEST(GbdtRegressorTest, SameSeedSameModelOtherSeedOtherModel) {
  const Ur10Split split = LoadSplit();
  GbdtOptions options;
  options.subsample = 0.7;
  options.max_features = 2;
  options.seed = 17;
  const Eigen::VectorXd y = split.y_train.col(2);
  const Eigen::VectorXd a = TrainAndPredict(options, split.x_train, y, split.x_test);
  EXPECT_EQ(a, TrainAndPredict(options, split.x_train, y, split.x_test));
  options.seed = 18;
  EXPECT_NE(a, TrainAndPredict(options, split.x_train, y, split.x_test));

  // A clone is untrained, keeps the options and trains to the same model.
  std::unique_ptr<Regressor> model = NewGbdtRegressor(options);
  model->Train(split.x_train, y);
  std::unique_ptr<Regressor> clone = model->Clone();
  EXPECT_FALSE(clone->IsTrained());
  EXPECT_EQ(clone->Name(), "gbdt");
  clone->Train(split.x_train, y);
  EXPECT_EQ(model->Predict(split.x_test), clone->Predict(split.x_test));
}

TEST(GbdtRegressorTest, FromParamsReadsChecksAndDescribesEveryParameter) {
  const GbdtOptions defaults = GbdtOptions::FromParams(ParamMap());
  const std::vector<DescribedField> specs = DescribeObject(defaults);
  EXPECT_EQ(defaults.loss, "squared_error");
  EXPECT_EQ(defaults.n_estimators, 100);
  EXPECT_EQ(defaults.max_depth, 3);
  std::vector<std::string> names;
  for (const DescribedField& spec : specs) names.push_back(spec.path);
  EXPECT_EQ(names, (std::vector<std::string>{"loss", "alpha", "learning_rate", "n_estimators",
                                             "max_depth", "min_samples_split", "min_samples_leaf",
                                             "subsample", "max_features", "seed", "tie_order"}));

  const GbdtOptions o = GbdtOptions::FromParams({{"loss", std::string("huber")},
                                                 {"alpha", 0.8},
                                                 {"n_estimators", 7LL},
                                                 {"learning_rate", 0.05},
                                                 {"max_depth", 2.0},
                                                 {"subsample", 0.5},
                                                 {"seed", 4LL}});
  EXPECT_EQ(o.loss, "huber");
  EXPECT_EQ(o.alpha, 0.8);
  EXPECT_EQ(o.n_estimators, 7);
  EXPECT_EQ(o.learning_rate, 0.05);
  EXPECT_EQ(o.max_depth, 2);
  EXPECT_EQ(o.subsample, 0.5);
  EXPECT_EQ(o.seed, 4);

  EXPECT_THROW(GbdtOptions::FromParams({{"n_estimator", 5LL}}), InputError);
  EXPECT_THROW(GbdtOptions::FromParams({{"learning_rate", 2.0}}), InputError);
  EXPECT_THROW(GbdtOptions::FromParams({{"learning_rate", 0.0}}), InputError);
  EXPECT_THROW(GbdtOptions::FromParams({{"subsample", 0.0}}), InputError);
  EXPECT_THROW(GbdtOptions::FromParams({{"alpha", 1.0}}), InputError);
  EXPECT_THROW(GbdtOptions::FromParams({{"n_estimators", 0LL}}), InputError);
  EXPECT_THROW(GbdtOptions::FromParams({{"min_samples_leaf", 0LL}}), InputError);
  EXPECT_THROW(GbdtOptions::FromParams({{"loss", std::string("quantile")}}), InputError);
  EXPECT_THROW(GbdtOptions::FromParams({{"max_depth", 2.5}}), InputError);

  std::string error;
  GbdtOptions bad;
  bad.subsample = 1.5;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("subsample"), std::string::npos);
  EXPECT_THROW(NewGbdtRegressor(bad), std::invalid_argument);
  EXPECT_TRUE(GbdtOptions().IsValid(&error));
  EXPECT_TRUE(error.empty());
}

TEST(GbdtRegressorTest, ShapeErrors) {
  const Ur10Split split = LoadSplit();
  std::unique_ptr<Regressor> model = NewGbdtRegressor(GbdtOptions());
  EXPECT_THROW(model->Predict(split.x_test), std::logic_error);
  EXPECT_THROW(model->Train(split.x_train, split.y_train.topRows(10).col(0)),
               std::invalid_argument);
  EXPECT_THROW(model->Train(split.x_train, split.y_train), std::invalid_argument);  // 3 outputs
  EXPECT_THROW(model->Train(split.x_train, split.y_train.col(0), Eigen::VectorXd::Ones(3)),
               std::invalid_argument);
  GbdtOptions too_many;
  too_many.max_features = 7;
  EXPECT_THROW(NewGbdtRegressor(too_many)->Train(split.x_train, split.y_train.col(0)),
               std::invalid_argument);
  model->Train(split.x_train, split.y_train.col(0));
  EXPECT_TRUE(model->IsTrained());
  EXPECT_EQ(model->NumInputs(), 6);
  EXPECT_EQ(model->NumOutputs(), 1);
  EXPECT_THROW(model->Predict(split.x_test.leftCols(5)), std::invalid_argument);
  EXPECT_EQ(model->Predict(split.x_test).rows(), split.x_test.rows());
}

}  // namespace
}  // namespace idcal
