#include "nsprc/orbit/midpoint_newton.h"

#include <cmath>

#include <Eigen/LU>

namespace nsprc {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

Vector MidpointNewtonStep(const Matrix& dp, const Matrix& previous_dp, const Vector& line,
                          const Vector& weights, const Vector& r) {
  const auto n = dp.rows();
  const Vector plain = Eigen::FullPivLU<Matrix>(dp - Matrix::Identity(n, n)).solve(r);
  const Vector w_line = weights.cwiseProduct(line);
  const double length2 = w_line.squaredNorm();
  if (previous_dp.rows() != n || !(length2 > 0)) return plain;
  const Matrix change = dp - previous_dp;
  // Each solve shrinks the step's change by about the plain step's quadratic error relative to
  // the step (some 1e-3 on the chains).
  constexpr int kMaxSolves = 6;
  constexpr double kSettled = 1e-12;
  // A step that still moved by this much (relative) in its last solve is as good as settled:
  // the correction itself is some 1e-3 of the step.
  constexpr double kClose = 1e-6;
  Vector step = plain;
  double last_moved = INFINITY;
  Eigen::FullPivLU<Matrix> midpoint;
  for (int k = 0; k < kMaxSolves; ++k) {
    const double t = -0.5 * weights.cwiseProduct(step).dot(w_line) / length2;
    if (!(std::abs(t) <= 0.5)) return plain;  // beyond what the line has seen
    midpoint.compute(dp + t * change - Matrix::Identity(n, n));
    const Vector next = midpoint.solve(r);
    const double moved =
        weights.cwiseProduct(next - step).norm() / weights.cwiseProduct(next).norm();
    // Not contracting: at roundoff, or the line does not describe DP.
    if (!(moved < last_moved)) return last_moved < kClose ? step : plain;
    step = next;
    last_moved = moved;
    if (moved < kSettled) break;
  }
  return last_moved < kClose ? step : plain;
}

}  // namespace nsprc
