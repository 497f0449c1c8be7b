#pragma once

// Phase interaction functions of weakly coupled oscillators (docs/method.md, "Coupling"). With the
// iPRC z of the driven oscillator's cycle (period T) and a coupling term G added to the
// derivative of one of its states, the driven oscillator's phase advances on average by
//
//   H(psi) = (1/T) * integral over [0, T] of z_target(t) G(x(t), x_D(T_D (t/T + psi))) dt
//
// per unit time, when the driver (period T_D) runs ahead of it by the fraction psi of a cycle.
// The cycles switch, and G may jump: the quadrature is split at both cycles' events and where
// G's own switch functions change sign, and is Gauss-Legendre on each integration step.

#include <functional>
#include <vector>

#include "nsprc/prc/adjoint_iprc.h"

namespace nsprc {

// A coupling term as the quadrature sees it: a scalar added to the derivative of the driven
// oscillator's state `target`, a function of both oscillators' states that is smooth except
// where one of its switch functions changes sign. Both callables must be thread-safe.
struct CouplingFunction {
  int target = 0;
  int num_switches = 0;
  std::function<double(const double* x_driven, const double* x_driver)> value;
  std::function<void(const double* x_driven, const double* x_driver, double* switches)> switches;
};

// The two cycles and the driven one's iPRC, which must hold its continuous z
// (IprcOptions::record_dense).
struct CoupledPair {
  const LimitCycle* driven = nullptr;
  const Iprc* iprc = nullptr;
  const LimitCycle* driver = nullptr;
};

// H of one coupling term at any lag. What does not depend on the lag is computed once: the driven
// oscillator's state and z_target at every quadrature node of its integration steps. Each lag
// then evaluates only the driver and G there, and splits afresh just the steps that one of the
// driver's events or a switch of G cuts. Holds references to the pair and g: they must outlive it.
class InteractionQuadrature {
 public:
  // Gauss-Legendre on each of the driven's integration steps, or on up to `merged_steps` of them
  // in a row (within a segment): a coarser H, for a start that needs the locks only roughly (a
  // switch of G that crosses twice inside such a run is then missed).
  InteractionQuadrature(const CoupledPair& pair, const CouplingFunction& g, int merged_steps = 1);

  // H at lag psi (any real number; H has period 1 in psi). Thread-safe.
  double At(double psi) const;
  // The same with every step halved and evaluated afresh, about three times slower: At's
  // quadrature error is about |At - AtHalvedSteps|, or at least that large where the quadrature
  // does not converge (a term singular on the cycles).
  double AtHalvedSteps(double psi) const;
  // The error H inherits from the cycles' own, at lag 0: (1/T) times the integral of |z_target|
  // sum_i |G(x + d_i e_i) - G(x)| over the period, d_i = rtol |x_i| + atol_i for each state of
  // either oscillator. An H within some 100 times this is zero to the cycles' accuracy (a term
  // that vanishes on both cycles, such as a difference of two equal quantities).
  double StateErrorFloor(double rtol, const Vector& atol_driven, const Vector& atol_driver) const;

 private:
  struct Step {
    double a = 0.0, b = 0.0;
    int segment = 0;  // of the driven's trajectory
  };
  const double* DrivenState(size_t step, int node) const;  // node 0..3, 4 for a, 5 for b

  const CoupledPair& pair_;
  const CouplingFunction& g_;
  int n_ = 0;                 // the driven's states
  std::vector<Step> steps_;   // the driven's integration steps (or runs of them), in order
  std::vector<double> x_;     // the driven's state at each step's 4 nodes, a and b
  std::vector<double> z_;     // z_target at each step's 4 nodes
};

// H at each lag, on `threads` workers (0: all); the same numbers whatever the thread count.
std::vector<double> InteractionFunction(const InteractionQuadrature& h,
                                        const std::vector<double>& lags, int threads = 0);

}  // namespace nsprc
