// A linear flow's recorded dense output, forward and backward, against the exact solution.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

#include "models/registry.h"
#include "nsprc/sim/linear_flow.h"

namespace nsprc {
namespace {

// y' = A y with A the rotation generator (independent of the stored state): y(t) is y(t0) turned
// by t - t0.
void Rotation(const DiscreteState&, const double*, double* a) {
  a[0] = 0.0, a[1] = 1.0;   // column 0
  a[2] = -1.0, a[3] = 0.0;  // column 1
}

Vector Turned(const Vector& y, double angle) {
  return (Vector(2) << std::cos(angle) * y[0] - std::sin(angle) * y[1],
          std::sin(angle) * y[0] + std::cos(angle) * y[1])
      .finished();
}

class LinearFlowRecord : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = MakeBuiltinModel("stuart-landau");
    const SimulationResult r = Simulate(*model_, model_->InitialState(), 0.0, 5.0);
    ASSERT_TRUE(r.ok()) << r.message;
    trajectory_ = r.trajectory;
    end_ = trajectory_.segments.front().t_end;  // the first segment: up to the first event
    ASSERT_GT(end_, 1.0);
  }

  // The worst error of `record` against the exact solution through (t0, y0), at random times.
  double WorstError(const DenseOutput& record, double t0, const Vector& y0) const {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> uniform(0.0, end_);
    double worst = 0.0;
    Vector y(2);
    for (int i = 0; i < 500; ++i) {
      const double t = uniform(random);
      record.Evaluate(t, y.data());
      worst = std::max(worst, (y - Turned(y0, t - t0)).norm());
    }
    return worst;
  }

  void ExpectAscendingTiling(const DenseOutput& record) const {
    ASSERT_GT(record.num_pieces(), 10);
    EXPECT_EQ(record.t_begin(0), 0.0);
    EXPECT_EQ(record.t_end(record.num_pieces() - 1), end_);
    for (int p = 0; p + 1 < record.num_pieces(); ++p) {
      EXPECT_LT(record.t_begin(p), record.t_end(p));
      EXPECT_EQ(record.t_end(p), record.t_begin(p + 1));
    }
  }

  std::unique_ptr<HybridModel> model_;
  double end_ = 0.0;
  Trajectory trajectory_;
};

TEST_F(LinearFlowRecord, ForwardRecordIsAscendingAndExact) {
  LinearFlow flow(2, 1, Accuracy{}, Rotation);
  const Vector y0 = (Vector(2) << 1.0, 0.5).finished();
  Matrix y = y0;
  DenseOutput record(2);
  ASSERT_EQ(flow.Integrate(trajectory_, 0, 0.0, end_, y, {}, {}, &record), LinearFlowStatus::kOk);
  ExpectAscendingTiling(record);
  // Global error at rtol = atol = 1e-10 over some 2.5 time units, between the steps as at them.
  EXPECT_LT(WorstError(record, 0.0, y0), 1e-8);
}

TEST_F(LinearFlowRecord, BackwardRecordIsAscendingOnceReversedAndExact) {
  LinearFlow flow(2, 1, Accuracy{}, Rotation);
  const Vector y_end = (Vector(2) << 1.0, 0.5).finished();
  Matrix y = y_end;
  DenseOutput record(2);
  ASSERT_EQ(flow.Integrate(trajectory_, 0, end_, 0.0, y, {}, {}, &record), LinearFlowStatus::kOk);
  ASSERT_GT(record.num_pieces(), 10);
  EXPECT_EQ(record.t_end(0), end_);  // appended in the order of integration
  record.Reverse();
  ExpectAscendingTiling(record);
  EXPECT_LT(WorstError(record, end_, y_end), 1e-8);
  // The record's end is the flow's result (the last step lands on t_to).
  Vector start(2);
  record.Evaluate(0, 0.0, start.data());
  EXPECT_LT((start - y.col(0)).norm(), 1e-14);
}

TEST_F(LinearFlowRecord, RecordOfTheWrongSizeIsRefused) {
  LinearFlow flow(2, 1, Accuracy{}, Rotation);
  Matrix y = Matrix::Identity(2, 1);
  DenseOutput record(4);
  EXPECT_THROW(flow.Integrate(trajectory_, 0, 0.0, end_, y, {}, {}, &record),
               std::invalid_argument);
}

}  // namespace
}  // namespace nsprc
