#pragma once

// McKean's piecewise-linear FitzHugh-Nagumo neuron in closed form, independently of the
// integrator: in each band of v the flow is linear, x(t) = exp(G t) (x, 1) with the augmented
// generator G = [[A, b], [0, 0]], so the cycle is the solution of its matching conditions and its
// iPRC follows from the monodromy matrix, a product of matrix exponentials (no saltation: the
// field is continuous across both corners of f).
//
//   v' = f(v) - w + I,  w' = eps (v - gamma w),
//   f(v) = -v (v < a/2),  v - a (a/2 <= v <= (1+a)/2),  1 - v (v > (1+a)/2).

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/MatrixFunctions>

namespace nsprc::testing {

struct McKeanParameters {
  double a = 0.25, I = 0.5, eps = 0.1, gamma = 0.5;
};

enum McKeanBand { kLeft = 0, kMiddle = 1, kRight = 2 };

inline Eigen::Matrix3d McKeanGenerator(const McKeanParameters& p, int band) {
  // f(v) = slope v + offset in the band.
  const double slope = band == kMiddle ? 1.0 : -1.0;
  const double offset = band == kLeft ? 0.0 : band == kMiddle ? -p.a : 1.0;
  Eigen::Matrix3d g;
  // clang-format off
  g << slope, -1.0,              offset + p.I,
       p.eps, -p.eps * p.gamma,  0.0,
       0.0,   0.0,               0.0;
  // clang-format on
  return g;
}

// The band's limits in v (infinite outside the middle one).
inline std::array<double, 2> McKeanBandLimits(const McKeanParameters& p, int band) {
  const double inf = std::numeric_limits<double>::infinity();
  if (band == kLeft) return {-inf, p.a / 2};
  if (band == kMiddle) return {p.a / 2, (1 + p.a) / 2};
  return {(1 + p.a) / 2, inf};
}

inline Eigen::Vector2d McKeanField(const McKeanParameters& p, int band, const Eigen::Vector2d& x) {
  return (McKeanGenerator(p, band) * Eigen::Vector3d(x[0], x[1], 1.0)).head<2>();
}

inline Eigen::Vector2d McKeanFlow(const McKeanParameters& p, int band, double t,
                                  const Eigen::Vector2d& x) {
  const Eigen::Matrix3d e = (McKeanGenerator(p, band) * t).exp();
  return (e * Eigen::Vector3d(x[0], x[1], 1.0)).head<2>();
}

// The cycle from the lower corner on the upstroke: middle band up to v = (1+a)/2, right band
// back to it, middle band down to v = a/2, left band back to the start.
struct McKeanCycle {
  McKeanParameters p;
  static constexpr std::array<int, 4> kBands = {kMiddle, kRight, kMiddle, kLeft};
  double w0 = 0.0;                    // phase zero at (a/2, w0)
  std::array<double, 4> durations{};  // time in each piece
  std::array<Eigen::Vector2d, 4> starts;
  Eigen::Vector2d z0;     // iPRC at phase zero
  double residual = 0.0;  // of the matching conditions

  double Period() const { return durations[0] + durations[1] + durations[2] + durations[3]; }
  double Threshold(int piece) const { return piece < 2 ? (1 + p.a) / 2 : p.a / 2; }
};

// Matching conditions in u = (w0, t1, t2, t3, t4): each piece ends on its threshold, and the
// last one back at w0.
inline Eigen::Matrix<double, 5, 1> McKeanResidual(const McKeanParameters& p,
                                                  const Eigen::Matrix<double, 5, 1>& u) {
  Eigen::Matrix<double, 5, 1> r;
  Eigen::Vector2d x(p.a / 2, u[0]);
  for (int k = 0; k < 4; ++k) {
    x = McKeanFlow(p, McKeanCycle::kBands[k], u[k + 1], x);
    r[k] = x[0] - (k < 2 ? (1 + p.a) / 2 : p.a / 2);
  }
  r[4] = x[1] - u[0];
  return r;
}

// Newton on the matching conditions from a guess (w0 and the four durations), with a
// central-difference Jacobian of the matrix exponentials.
inline McKeanCycle SolveMcKeanCycle(const McKeanParameters& p, double w0,
                                    const std::array<double, 4>& durations) {
  Eigen::Matrix<double, 5, 1> u;
  u << w0, durations[0], durations[1], durations[2], durations[3];
  for (int iteration = 0; iteration < 30; ++iteration) {
    const Eigen::Matrix<double, 5, 1> r = McKeanResidual(p, u);
    if (r.norm() < 1e-14) break;
    Eigen::Matrix<double, 5, 5> jacobian;
    for (int j = 0; j < 5; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(u[j]));
      Eigen::Matrix<double, 5, 1> up = u, down = u;
      up[j] += h;
      down[j] -= h;
      jacobian.col(j) = (McKeanResidual(p, up) - McKeanResidual(p, down)) / (2 * h);
    }
    u -= jacobian.fullPivLu().solve(r);
  }
  McKeanCycle c;
  c.p = p;
  c.w0 = u[0];
  c.residual = McKeanResidual(p, u).norm();
  Eigen::Vector2d x(p.a / 2, u[0]);
  Eigen::Matrix2d monodromy = Eigen::Matrix2d::Identity();
  for (int k = 0; k < 4; ++k) {
    c.durations[k] = u[k + 1];
    c.starts[k] = x;
    const Eigen::Matrix3d e = (McKeanGenerator(p, McKeanCycle::kBands[k]) * u[k + 1]).exp();
    x = (e * Eigen::Vector3d(x[0], x[1], 1.0)).head<2>();
    monodromy = e.topLeftCorner<2, 2>() * monodromy;
  }
  // z0: the left eigenvector of the monodromy for the multiplier 1, orthogonal to the row of
  // M^T - 1 that is better determined, with z0 . F(x0) = 1.
  const Eigen::Matrix2d n = monodromy.transpose() - Eigen::Matrix2d::Identity();
  const Eigen::Vector2d row = n.row(0).norm() > n.row(1).norm() ? n.row(0) : n.row(1);
  const Eigen::Vector2d z(-row[1], row[0]);
  c.z0 = z / z.dot(McKeanField(p, kMiddle, c.starts[0]));
  return c;
}

// The piece that contains t in [0, period], and the time since it began.
inline int McKeanPiece(const McKeanCycle& c, double t, double* since) {
  int k = 0;
  while (k < 3 && t > c.durations[k]) t -= c.durations[k++];
  *since = t;
  return k;
}

// z(t) = Phi(T, t)^T z0: the adjoint keeps z . dx constant along the flow, and z(T) = z0. (Not
// Phi(t, 0)^{-T} z0: the cycle contracts by 1e-10 per period, so Phi(t, 0) is ill-conditioned
// late in the period, while Phi(T, t) only contracts.)
inline Eigen::Vector2d McKeanIprc(const McKeanCycle& c, double t) {
  double since = 0.0;
  const int piece = McKeanPiece(c, t, &since);
  const auto flow = [&](int k, double duration) -> Eigen::Matrix2d {
    return (McKeanGenerator(c.p, McKeanCycle::kBands[k]) * duration).exp().topLeftCorner<2, 2>();
  };
  Eigen::Matrix2d phi = flow(piece, c.durations[piece] - since);
  for (int k = piece + 1; k < 4; ++k) phi = flow(k, c.durations[k]) * phi;
  return phi.transpose() * c.z0;
}

}  // namespace nsprc::testing
