#pragma once

// A Newton step for the return map P(x) = x that takes P's derivative at the step's midpoint.

#include <Eigen/Core>

namespace nsprc {

// The step s (x <- x - s) solving (DP_mid - I) s = r, r = P(x) - x, with DP_mid the derivative
// at the step's midpoint x - s / 2 instead of at x. The last two iterates' derivatives
// extrapolate it along the line through them: DP(x + t line) ~ dp + t (dp - previous_dp), line =
// x - x_previous, t the midpoint's projection onto the line in the norm the residuals are
// weighed in (`weights` per state); step and midpoint are found together in a few solves.
//
// In one dimension, the derivative halfway between an iterate and the root makes the step exact
// for a quadratic map. Where the iterates approach the cycle along a line, as the lags of weakly
// coupled joints do, it takes out most of a Newton step's quadratic error (the 10-joint chain:
// 9.5e-9 left after a step from 3.5e-6 became 5.4e-10). Elsewhere it changes the step little;
// the next iterate's residual judges the step either way. The plain Newton step where there is
// no previous derivative (previous_dp empty), no line, a midpoint beyond half the line, or
// solves that do not settle.
Eigen::VectorXd MidpointNewtonStep(const Eigen::MatrixXd& dp, const Eigen::MatrixXd& previous_dp,
                                   const Eigen::VectorXd& line, const Eigen::VectorXd& weights,
                                   const Eigen::VectorXd& r);

}  // namespace nsprc
