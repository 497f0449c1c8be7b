#pragma once

// The coupling analysis of a network (docs/method.md, "Coupling"): each instance's own cycle
// and iPRC, the phase interaction function H of every coupling term, the drift of each coupled
// pair's relative phase and its zeros, the locked lags; and, to check them, the network's own
// cycle started at the prediction at several coupling strengths.

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "nsprc/prc/adjoint_iprc.h"
#include "nsprc/prc/network_phase_model.h"
#include "nsprc/prc/phase_locking.h"

namespace nsprc {

// An instance's own cycle, and its iPRC if a coupling term drives it.
// The cycle of an instance that no coupling term reads or drives: not sought, so not ok.
std::shared_ptr<const LimitCycle> NotSoughtCycle();

struct InstanceCycle {
  std::string name;
  std::shared_ptr<const HybridModel> model;  // the instance alone, as configured in the network
  // Shared with its twins (the same model, parameters and initial state): a cycle and an iPRC
  // hold a period's trajectory, and a chain of N joints has N - 1 twins.
  std::shared_ptr<const LimitCycle> cycle = NotSoughtCycle();
  bool driven = false;
  std::shared_ptr<const Iprc> iprc = std::make_shared<const Iprc>();
  // Its period in the locked network as far as single drivers decide it: the period of the
  // undriven instance at the root of its chain of drivers (its own if it has none, several, or a
  // loop of them).
  double network_period = 0.0;  // empty unless driven and the cycle is ok
};

// H of one coupling term on the lags: the driven instance's phase advance per unit time when
// the driver is ahead by psi.
struct CouplingTermResult {
  std::string name;
  int driven = -1, driver = -1;  // instances
  std::vector<double> h;
  // How far H moves when the quadrature's steps are halved (the largest change over
  // kQuadratureCheckLags lags): some 1e-13 of max |H| for a term that is finite on the cycles.
  // Beyond kQuadratureTolerance of it, H is not resolved (a term singular on the cycles).
  double quadrature_error = 0.0;
  // The error H inherits from the cycles' states (InteractionQuadrature::StateErrorFloor).
  double state_error = 0.0;
  // Every |H| within kZeroMargin times state_error, and quadrature_error within state_error: H
  // is zero to the cycles' accuracy, and h is set to zeros (the term vanishes on the cycles: its
  // noise has no locks).
  bool zero_to_accuracy = false;
  // quadrature_error within kQuadratureTolerance of max |H|, and state_error within that or
  // kStateErrorCeiling: a term the states' own errors move by more is not known (singular on the
  // cycles, as 1 / (r^2 - 1) is on r = 1), and no "zero" either.
  bool Resolved() const;
};
inline constexpr int kQuadratureCheckLags = 4;
inline constexpr double kQuadratureTolerance = 1e-6;
inline constexpr double kZeroMargin = 100.0;
// H is a rate (phase per unit time, relative to the instance's own): an uncertainty of 1e-5 of
// the frequency is as loose as a result can be and still called known.
inline constexpr double kStateErrorCeiling = 1e-5;

// Two coupled instances: psi is the phase of `second` minus that of `first`, in cycles, and its
// drift d psi / dt times the period of `first` (cycles per cycle), from every term between them;
// an instance that only drives the other runs at its network period.
struct PairLocking {
  int first = -1, second = -1;
  std::vector<double> drift;
  std::vector<LockedLag> locks;
};

// The network's own cycle, started at a predicted configuration at one coupling strength.
struct LockCheck {
  // Which predicted configuration, counting the stable ones only: the single pair's stable lags,
  // the pairs' first stable lags (one configuration), or the whole network's stable locks in the
  // order of network_locks (which lists the unstable ones too).
  int configuration = 0;
  double coupling_scale = 1.0;
  // The cycle's: "ok" or why not; kNoLockPredicted if the configuration has no stable lock at
  // this strength (its detuning exceeds the coupling there, or the lock is a saddle-node's
  // touching zero): nothing to compare, so the network is not run (a skip, not a failure).
  std::string status;
  std::string message;  // the cycle's message when not ok
  double period = 0.0;
  std::vector<double> predicted;  // per pair (nan: the pair has no stable lag)
  std::vector<double> measured;   // per pair (nan if the cycle was not found)
  // Largest |measured - predicted| over the pairs, in cycles; nan if a predicted lag went
  // unmeasured or none was compared.
  double error = 0.0;
  bool skipped() const;  // status kNoLockPredicted
};
inline constexpr const char* kNoLockPredicted = "no_lock_predicted";

// How a parameter moves a stable locked lag: d psi* / dp = -(d drift / dp) / (d drift / d psi)
// at the lock, the numerator a central difference of the drift (every cycle and iPRC it needs
// found again at p +- a relative 1e-4). Where the pairs are not the network, the same for the
// whole network's phase model at each of its stable locks (-J^{-1} d drift / dp in the relative
// phases, LockPhaseSensitivity), each pair's the difference of its instances'. With the check,
// the same measured on the network: its cycle's lags at p +- 1%, as a central difference.
struct LagSensitivity {
  int parameter = -1;  // the composite's
  int pair = -1;       // into NetworkCoupling::pairs
  // Where the pairs are not the network: which of its stable locks (LockCheck::configuration),
  // the sensitivity that of the whole network's phase model there. -1 where the pairs are the
  // network (the pair's own stable lag).
  int configuration = -1;
  double lag = 0.0;    // the stable lag, in cycles
  double dlag_dp = 0.0;  // cycles per unit of the parameter (nan if the drift could not be had)
  double measured_dlag_dp = std::numeric_limits<double>::quiet_NaN();
  std::string status = "ok";  // why not: a cycle it needed was not found (or singular_lock)
};

struct NetworkCoupling {
  std::vector<double> lags;  // psi = i / n
  std::vector<InstanceCycle> instances;
  std::vector<CouplingTermResult> terms;
  std::vector<PairLocking> pairs;
  std::vector<LockCheck> checks;
  std::vector<LagSensitivity> lag_sensitivities;
  // Whether the pairs' lags are the network's locked state: true when every instance is driven
  // by at most one other and no loop of drivers goes round three or more (chains, trees, an
  // isolated two-way pair).
  bool pairs_are_network = true;
  // When the pairs are not the network (an instance with two drivers, a loop of three or more):
  // the whole network's stable locks, from its phase model (network_phase_model.h).
  std::vector<NetworkLock> network_locks;
  // The starts they were sought from, and how many relaxed to a lock (NetworkLockSearch): a lock
  // whose basin holds none of them is missed, so the count of locks is "from so many starts".
  int starts_tried = 0;
  int starts_settled = 0;
  // Whether that search ran to its end (an interrupt may stop it, leaving network_locks short).
  bool network_locks_done = false;
  // Empty unless an instance's own cycle or iPRC failed: its name (it is the last of
  // `instances`, whose cycle and iPRC say why; nothing after it is computed).
  std::string failed_instance;
  // Stopped by the cycle options' SimulationOptions::stop_requested (or an Interrupted thrown by
  // `progress`): the stages before it are complete, the rest is missing.
  bool interrupted = false;

  // Whether a term's h or a pair's drift has its value at every lag: an interrupted run may have
  // stopped before it (then it is empty).
  bool Tabulated(const std::vector<double>& values) const {
    return !lags.empty() && values.size() == lags.size();
  }
};

struct NetworkCouplingOptions {
  CycleOptions cycle;
  IprcOptions iprc;  // record_dense is set by the analysis
  int lags = 100;
  bool check = false;
  // The coupling strengths the check runs the network at, as multiples of its coupling_scale.
  std::vector<double> check_strengths = {1.0, 0.5, 0.25};
  int threads = 0;
  std::vector<int> lag_parameters;  // the composite's parameters whose d psi* / dp to find
  // The locks' zeros are refined on H at the exact lag to this, in cycles.
  double lock_tolerance = 1e-11;
  // Only the stable locks (the zeros where the grid's drift falls), as a start needs.
  bool stable_locks_only = false;
  // H coarser (z interpolated between the cycle's step propagators, the quadrature over runs of
  // kStartQuadratureSteps integration steps), as a start needs it.
  bool coarse_quadrature = false;
};

// `composite` must show a network (HybridModel::network()) with at least one coupling term
// (std::logic_error otherwise: the api checks it as input). `progress(done, total)` counts the
// terms, the starts of the whole network's phase model (when the pairs are not the network), then
// the check. options.cycle.simulation.stop_requested is asked between stages and inside every
// cycle search (NetworkCoupling::interrupted).
NetworkCoupling AnalyzeNetworkCoupling(const HybridModel& composite,
                                       const NetworkCouplingOptions& options,
                                       const std::function<void(int, int)>& progress = {});

// The network's instances in the groups that coupling terms connect (either way), each
// ascending, in the order of their first instance. More than one: their relative phases are
// neutral, and the network has no isolated cycle.
std::vector<std::vector<int>> CoupledGroups(const NetworkView& network);

// Why a network whose instances form groups that no term joins has no cycle, for the message of
// a search that failed ("; no coupling term connects the instances' groups {a, b}, {c}: ...",
// to append), or "" if it is no such network (or no network).
std::string SeparateGroupsNote(const HybridModel& model);

// The network's own cycle sought from x0, near a cycle of about `period` (FindLimitCycle with
// CycleOptions::near_cycle_period), Newton restarted from where it stopped while it has not
// converged: the lags relax slowly under weak coupling.
LimitCycle FindNetworkCycleFrom(const HybridModel& composite, const Vector& x0, double period,
                                const CycleOptions& options);

// Where to seek a network's cycle: every coupled instance on its own cycle, at the phases of the
// first stable locked lag of each pair that the weak-coupling analysis predicts (on kStartLags
// lags). From the model's initial state, where all instances start in phase, the lags would
// relax at the coupling's slow rate, hundreds of periods for sns-chain-8.
struct PredictedStart {
  struct Lag {
    std::string pair;  // "hip-knee": the second's phase minus the first's
    double lag = 0.0;  // in cycles
  };
  Vector x0;               // empty if there is no prediction
  double period = 0.0;     // the longest of the instances' own periods
  std::vector<Lag> lags;   // per coupled pair
  std::string reason;      // why there is none (empty for a model that is not a network)
  bool ok() const { return x0.size() > 0; }
};
inline constexpr int kStartLags = 16;
// The weak-coupling prediction itself is off by O(strength) from the network (0.0014 cycles for
// sns-leg): a finer root would not bring the start closer, and 1e-4 is well inside Newton's reach.
inline constexpr double kStartLockTolerance = 1e-4;
// For the same reason the start's H is coarser (NetworkCouplingOptions::coarse_quadrature), far
// more accurate than 1e-4 still: its quadrature over runs of 8 of the driven's integration steps
// (8 times cheaper), and z from the cycle's step propagators (the adjoint integrated no more).
inline constexpr int kStartQuadratureSteps = 8;
// The start's H reads each instance's z from its dense record; its iPRC samples only check the
// normalisation, which a few phases (and both sides of every event) do: each phase inside a step
// costs a propagator of its own (250, the default, were a fifth of the 10-joint chain's start).
inline constexpr int kStartIprcPhases = 8;
PredictedStart PredictNetworkStart(const HybridModel& composite, const CycleOptions& options);

}  // namespace nsprc
