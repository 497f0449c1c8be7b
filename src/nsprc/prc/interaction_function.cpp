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

// The driver at lag psi while the driven runs near driven time `mid`: on the segment it is on at
// mid, at a driver time affine in the driven's.
struct DriverClock {
  DriverClock(const CoupledPair& pair, double mid, double psi)
      : mid(mid), rate(pair.driver->period / pair.driven->period) {
    double u = mid / pair.driven->period + psi;
    u -= std::floor(u);
    driver_mid = u * pair.driver->period;
    segment = pair.driver->trajectory.SegmentAt(driver_mid);
  }
  double TimeAt(double t) const { return driver_mid + (t - mid) * rate; }

  double mid, rate, driver_mid = 0.0;
  int segment = 0;
};

// One interval of driven time on which both oscillators stay on one segment each, with the
// driver's time an affine function of the driven's.
class Interval {
 public:
  Interval(const CoupledPair& pair, const CouplingFunction& g, double a, double b, double psi)
      : pair_(pair), g_(g), a_(a), b_(b),
        x_(pair.driven->x0.size()), x_driver_(pair.driver->x0.size()),
        z_(pair.driven->x0.size()), switches_(g.num_switches),
        segment_(pair.driven->trajectory.SegmentAt(0.5 * (a + b))),
        driver_(pair, 0.5 * (a + b), psi) {}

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
    pair_.driver->trajectory.StateAt(driver_.segment, driver_.TimeAt(t), x_driver_.data());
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
  int segment_ = 0;
  DriverClock driver_;
};

// The driven times in [0, T] where its interpolant or segment changes: every step of its
// integration.
std::vector<double> DrivenBreakpoints(const CoupledPair& pair) {
  const Trajectory& driven = pair.driven->trajectory;
  const double period = pair.driven->period;
  std::vector<double> t{0.0, period};
  for (int p = 0; p < driven.dense.num_pieces(); ++p) t.push_back(driven.dense.t_end(p));
  std::sort(t.begin(), t.end());
  std::vector<double> kept;
  for (double v : t) {
    v = std::clamp(v, 0.0, period);
    if (kept.empty() || v > kept.back()) kept.push_back(v);
  }
  return kept;
}

// The driven times in (0, T) where the driver's segments end at lag psi, ascending: they move
// with psi.
std::vector<double> DriverBreakpoints(const CoupledPair& pair, double psi) {
  const double period = pair.driven->period, driver_period = pair.driver->period;
  std::vector<double> t;
  for (const Segment& s : pair.driver->trajectory.segments) {
    double u = s.t_end / driver_period - psi;
    u -= std::floor(u);
    t.push_back(std::clamp(u * period, 0.0, period));
  }
  std::sort(t.begin(), t.end());
  return t;
}

// The integral of z . G over [a, b] by adaptive intervals, split at the driver's events inside
// it: `cuts` ascending, `c` the first not before a, left at the first not before b.
double SplitAtCuts(const CoupledPair& pair, const CouplingFunction& g, double a, double b,
                   double psi, const std::vector<double>& cuts, size_t& c) {
  while (c < cuts.size() && cuts[c] <= a) ++c;
  double sum = 0.0;
  for (; c < cuts.size() && cuts[c] < b; ++c) {
    if (cuts[c] > a) sum += Interval(pair, g, a, cuts[c], psi).Integral();
    a = std::max(a, cuts[c]);
  }
  if (b > a) sum += Interval(pair, g, a, b, psi).Integral();
  return sum;
}

}  // namespace

InteractionQuadrature::InteractionQuadrature(const CoupledPair& pair, const CouplingFunction& g,
                                             int merged_steps)
    : pair_(pair), g_(g), n_(static_cast<int>(pair.driven->x0.size())) {
  const Trajectory& driven = pair.driven->trajectory;
  const std::vector<double> t = DrivenBreakpoints(pair);
  auto segment_of = [&](size_t i) { return driven.SegmentAt(0.5 * (t[i] + t[i + 1])); };
  Vector z(n_);
  for (size_t i = 0, j = 1; i + 1 < t.size(); i = j, j = i + 1) {
    const int segment = segment_of(i);
    while (j + 1 < t.size() && static_cast<int>(j - i) < merged_steps && segment_of(j) == segment) {
      ++j;
    }
    Step step{t[i], t[j], segment};
    const double half = 0.5 * (step.b - step.a), centre = 0.5 * (step.a + step.b);
    const size_t at = x_.size();
    x_.resize(at + 6 * n_);
    for (int k = 0; k < 6; ++k) {
      const double tk = k < 4 ? centre + half * kNodes[k] : (k == 4 ? step.a : step.b);
      driven.StateAt(step.segment, tk, x_.data() + at + k * n_);
      if (k < 4) {
        pair.iprc->Evaluate(tk, step.segment, z.data());
        z_.push_back(z[g.target]);
      }
    }
    steps_.push_back(step);
  }
}

const double* InteractionQuadrature::DrivenState(size_t step, int node) const {
  return x_.data() + (6 * step + node) * n_;
}

double InteractionQuadrature::At(double psi) const {
  psi -= std::floor(psi);
  const double period = pair_.driven->period;
  const Trajectory& driver = pair_.driver->trajectory;
  const std::vector<double> cuts = DriverBreakpoints(pair_, psi);
  Vector x_driver(pair_.driver->x0.size());
  std::vector<double> at_a(g_.num_switches), at_b(g_.num_switches);
  double sum = 0.0;
  size_t c = 0;
  for (size_t i = 0; i < steps_.size(); ++i) {
    const Step& step = steps_[i];
    while (c < cuts.size() && cuts[c] <= step.a) ++c;
    if (c < cuts.size() && cuts[c] < step.b) {
      // A driver's event inside the step: split there, every part evaluated afresh.
      sum += SplitAtCuts(pair_, g_, step.a, step.b, psi, cuts, c);
      continue;
    }
    // The driver on one segment throughout, at driver time affine in the driven's.
    const double mid = 0.5 * (step.a + step.b);
    const DriverClock clock(pair_, mid, psi);
    auto driver_at = [&](double t) {
      driver.StateAt(clock.segment, clock.TimeAt(t), x_driver.data());
      return x_driver.data();
    };
    if (g_.num_switches > 0) {
      g_.switches(DrivenState(i, 4), driver_at(step.a), at_a.data());
      g_.switches(DrivenState(i, 5), driver_at(step.b), at_b.data());
      bool cut = false;
      for (int k = 0; k < g_.num_switches; ++k) cut |= (at_a[k] > 0) != (at_b[k] > 0);
      if (cut) {  // G switches inside the step: Interval finds where
        sum += Interval(pair_, g_, step.a, step.b, psi).Integral();
        continue;
      }
    }
    const double half = 0.5 * (step.b - step.a);
    double part = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double t = mid + half * kNodes[k];
      part += kWeights[k] * z_[4 * i + k] * g_.value(DrivenState(i, k), driver_at(t));
    }
    sum += half * part;
  }
  return sum / period;
}

double InteractionQuadrature::AtHalvedSteps(double psi) const {
  psi -= std::floor(psi);
  const std::vector<double> cuts = DriverBreakpoints(pair_, psi);
  double sum = 0.0;
  size_t c = 0;
  for (const Step& step : steps_) {
    const double mid = 0.5 * (step.a + step.b);
    sum += SplitAtCuts(pair_, g_, step.a, mid, psi, cuts, c);
    sum += SplitAtCuts(pair_, g_, mid, step.b, psi, cuts, c);
  }
  return sum / pair_.driven->period;
}

double InteractionQuadrature::StateErrorFloor(double rtol, const Vector& atol_driven,
                                              const Vector& atol_driver) const {
  const Trajectory& driver = pair_.driver->trajectory;
  const int m = static_cast<int>(pair_.driver->x0.size());
  Vector x(n_), y(m);
  // |G(x + d_i e_i) - G(x)| summed over the states of one oscillator, v perturbed in place.
  auto spread = [&](Vector& v, const Vector& atol, double base) {
    double sum = 0.0;
    for (int i = 0; i < v.size(); ++i) {
      const double kept = v[i];
      v[i] += rtol * std::abs(kept) + atol[i];
      sum += std::abs(g_.value(x.data(), y.data()) - base);
      v[i] = kept;
    }
    return sum;
  };
  double sum = 0.0;
  for (size_t i = 0; i < steps_.size(); ++i) {
    const Step& step = steps_[i];
    const double half = 0.5 * (step.b - step.a), mid = 0.5 * (step.a + step.b);
    for (int k = 0; k < 4; ++k) {
      const double t = mid + half * kNodes[k];
      const DriverClock clock(pair_, t, 0.0);
      x = Eigen::Map<const Vector>(DrivenState(i, k), n_);
      driver.StateAt(clock.segment, clock.TimeAt(t), y.data());
      const double base = g_.value(x.data(), y.data());
      sum += kWeights[k] * half * std::abs(z_[4 * i + k]) *
             (spread(x, atol_driven, base) + spread(y, atol_driver, base));
    }
  }
  return sum / pair_.driven->period;
}

std::vector<double> InteractionFunction(const InteractionQuadrature& h,
                                        const std::vector<double>& lags, int threads) {
  std::vector<double> out(lags.size());
  ParallelFor(static_cast<int>(lags.size()), threads, [&](int, int i) { out[i] = h.At(lags[i]); });
  return out;
}

}  // namespace nsprc
