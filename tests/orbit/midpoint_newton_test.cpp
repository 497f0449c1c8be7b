// The midpoint Newton step on a return map with a slow, nonlinear direction (a weakly coupled
// lag) and a fast, linear one: along a line it removes the step's quadratic error, across it it
// changes little, and without what it needs it is the plain step.

#include "nsprc/orbit/midpoint_newton.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

namespace nsprc {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

// P(x) - x with its fixed point at 0: multipliers 0.99 (slow, quadratic) and 0.1.
Vector Residual(const Vector& x) {
  const double a = x[0], b = x[1];
  return Vector{{-0.01 * a + 0.5 * a * a, -0.9 * b + 0.3 * a * a}};
}
Matrix ReturnDerivative(const Vector& x) {  // DP = I + d(P(x) - x)/dx
  const double a = x[0];
  return Matrix{{1.0 - 0.01 + a, 0.0}, {0.6 * a, 1.0 - 0.9}};
}
Vector PlainStep(const Vector& x) {
  return Eigen::FullPivLU<Matrix>(ReturnDerivative(x) - Matrix::Identity(2, 2)).solve(Residual(x));
}

struct TwoIterates {
  explicit TwoIterates(Vector start) : x0(std::move(start)), x1(x0 - PlainStep(x0)) {}
  Vector Midpoint(const Vector& weights = Vector::Ones(2)) const {
    return x1 - MidpointNewtonStep(ReturnDerivative(x1), ReturnDerivative(x0), x1 - x0, weights,
                                   Residual(x1));
  }
  Vector Plain() const { return x1 - PlainStep(x1); }
  Vector x0, x1;
};

TEST(MidpointNewtonStep, AlongTheLineOfTheIteratesItRemovesTheQuadraticError) {
  const TwoIterates newton(Vector{{1e-3, 1e-5}});
  const double plain = newton.Plain().norm(), midpoint = newton.Midpoint().norm();
  EXPECT_GT(plain, 1e-7);  // -50 a^2 from a = -5.6e-5
  EXPECT_LT(midpoint, 1e-3 * plain);
}

TEST(MidpointNewtonStep, AcrossTheLineItChangesTheStepLittle) {
  // The first step mostly removes the fast component: the line runs across the slow direction.
  const TwoIterates newton(Vector{{2e-4, 1e-3}});
  const double plain = newton.Plain().norm(), midpoint = newton.Midpoint().norm();
  EXPECT_NEAR(midpoint, plain, 0.1 * plain);
}

TEST(MidpointNewtonStep, IsThePlainStepWithoutAPreviousDerivativeOrALine) {
  const Vector x{{1e-3, 1e-5}};
  const Vector plain = PlainStep(x);
  const Vector ones = Vector::Ones(2);
  EXPECT_EQ(MidpointNewtonStep(ReturnDerivative(x), Matrix(), Vector{{1.0, 0.0}}, ones,
                               Residual(x)),
            plain);
  EXPECT_EQ(MidpointNewtonStep(ReturnDerivative(x), ReturnDerivative(2 * x), Vector::Zero(2), ones,
                               Residual(x)),
            plain);
}

TEST(MidpointNewtonStep, IsThePlainStepWhereTheMidpointLiesBeyondTheLine) {
  // The derivatives differ over a millionth of this step (by as much as the map allows over all
  // of it, or more): extrapolated to this step's midpoint they would say anything.
  const Vector x{{1e-3, 1e-5}};
  const Vector line = 1e-6 * PlainStep(x);
  const Matrix previous = ReturnDerivative(x) - Matrix{{0.01, 0.0}, {0.0, 0.0}};
  EXPECT_EQ(MidpointNewtonStep(ReturnDerivative(x), previous, line, Vector::Ones(2), Residual(x)),
            PlainStep(x));
}

}  // namespace
}  // namespace nsprc
