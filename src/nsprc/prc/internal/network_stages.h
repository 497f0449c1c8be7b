#pragma once

// The stages of a network's coupling analysis (AnalyzeNetworkCoupling), shared by the files
// that hold them: the instances' own cycles (network_instances.cpp), the locks that H predicts
// (network_locks.cpp), the checks and lag sensitivities measured on the network itself
// (network_lock_checks.cpp) and the network's predicted start (network_start.cpp).

#include <limits>
#include <string>
#include <vector>

#include "nsprc/prc/interaction_function.h"
#include "nsprc/prc/network_coupling.h"
#include "nsprc/prc/network_phase_model.h"

namespace nsprc::network_internal {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The cycles of a composite model's instances and what the quadrature of each term needs: the
// analysis itself, and again at nearby parameter values. Not to be copied (it points into itself).
struct Prepared {
  Prepared() = default;
  Prepared(const Prepared&) = delete;
  NetworkCoupling coupling;  // instances and network periods; terms named, their H not tabulated
  std::vector<CoupledPair> coupled;
  std::vector<CouplingFunction> functions;
  std::vector<InteractionQuadrature> terms;  // of coupled[k] and functions[k]
  // Per term, the first term with the same H: the same function (NetworkView::TermKey) of the
  // same instance cycles, as a pathway repeated along a chain is; itself if none.
  std::vector<int> same_as;
};

// network_instances.cpp

// False (with prepared.coupling.failed_instance set) if an instance's cycle or iPRC failed.
bool Prepare(const HybridModel& composite, const NetworkCouplingOptions& options,
             Prepared& prepared);

// The network's accuracy for instance `name` alone: its per-state tolerances ("hip.I") by the
// instance's own state names ("I"), the other instances' left out.
Accuracy AccuracyForInstance(Accuracy accuracy, const std::string& name);

// network_locks.cpp

// The pairs in the order of their first term, each refined on its own worker (`threads`, 0: all).
// `same_as`: per term, the first term with the same H (Prepared::same_as). A pair whose terms and
// instances are an earlier pair's (a chain's joints) has its drift and locks.
void FindPairs(NetworkCoupling& run, const std::vector<InteractionQuadrature>& terms,
               const std::vector<int>& same_as, double tolerance, bool stable_only, int threads);

// Instance phases from the lags of the pairs (nan: that pair is left out), spreading from the
// first pair's first instance; an instance no lag reaches starts at phase 0.
std::vector<double> PhasesFromLags(const NetworkCoupling& run, const std::vector<double>& lags);

// Each pair's lag, second minus first, in [0, 1), from the instances' phases.
std::vector<double> PairLagsOf(const NetworkCoupling& run, const std::vector<double>& phases);

// A stable lock of the whole network: the phases of one group's stable lock, with the first
// stable lock of every other group, and the locks they come from.
struct StableConfiguration {
  std::vector<double> phases;
  std::vector<const NetworkLock*> locks;
};

// The stable locks as whole configurations. Groups of instances that no term joins lock each on
// its own (FindNetworkLocks: the others' phases nan): each group's stable locks, each with the
// first stable lock of every other group, so that every pair has its lag.
std::vector<StableConfiguration> StableConfigurations(const std::vector<NetworkLock>& locks);

// Each pair's first stable lag (nan where it has none).
std::vector<double> FirstStableLags(const NetworkCoupling& run);

// The predicted configurations, as a lag per pair: each stable lag of a single pair, or the
// first stable lag of each pair; when the pairs are not the network (unless `pairs_only`), each
// of the whole network's stable locks.
std::vector<std::vector<double>> Configurations(const NetworkCoupling& run,
                                                bool pairs_only = false);

// The whole network's phase model from the instances' periods and the terms' H, every H times
// `strength`.
// `zeros`: whose terms zero to accuracy are zero here (the unperturbed run's, for the models at
// p +- h: a zero term's noise has no derivative); `run` itself by default.
PhaseModel PhaseModelOf(const NetworkCoupling& run,
                        const std::vector<InteractionQuadrature>& terms, double strength = 1.0,
                        const NetworkCoupling* zeros = nullptr);

// Each pair's stable lag with every H times `strength` nearest its lag in `near` (nan where that
// is nan or there is none).
std::vector<double> PredictedPairLags(const NetworkCoupling& run,
                                      const std::vector<InteractionQuadrature>& terms,
                                      double strength, const std::vector<double>& near);

// The pair lags of the whole network's stable lock with every H times `strength` nearest the
// pair lags `near` (nan if it has none).
std::vector<double> PredictedNetworkLags(const NetworkCoupling& run,
                                         const std::vector<InteractionQuadrature>& terms,
                                         double strength, const std::vector<double>& near);

// The pair's drift at psi with the terms of `p` (the model at p +- h); a term zero to the
// unperturbed cycles' accuracy (in `run`) is zero there too: its noise has no derivative.
double ExactDrift(const NetworkCoupling& run, const Prepared& p, const PairLocking& pair,
                  double psi);

// network_lock_checks.cpp

// Each configuration's locks measured on the network at each of `strengths` (run.checks).
void CheckLocks(NetworkCoupling& run, const HybridModel& model, const CycleOptions& cycles,
                const std::vector<double>& strengths,
                const std::vector<InteractionQuadrature>& terms);

// d lag / dp of each stable lock for each of options.lag_parameters (run.lag_sensitivities).
void FindLagSensitivities(NetworkCoupling& run, const HybridModel& model,
                          const NetworkCouplingOptions& options,
                          const std::vector<InteractionQuadrature>& terms);

// network_start.cpp

// The longest period of the instances on their own: about the network's, for the search's horizon.
double LongestOwnPeriod(const NetworkCoupling& run);

// The composite state with each instance on its own cycle at `phases` (in cycles; an instance
// without a cycle at its initial state).
Vector StateAtPhases(const NetworkCoupling& run, const HybridModel& model,
                     const std::vector<double>& phases);

}  // namespace nsprc::network_internal
