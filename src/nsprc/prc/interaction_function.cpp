#include "nsprc/prc/interaction_function.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "nsprc/prc/parallel_for.h"

namespace nsprc {
namespace {

// Gauss-Legendre on [-1, 1] with 4 nodes: exact for polynomials of degree 7, above the order of
// the integrator's interpolants (at most 5), on each of its steps.
constexpr std::array<double, 4> kNodes = {-0.8611363115940526, -0.3399810435848563,
                                          0.3399810435848563, 0.8611363115940526};
constexpr std::array<double, 4> kWeights = {0.3478548451374538, 0.6521451548625461,
                                            0.6521451548625461, 0.3478548451374538};
// Bisection steps locating a switch of G inside one step: to the last bits of t.
constexpr int kBisections = 60;

// One interval of driven time on which both oscillators stay on one segment each, with the
// driver's time an affine function of the driven's.
class Interval {
 public:
  Interval(const CoupledPair& pair, const CouplingFunction& g, double a, double b, double psi)
      : pair_(pair), g_(g), a_(a), b_(b),
        x_(pair.driven->x0.size()), x_driver_(pair.driver->x0.size()),
        z_(pair.driven->x0.size()), switches_(g.num_switches) {
    const double mid = 0.5 * (a + b);
    const double period = pair.driven->period, driver_period = pair.driver->period;
    segment_ = pair.driven->trajectory.SegmentAt(mid);
    double u = mid / period + psi;
    u -= std::floor(u);
    driver_mid_ = u * driver_period;
    driver_segment_ = pair.driver->trajectory.SegmentAt(driver_mid_);
    mid_ = mid;
    rate_ = driver_period / period;
  }

  // The integral of z_target G over the interval, split where G's switches change sign.
  double Integral() {
    std::vector<double> cuts{a_, b_};
    if (g_.num_switches > 0) {
      std::vector<double> at_a = Switches(a_), at_b = Switches(b_);
      for (int k = 0; k < g_.num_switches; ++k) {
        if ((at_a[k] > 0) != (at_b[k] > 0)) cuts.push_back(Root(k, at_a[k] > 0));
      }
      std::sort(cuts.begin(), cuts.end());
    }
    double sum = 0.0;
    for (size_t i = 0; i + 1 < cuts.size(); ++i) sum += GaussLegendre(cuts[i], cuts[i + 1]);
    return sum;
  }

 private:
  void Evaluate(double t) {
    pair_.driven->trajectory.StateAt(segment_, t, x_.data());
    pair_.driver->trajectory.StateAt(driver_segment_, driver_mid_ + (t - mid_) * rate_,
                                     x_driver_.data());
  }
  std::vector<double> Switches(double t) {
    Evaluate(t);
    g_.switches(x_.data(), x_driver_.data(), switches_.data());
    return switches_;
  }
  // Where switch k changes sign in (a, b), positive at a if `positive_at_a`.
  double Root(int k, bool positive_at_a) {
    double lo = a_, hi = b_;
    for (int i = 0; i < kBisections && hi - lo > 0; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      const bool positive = Switches(mid)[k] > 0;
      (positive == positive_at_a ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
  double GaussLegendre(double a, double b) {
    const double half = 0.5 * (b - a), centre = 0.5 * (a + b);
    double sum = 0.0;
    for (size_t i = 0; i < kNodes.size(); ++i) {
      const double t = centre + half * kNodes[i];
      Evaluate(t);
      pair_.iprc->Evaluate(t, segment_, z_.data());
      sum += kWeights[i] * z_[g_.target] * g_.value(x_.data(), x_driver_.data());
    }
    return half * sum;
  }

  const CoupledPair& pair_;
  const CouplingFunction& g_;
  double a_, b_;
  Vector x_, x_driver_, z_;
  std::vector<double> switches_;
  int segment_ = 0, driver_segment_ = 0;
  double mid_ = 0.0, driver_mid_ = 0.0, rate_ = 1.0;
};

// The driven times in [0, T] where either oscillator's interpolant or segment changes: every
// step of the driven's integration, and the driver's segment ends (its events), which move with
// psi.
std::vector<double> Breakpoints(const CoupledPair& pair, double psi) {
  const Trajectory& driven = pair.driven->trajectory;
  const double period = pair.driven->period, driver_period = pair.driver->period;
  std::vector<double> t{0.0, period};
  for (int p = 0; p < driven.dense.num_pieces(); ++p) t.push_back(driven.dense.t_end(p));
  for (const Segment& s : pair.driver->trajectory.segments) {
    double u = s.t_end / driver_period - psi;
    u -= std::floor(u);
    t.push_back(u * period);
  }
  std::sort(t.begin(), t.end());
  std::vector<double> kept;
  for (double v : t) {
    v = std::clamp(v, 0.0, period);
    if (kept.empty() || v > kept.back()) kept.push_back(v);
  }
  return kept;
}

}  // namespace

double InteractionAt(const CoupledPair& pair, const CouplingFunction& g, double psi) {
  psi -= std::floor(psi);
  const std::vector<double> t = Breakpoints(pair, psi);
  double sum = 0.0;
  for (size_t i = 0; i + 1 < t.size(); ++i) sum += Interval(pair, g, t[i], t[i + 1], psi).Integral();
  return sum / pair.driven->period;
}

std::vector<double> InteractionFunction(const CoupledPair& pair, const CouplingFunction& g,
                                        const std::vector<double>& lags, int threads) {
  std::vector<double> h(lags.size());
  ParallelFor(static_cast<int>(lags.size()), threads,
              [&](int, int i) { h[i] = InteractionAt(pair, g, lags[i]); });
  return h;
}

}  // namespace nsprc
