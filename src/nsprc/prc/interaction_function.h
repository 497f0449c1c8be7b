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

// H at one lag psi (any real number; H has period 1 in psi).
double InteractionAt(const CoupledPair& pair, const CouplingFunction& g, double psi);

// H at each lag, on `threads` workers (0: all); the same numbers whatever the thread count.
std::vector<double> InteractionFunction(const CoupledPair& pair, const CouplingFunction& g,
                                        const std::vector<double>& lags, int threads = 0);

}  // namespace nsprc
