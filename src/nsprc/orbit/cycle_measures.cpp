#include "nsprc/orbit/cycle_measures.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace nsprc {

Vector StateWeights(const HybridModel& model, const Accuracy& accuracy) {
  const std::vector<double> atol = StateAbsoluteTolerances(model.spec(), accuracy);
  Vector w(model.num_states());
  for (int i = 0; i < w.size(); ++i) w[i] = std::max(accuracy.atol.all, accuracy.rtol) / atol[i];
  return w;
}

double RelativeDistance(const Vector& a, const Vector& b, const Vector& w) {
  const Vector d = w.cwiseProduct(a - b), scale = w.cwiseProduct(b);
  const double distance = d.norm(), size = scale.norm();
  if (std::isfinite(distance) && std::isfinite(size)) return distance / std::max(1.0, size);
  // States beyond 1e154 overflow the sum of squares: the same ratio, scaled first.
  return d.stableNorm() / std::max(1.0, scale.stableNorm());
}

double Extent(const Trajectory& trajectory, const Vector& x0, const Vector& w) {
  double extent = 0.0;
  for (const Vector& x : trajectory.states) extent = std::max(extent, RelativeDistance(x, x0, w));
  return extent;
}

// The Floquet multipliers of `monodromy`, by decreasing modulus.
Multipliers SortedMultipliers(const Matrix& monodromy) {
  const Eigen::VectorXcd mu = Eigen::EigenSolver<Matrix>(monodromy, false).eigenvalues();
  Multipliers sorted(mu.data(), mu.data() + mu.size());
  std::sort(sorted.begin(), sorted.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  return sorted;
}

// The trivial one, for the flow's own direction: the one nearest 1.
Multipliers::const_iterator Trivial(const Multipliers& mu) {
  return std::min_element(mu.begin(), mu.end(), [](auto a, auto b) {
    return std::abs(a - 1.0) < std::abs(b - 1.0);
  });
}

}  // namespace nsprc
