#pragma once

// How far apart two states are, how far a period strays from its start, and a monodromy's
// Floquet multipliers: what the transient, Newton shooting and a cycle's tests share.

#include <complex>
#include <vector>

#include "nsprc/model/hybrid_model.h"
#include "nsprc/sim/accuracy.h"
#include "nsprc/sim/trajectory.h"

namespace nsprc {

// Distances between states are measured with state i scaled by W_i = max(atol, rtol) / atol_i:
// the identity with the defaults (atol = rtol) and with a larger atol, a state's own tolerance
// declaring its scale, and a global atol below rtol the size below which it governs (a cycle of
// amplitude 1e-6 integrated with atol 1e-16 is of size 1, not a point).
Vector StateWeights(const HybridModel& model, const Accuracy& accuracy);

// |a - b| in those weights, relative to |b| (or absolute where |b| < 1).
double RelativeDistance(const Vector& a, const Vector& b, const Vector& w);

// Largest relative distance of the recorded states from x0.
double Extent(const Trajectory& trajectory, const Vector& x0, const Vector& w);

using Multipliers = std::vector<std::complex<double>>;

// The Floquet multipliers of `monodromy`, by decreasing modulus.
Multipliers SortedMultipliers(const Matrix& monodromy);

// The trivial one, for the flow's own direction: the one nearest 1.
Multipliers::const_iterator Trivial(const Multipliers& mu);

}  // namespace nsprc
