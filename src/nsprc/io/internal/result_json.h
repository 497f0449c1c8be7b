#pragma once

// Internal to the io layer: JSON pieces of results that several summary.json files carry (the
// accuracy, the integration work, Floquet multipliers, the diagnostics of a cycle and of an iPRC,
// the brute force's options and work), written one way everywhere.

#include <complex>
#include <nlohmann/json.hpp>

#include "nsprc/io/gnuplot.h"
#include <vector>

#include "nsprc/prc/adjoint_iprc.h"
#include "nsprc/prc/bruteforce_iprc.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {

nlohmann::ordered_json AccuracyJson(const Accuracy& accuracy);
// Steps, RHS / Jacobian / root function evaluations, restarts and events.
nlohmann::ordered_json CountsJson(const SimulationCounters& counters);
// {"crossing": n, "landing": n, "liftoff": n} for the kinds present.
nlohmann::ordered_json EventsByKindJson(const std::vector<Event>& events);
// {"re", "im", "abs"}; a list of them for the multipliers.
nlohmann::ordered_json ComplexJson(std::complex<double> value);
nlohmann::ordered_json ComplexListJson(const std::vector<std::complex<double>>& values);

// Trivial multiplier error, closure residual, Newton iterations.
nlohmann::ordered_json CycleDiagnosticsJson(const LimitCycle& cycle);
// For each surface and wall the cycle does not cross: its smallest distance, where, and the
// near-grazing threshold.
nlohmann::ordered_json ClearancesJson(const ModelSpec& spec, const LimitCycle& cycle);
// Max |z . F - 1|, periodicity error, trivial multiplier error.
nlohmann::ordered_json IprcDiagnosticsJson(const Iprc& iprc);
// The options as given: phases, eps_rel, settle_periods, central, threads (0: all).
nlohmann::ordered_json BruteForceOptionsJson(const BruteForceOptions& options);
// What the brute force did: eps per state, simulations, periods integrated, unsettled, failed,
// first failure, threads used.
nlohmann::ordered_json BruteForceRunJson(const ModelSpec& spec, const BruteForceIprc& bruteforce);

// The summary's "plot" entry: the image's file name, or why there is none.
nlohmann::ordered_json PlotJson(const PlotResult& plot, const std::string& name);

}  // namespace nsprc
