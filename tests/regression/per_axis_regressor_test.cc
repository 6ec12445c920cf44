#include "idcal/regression/per_axis_regressor.h"
#include "idcal/regression/standardized_regressor.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace idcal {
namespace {

// A tiny single-output learner for testing wrappers: predicts the weighted mean of y plus
// slope * x0, where slope is the weighted least-squares slope on column 0; records what it saw.
class MeanSlope final : public SingleOutputRegressor {
 public:
  std::string Name() const override { return "mean_slope"; }
  std::unique_ptr<Regressor> Clone() const override { return std::make_unique<MeanSlope>(); }
  Eigen::MatrixXd seen_x;

 protected:
  void Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& w) override {
    seen_x = X;
    const double sw = w.sum();
    x_mean_ = w.dot(X.col(0)) / sw;
    y_mean_ = w.dot(y) / sw;
    const Eigen::ArrayXd dx = X.col(0).array() - x_mean_;
    const Eigen::ArrayXd dy = y.array() - y_mean_;
    const double sxx = (w.array() * dx * dx).sum();
    slope_ = sxx > 0 ? (w.array() * dx * dy).sum() / sxx : 0.0;
  }
  Eigen::VectorXd PredictColumn(const Eigen::MatrixXd& X) const override {
    return (y_mean_ + slope_ * (X.col(0).array() - x_mean_)).matrix();
  }

 private:
  double x_mean_ = 0, y_mean_ = 0, slope_ = 0;
};

TEST(PerAxisRegressor, TrainsOneCopyPerColumn) {
  Eigen::MatrixXd X(4, 1), Y(4, 2);
  X << 0, 1, 2, 3;
  Y << 1, 10, 3, 10, 5, 10, 7, 10;  // y0 = 1 + 2x, y1 = 10
  PerAxisRegressor model(std::make_unique<MeanSlope>());
  EXPECT_FALSE(model.IsTrained());
  model.Train(X, Y);
  EXPECT_EQ(model.NumOutputs(), 2);
  EXPECT_EQ(model.Name(), "per_axis(mean_slope)");
  Eigen::MatrixXd Xn(1, 1);
  Xn << 10;
  const Eigen::MatrixXd p = model.Predict(Xn);
  EXPECT_DOUBLE_EQ(p(0, 0), 21.0);
  EXPECT_DOUBLE_EQ(p(0, 1), 10.0);
  EXPECT_THROW(model.Predict(Eigen::MatrixXd::Zero(1, 2)), std::invalid_argument);
  EXPECT_FALSE(model.Clone()->IsTrained());
  EXPECT_THROW(model.PredictVariance(Xn), std::logic_error);
}

// Waits in Fit until `expected` copies are inside Fit at once (or 10 s pass), and throws for a
// constant target column of value `fail_on`: shows whether columns train concurrently.
class Rendezvous final : public SingleOutputRegressor {
 public:
  struct Shared {
    std::atomic<int> inside{0};
    std::atomic<int> max_inside{0};
  };
  Rendezvous(std::shared_ptr<Shared> shared, int expected, double fail_on)
      : shared_(std::move(shared)), expected_(expected), fail_on_(fail_on) {}
  std::string Name() const override { return "rendezvous"; }
  std::unique_ptr<Regressor> Clone() const override {
    return std::make_unique<Rendezvous>(shared_, expected_, fail_on_);
  }

 protected:
  void Fit(const Eigen::MatrixXd& /*X*/, const Eigen::VectorXd& y,
           const Eigen::VectorXd& /*w*/) override {
    const int now = ++shared_->inside;
    int seen = shared_->max_inside.load();
    while (now > seen && !shared_->max_inside.compare_exchange_weak(seen, now)) {
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (shared_->max_inside.load() < expected_ && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::yield();
    }
    --shared_->inside;
    if (y(0) == fail_on_) throw std::runtime_error("column " + std::to_string(y(0)));
    value_ = y(0);
  }
  Eigen::VectorXd PredictColumn(const Eigen::MatrixXd& X) const override {
    return Eigen::VectorXd::Constant(X.rows(), value_);
  }

 private:
  std::shared_ptr<Shared> shared_;
  int expected_;
  double fail_on_;
  double value_ = 0;
};

TEST(PerAxisRegressor, TrainsTheColumnsConcurrently) {
  const Eigen::MatrixXd X = Eigen::MatrixXd::Zero(3, 1);
  Eigen::MatrixXd Y(3, 3);
  Y << 0, 1, 2, 0, 1, 2, 0, 1, 2;
  auto shared = std::make_shared<Rendezvous::Shared>();
  PerAxisRegressor model(std::make_unique<Rendezvous>(shared, 2, -1.0));
  model.set_num_threads(2);
  model.Train(X, Y);
  EXPECT_EQ(shared->max_inside.load(), 2);
  EXPECT_EQ(model.Predict(X.topRows(1)), Y.topRows(1));
  EXPECT_EQ(model.Clone()->Name(), "per_axis(rendezvous)");

  // One thread: one column at a time, the same model.
  auto serial_shared = std::make_shared<Rendezvous::Shared>();
  PerAxisRegressor serial(std::make_unique<Rendezvous>(serial_shared, 1, -1.0));
  serial.set_num_threads(1);
  serial.Train(X, Y);
  EXPECT_EQ(serial_shared->max_inside.load(), 1);
  EXPECT_EQ(serial.Predict(X.topRows(1)), model.Predict(X.topRows(1)));

  // A column's exception reaches the caller; the model stays untrained.
  PerAxisRegressor failing(std::make_unique<Rendezvous>(std::make_shared<Rendezvous::Shared>(), 1,
                                                        1.0));
  EXPECT_THROW(failing.Train(X, Y), std::runtime_error);
  EXPECT_FALSE(failing.IsTrained());
  EXPECT_THROW(failing.set_num_threads(-1), std::invalid_argument);
}

// Records the threads its predictions ran on.
class ThreadRecorder final : public SingleOutputRegressor {
 public:
  explicit ThreadRecorder(std::shared_ptr<std::vector<std::thread::id>> seen)
      : seen_(std::move(seen)) {}
  std::string Name() const override { return "thread_recorder"; }
  std::unique_ptr<Regressor> Clone() const override { return std::make_unique<ThreadRecorder>(seen_); }

 protected:
  void Fit(const Eigen::MatrixXd&, const Eigen::VectorXd& y, const Eigen::VectorXd&) override {
    value_ = y(0);
  }
  Eigen::VectorXd PredictColumn(const Eigen::MatrixXd& X) const override {
    static std::mutex mutex;
    std::lock_guard<std::mutex> lock(mutex);
    seen_->push_back(std::this_thread::get_id());
    return Eigen::VectorXd::Constant(X.rows(), value_);
  }

 private:
  std::shared_ptr<std::vector<std::thread::id>> seen_;
  double value_ = 0;
};

TEST(PerAxisRegressor, PredictsFewRowsOnTheCallingThread) {
  auto seen = std::make_shared<std::vector<std::thread::id>>();
  PerAxisRegressor model(std::make_unique<ThreadRecorder>(seen));
  model.set_num_threads(3);
  Eigen::MatrixXd Y(2, 3);
  Y << 1, 2, 3, 1, 2, 3;
  model.Train(Eigen::MatrixXd::Zero(2, 1), Y);
  // One pose (what compensation asks for at every step): starting threads would cost more than
  // the prediction, so the axes run one after the other here.
  const Eigen::MatrixXd one = model.Predict(Eigen::MatrixXd::Zero(1, 1));
  ASSERT_EQ(seen->size(), 3u);
  for (const std::thread::id& id : *seen) EXPECT_EQ(id, std::this_thread::get_id());
  // Many rows: the same numbers, whichever threads run them.
  const Eigen::MatrixXd many = model.Predict(Eigen::MatrixXd::Zero(200, 1));
  EXPECT_EQ(seen->size(), 6u);
  EXPECT_EQ(many.row(0), one.row(0));
  EXPECT_EQ(many.row(199), one.row(0));
}

TEST(PerAxisRegressor, ThreadCountDoesNotChangeTheModel) {
  Eigen::MatrixXd X(6, 1), Y(6, 3);
  X << 0, 1, 2, 3, 4, 5;
  Y.col(0) = 2 * X.col(0);
  Y.col(1) = -X.col(0);
  Y.col(2).setConstant(4);
  PerAxisRegressor one(std::make_unique<MeanSlope>()), two(std::make_unique<MeanSlope>());
  one.set_num_threads(1);
  two.set_num_threads(2);
  one.Train(X, Y);
  two.Train(X, Y);
  EXPECT_EQ(one.Predict(X), two.Predict(X));
  std::unique_ptr<Regressor> copy = two.Clone();
  EXPECT_EQ(dynamic_cast<PerAxisRegressor&>(*copy).num_threads(), 2);
}

TEST(StandardizedRegressor, ScalesInputsWithPopulationStd) {
  Eigen::MatrixXd X(4, 2), Y(4, 1);
  X << 0, 5, 2, 5, 4, 5, 6, 5;  // column 1 constant: centred, not scaled
  Y << 1, 2, 3, 4;
  auto inner = std::make_unique<MeanSlope>();
  MeanSlope* raw = inner.get();
  StandardizedRegressor model(std::move(inner), /*scale_targets=*/true);
  model.Train(X, Y);
  EXPECT_DOUBLE_EQ(model.input_mean()(0), 3.0);
  EXPECT_DOUBLE_EQ(model.input_scale()(0), std::sqrt(5.0));  // population std of 0,2,4,6
  EXPECT_DOUBLE_EQ(model.input_scale()(1), 1.0);
  EXPECT_NEAR(raw->seen_x.col(0).mean(), 0.0, 1e-15);
  EXPECT_NEAR(raw->seen_x.col(1).cwiseAbs().maxCoeff(), 0.0, 1e-15);
  // The linear relation survives the round trip: y = 1 + x / 2.
  Eigen::MatrixXd Xn(1, 2);
  Xn << 10, 5;
  EXPECT_NEAR(model.Predict(Xn)(0, 0), 6.0, 1e-12);
}

TEST(StandardizedRegressor, WeightedMeans) {
  Eigen::RowVectorXd mean, scale;
  Eigen::MatrixXd X(3, 1);
  X << 0, 1, 2;
  Eigen::VectorXd w(3);
  w << 1, 1, 2;
  ColumnMeanAndScale(X, w, &mean, &scale);
  EXPECT_DOUBLE_EQ(mean(0), 5.0 / 4.0);
  // Same as duplicating the last row.
  Eigen::MatrixXd Xd(4, 1);
  Xd << 0, 1, 2, 2;
  Eigen::RowVectorXd mean_d, scale_d;
  ColumnMeanAndScale(Xd, Eigen::VectorXd(), &mean_d, &scale_d);
  EXPECT_DOUBLE_EQ(scale(0), scale_d(0));
}

TEST(SingleOutputRegressor, ChecksShapes) {
  MeanSlope model;
  EXPECT_THROW(model.Predict(Eigen::MatrixXd::Zero(1, 1)), std::logic_error);
  EXPECT_THROW(model.Train(Eigen::MatrixXd::Zero(3, 1), Eigen::MatrixXd::Zero(2, 1)),
               std::invalid_argument);
  EXPECT_THROW(model.Train(Eigen::MatrixXd::Zero(3, 1), Eigen::MatrixXd::Zero(3, 2)),
               std::invalid_argument);
  EXPECT_THROW(model.Train(Eigen::MatrixXd::Zero(3, 1), Eigen::MatrixXd::Zero(3, 1),
                           Eigen::VectorXd::Ones(2)),
               std::invalid_argument);
  EXPECT_THROW(model.Train(Eigen::MatrixXd::Zero(3, 1), Eigen::MatrixXd::Zero(3, 1),
                           -Eigen::VectorXd::Ones(3)),
               std::invalid_argument);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(3, 1);
  bad(1, 0) = NAN;
  EXPECT_THROW(model.Train(bad, Eigen::MatrixXd::Zero(3, 1)), std::invalid_argument);
  model.Train(Eigen::MatrixXd::Zero(3, 1), Eigen::MatrixXd::Ones(3, 1));
  EXPECT_TRUE(model.IsTrained());
  EXPECT_EQ(model.NumInputs(), 1);
}

}  // namespace
}  // namespace idcal
