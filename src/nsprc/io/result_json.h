#pragma once

// Internal to the io layer: JSON pieces of results that several summary.json files carry (the
// accuracy, the integration work, Floquet multipliers), written one way everywhere.

#include <complex>
#include <nlohmann/json.hpp>
#include <vector>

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

}  // namespace nsprc
