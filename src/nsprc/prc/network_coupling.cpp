#include "nsprc/prc/network_coupling.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "nsprc/model/network.h"
#include "nsprc/prc/connected_groups.h"
#include "nsprc/prc/interaction_function.h"
#include "nsprc/prc/parallel_for.h"

namespace nsprc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Coupling term k of the network as the quadrature sees it: the composite state is assembled
// from the two instances' states (no other instance's is read), the sides of the term's own
// surfaces from their signs there.
CouplingFunction CouplingFunctionOf(const HybridModel& composite, const NetworkView& network, int k) {
  const CouplingTermInfo& info = network.couplings()[k];
  const NetworkInstance& driven = network.instances()[info.driven];
  const NetworkInstance& driver = network.instances()[info.driver];
  struct Point {
    Vector x;
    DiscreteState d;
  };
  auto at = [&composite, &info, &driven, &driver](const double* xd, const double* xD) -> Point& {
    // Sized once (the quadrature calls this at every node): what the last term left in other
    // instances' states and sides is never read.
    thread_local Point p;
    if (p.x.size() != composite.num_states() ||
        p.d.side.size() != static_cast<size_t>(composite.num_surfaces()) ||
        p.d.sliding.size() != static_cast<size_t>(composite.num_walls())) {
      p.x.setZero(composite.num_states());
      p.d.side.assign(composite.num_surfaces(), 1);
      p.d.sliding.assign(composite.num_walls(), 0);
    }
    if (p.d.choice != composite.choices()) p.d.choice = composite.choices();
    for (int i = 0; i < driven.num_states; ++i) p.x[driven.first_state + i] = xd[i];
    for (int i = 0; i < driver.num_states; ++i) p.x[driver.first_state + i] = xD[i];
    for (int s : info.surfaces) p.d.side[s] = composite.Surface(s, p.d, p.x.data()) >= 0 ? 1 : -1;
    return p;
  };
  CouplingFunction g;
  g.target = info.target_state - driven.first_state;
  g.num_switches = static_cast<int>(info.surfaces.size());
  g.value = [&composite, &network, k, at](const double* xd, const double* xD) {
    Point& p = at(xd, xD);
    return network.Coupling(k, p.d, p.x.data(), composite.parameters().data());
  };
  g.switches = [&composite, &info, at](const double* xd, const double* xD, double* s) {
    Point& p = at(xd, xD);
    for (size_t i = 0; i < info.surfaces.size(); ++i) {
      s[i] = composite.Surface(info.surfaces[i], p.d, p.x.data());
    }
  };
  return g;
}

// The network's accuracy for instance `name` alone: its per-state tolerances ("hip.I") by the
// instance's own state names ("I"), the other instances' left out.
Accuracy AccuracyForInstance(Accuracy accuracy, const std::string& name) {
  const std::string prefix = name + ".";
  std::vector<std::pair<std::string, double>> own;
  for (const auto& [state, value] : accuracy.atol.by_name) {
    if (state.starts_with(prefix)) own.emplace_back(state.substr(prefix.size()), value);
  }
  accuracy.atol.by_name = std::move(own);
  return accuracy;
}

// An earlier sought instance of the same model with the same parameter values, choices, initial
// state and tolerances, whose cycle instance i can take, as every joint of sns-chain-N after the
// first can (-1 if none). With `iprc_accuracy`, one that is driven and whose iPRC it can take
// too: the iPRCs' per-instance tolerances agree.
int TwinOf(const std::vector<InstanceCycle>& instances, const std::vector<bool>& sought,
           const NetworkView& network, const Accuracy& accuracy, size_t i,
           const Accuracy* iprc_accuracy = nullptr) {
  auto same = [](const Vector& a, const Vector& b) { return a.size() == b.size() && a == b; };
  const HybridModel& alone = *instances[i].model;
  for (size_t j = 0; j < i; ++j) {
    const HybridModel& other = *instances[j].model;
    if (!sought[j]) continue;
    if (iprc_accuracy != nullptr &&
        (!instances[j].driven ||
         AccuracyForInstance(*iprc_accuracy, instances[j].name).atol.by_name !=
             AccuracyForInstance(*iprc_accuracy, instances[i].name).atol.by_name)) {
      continue;
    }
    if (network.instances()[j].model == network.instances()[i].model &&
        same(other.parameters(), alone.parameters()) &&
        other.choices() == alone.choices() && same(other.InitialState(), alone.InitialState()) &&
        AccuracyForInstance(accuracy, instances[j].name).atol.by_name ==
            AccuracyForInstance(accuracy, instances[i].name).atol.by_name) {
      return static_cast<int>(j);
    }
  }
  return -1;
}

}  // namespace

std::shared_ptr<const LimitCycle> NotSoughtCycle() {
  static const std::shared_ptr<const LimitCycle> not_sought = [] {
    LimitCycle cycle;
    cycle.status = CycleStatus::kNotConverged;
    cycle.message = "not sought: no coupling term reads or drives this instance";
    return std::make_shared<const LimitCycle>(std::move(cycle));
  }();
  return not_sought;
}

namespace {

// The instances' own cycles (and iPRCs of the driven ones); false with the run's status set if
// one fails.
bool FindInstanceCycles(NetworkCoupling& run, const HybridModel& composite,
                        const NetworkView& network, const CycleOptions& cycles,
                        const IprcOptions& iprc, int threads) {
  const int n = static_cast<int>(network.instances().size());
  std::vector<bool> sought(n, false);  // read or driven by a coupling term
  for (int i = 0; i < n; ++i) {
    InstanceCycle instance;
    instance.name = network.instances()[i].name;
    instance.model = network.Alone(i, composite);
    for (const CouplingTermInfo& c : network.couplings()) {
      sought[i] = sought[i] || c.driven == i || c.driver == i;
      instance.driven = instance.driven || c.driven == i;
    }
    run.instances.push_back(std::move(instance));
  }
  // Twins share one cycle, found by the first of them, and one iPRC, by the first driven one (a
  // chain's first joint may drive only).
  std::vector<int> cycle_from(n, -1), iprc_from(n, -1);
  std::vector<int> cycle_owners, iprc_owners;
  for (int i = 0; i < n; ++i) {
    if (!sought[i]) continue;
    const int twin = TwinOf(run.instances, sought, network, cycles.simulation.accuracy, i);
    cycle_from[i] = twin >= 0 ? twin : i;
    if (twin < 0) cycle_owners.push_back(i);
    if (!run.instances[i].driven) continue;
    const int driven_twin =
        TwinOf(run.instances, sought, network, cycles.simulation.accuracy, i, &iprc.accuracy);
    iprc_from[i] = driven_twin >= 0 ? driven_twin : i;
    if (driven_twin < 0) iprc_owners.push_back(i);
  }
  // Different instances' cycles are found side by side (a leg's hip, knee and ankle), then their
  // iPRCs; what fails or throws is reported as if they had been found one after the other.
  std::vector<std::shared_ptr<const LimitCycle>> cycle(n);
  std::vector<std::shared_ptr<const Iprc>> own_iprc(n);
  std::vector<std::exception_ptr> cycle_error(n), iprc_error(n);
  // body(i) for each of `indices` on the cores, what it throws kept in errors[i].
  const auto side_by_side = [&](const std::vector<int>& indices,
                                std::vector<std::exception_ptr>& errors, const auto& body) {
    ParallelFor(static_cast<int>(indices.size()), threads, [&](int, int k) {
      try {
        body(indices[k]);
      } catch (...) {
        errors[indices[k]] = std::current_exception();
      }
    });
  };
  side_by_side(cycle_owners, cycle_error, [&](int i) {
    const HybridModel& alone = *run.instances[i].model;
    CycleOptions own = cycles;
    own.simulation.accuracy =
        AccuracyForInstance(cycles.simulation.accuracy, run.instances[i].name);
    cycle[i] =
        std::make_shared<const LimitCycle>(FindLimitCycle(alone, alone.InitialState(), own));
  });
  // The first instance whose cycle failed: no iPRC after it is needed.
  int first_failed = n;
  for (int i : cycle_owners) {
    if (cycle_error[i] || !cycle[i]->ok()) {
      first_failed = i;
      break;
    }
  }
  std::vector<int> needed;
  for (int i : iprc_owners) {
    if (i < first_failed) needed.push_back(i);
  }
  side_by_side(needed, iprc_error, [&](int i) {
    IprcOptions own = iprc;
    own.accuracy = AccuracyForInstance(iprc.accuracy, run.instances[i].name);
    own_iprc[i] = std::make_shared<const Iprc>(
        ComputeIprc(*run.instances[i].model, *cycle[cycle_from[i]], own));
  });
  for (int i = 0; i < n; ++i) {
    if (!sought[i]) continue;
    InstanceCycle& instance = run.instances[i];
    if (cycle_error[i]) std::rethrow_exception(cycle_error[i]);
    instance.cycle = cycle[cycle_from[i]];
    if (!instance.cycle->ok()) {
      run.failed_instance = instance.name;
      return false;
    }
    if (!instance.driven) continue;
    if (iprc_error[i]) std::rethrow_exception(iprc_error[i]);
    instance.iprc = own_iprc[iprc_from[i]];
    if (!instance.iprc->ok()) {
      run.failed_instance = instance.name;
      return false;
    }
  }
  return true;
}

// d psi / dt times T_first for the pair's terms at lag psi, from H at the lag each term sees.
double Drift(const NetworkCoupling& run, const PairLocking& pair,
             const std::function<double(int term, double lag)>& h, double psi) {
  double first = 1.0, second = 1.0;  // 1 + the H each instance receives from the other
  bool first_driven = false, second_driven = false;
  for (size_t k = 0; k < run.terms.size(); ++k) {
    const CouplingTermResult& term = run.terms[k];
    if (term.driven == pair.first && term.driver == pair.second) {
      first += h(static_cast<int>(k), psi);
      first_driven = true;
    }
    if (term.driven == pair.second && term.driver == pair.first) {
      second += h(static_cast<int>(k), -psi);
      second_driven = true;
    }
  }
  // An instance that only drives the other runs at the rate its own drivers set.
  const InstanceCycle& a = run.instances[pair.first];
  const InstanceCycle& b = run.instances[pair.second];
  const double rate_first = first_driven ? first / a.cycle->period : 1.0 / a.network_period;
  const double rate_second = second_driven ? second / b.cycle->period : 1.0 / b.network_period;
  return a.cycle->period * (rate_second - rate_first);
}

// Each instance's period in the locked network as far as a chain of single drivers decides it:
// the period of the undriven instance at the chain's root. An instance with two drivers, or on a
// loop of them, keeps its own, and the pairs' lags are then not the network's.
void SetNetworkPeriods(NetworkCoupling& run) {
  std::vector<std::set<int>> drivers(run.instances.size());
  for (const CouplingTermResult& term : run.terms) drivers[term.driven].insert(term.driver);
  for (size_t i = 0; i < run.instances.size(); ++i) {
    InstanceCycle& instance = run.instances[i];
    instance.network_period = instance.cycle->period;
    if (drivers[i].size() > 1) run.pairs_are_network = false;
    std::vector<int> path{static_cast<int>(i)};
    int j = static_cast<int>(i);
    while (drivers[j].size() == 1) {
      j = *drivers[j].begin();
      const auto seen = std::find(path.begin(), path.end(), j);
      if (seen != path.end()) {  // a loop: no root; around three or more, the pairs leave it out
        if (path.end() - seen >= 3) run.pairs_are_network = false;
        break;
      }
      path.push_back(j);
    }
    if (drivers[j].empty()) instance.network_period = run.instances[j].cycle->period;
  }
}

// Term k's H at the exact lag, times `strength`. A term zero to the cycles' accuracy is zero here
// too: its noise has no zeros to refine.
double ExactH(const NetworkCoupling& run, const std::vector<InteractionQuadrature>& terms, int k,
              double strength, double lag) {
  return run.terms[k].zero_to_accuracy ? 0.0 : strength * terms[k].At(lag);
}

// The pair's drift on the lag grid (H from the table) and its zeros refined with H at the exact
// lag, every H times `strength`.
std::pair<std::vector<double>, std::vector<LockedLag>> DriftAndLocks(
    const NetworkCoupling& run, const PairLocking& pair,
    const std::vector<InteractionQuadrature>& terms, double strength, double tolerance = 1e-11,
    bool stable_only = false) {
  const int n = static_cast<int>(run.lags.size());
  // On the grid psi and -psi are both grid points.
  auto tabulated = [&](int k, double lag) {
    const int i = static_cast<int>(std::lround(lag * n)) % n;
    return strength * run.terms[k].h[(i + n) % n];
  };
  auto exact = [&](int k, double lag) { return ExactH(run, terms, k, strength, lag); };
  std::vector<double> drift;
  for (double psi : run.lags) drift.push_back(Drift(run, pair, tabulated, psi));
  std::vector<LockedLag> locks =
      FindLockedLags(drift, [&](double psi) { return Drift(run, pair, exact, psi); }, tolerance,
                     1e-6, stable_only);
  return {std::move(drift), std::move(locks)};
}

// The pairs in the order of their first term, each refined on its own worker (`threads`, 0: all).
// `same_as`: per term, the first term with the same H (Prepared::same_as). A pair whose terms and
// instances are an earlier pair's (a chain's joints) has its drift and locks.
void FindPairs(NetworkCoupling& run, const std::vector<InteractionQuadrature>& terms,
               const std::vector<int>& same_as, double tolerance, bool stable_only, int threads) {
  std::set<std::pair<int, int>> seen;
  for (const CouplingTermResult& term : run.terms) {
    const auto key = std::minmax(term.driven, term.driver);
    if (!seen.insert(key).second) continue;
    PairLocking pair;
    pair.first = key.first;
    pair.second = key.second;
    run.pairs.push_back(std::move(pair));
  }
  // What a pair's drift depends on: both instances' cycles and network periods, and its terms
  // each way (as their first twins, with their zero flags) in the order Drift sums them.
  using PairKey = std::tuple<const LimitCycle*, const LimitCycle*, double, double,
                             std::vector<std::pair<int, bool>>, std::vector<std::pair<int, bool>>>;
  std::vector<int> twin(run.pairs.size());
  std::map<PairKey, int> first_with;
  for (size_t p = 0; p < run.pairs.size(); ++p) {
    const PairLocking& pair = run.pairs[p];
    const InstanceCycle& a = run.instances[pair.first];
    const InstanceCycle& b = run.instances[pair.second];
    PairKey key{a.cycle.get(), b.cycle.get(), a.network_period, b.network_period, {}, {}};
    for (size_t k = 0; k < run.terms.size(); ++k) {
      const CouplingTermResult& term = run.terms[k];
      const std::pair<int, bool> entry{same_as[k], term.zero_to_accuracy};
      if (term.driven == pair.first && term.driver == pair.second) std::get<4>(key).push_back(entry);
      if (term.driven == pair.second && term.driver == pair.first) std::get<5>(key).push_back(entry);
    }
    twin[p] = first_with.emplace(std::move(key), static_cast<int>(p)).first->second;
  }
  std::vector<int> own;
  for (size_t p = 0; p < run.pairs.size(); ++p) {
    if (twin[p] == static_cast<int>(p)) own.push_back(static_cast<int>(p));
  }
  ParallelFor(static_cast<int>(own.size()), threads, [&](int, int i) {
    PairLocking& pair = run.pairs[own[i]];
    std::tie(pair.drift, pair.locks) = DriftAndLocks(run, pair, terms, 1.0, tolerance, stable_only);
  });
  for (size_t p = 0; p < run.pairs.size(); ++p) {
    if (twin[p] == static_cast<int>(p)) continue;
    run.pairs[p].drift = run.pairs[twin[p]].drift;
    run.pairs[p].locks = run.pairs[twin[p]].locks;
  }
}

// Instance phases from the lags of the pairs (nan: that pair is left out), spreading from the
// first pair's first instance; an instance no lag reaches starts at phase 0.
std::vector<double> PhasesFromLags(const NetworkCoupling& run, const std::vector<double>& lags) {
  std::vector<double> phases(run.instances.size(), kNaN);
  phases[run.pairs.empty() ? 0 : run.pairs[0].first] = 0.0;
  for (bool grew = true; grew;) {
    grew = false;
    for (size_t p = 0; p < run.pairs.size(); ++p) {
      const PairLocking& pair = run.pairs[p];
      if (std::isnan(lags[p])) continue;
      const bool a = !std::isnan(phases[pair.first]), b = !std::isnan(phases[pair.second]);
      if (a && !b) phases[pair.second] = phases[pair.first] + lags[p];
      if (b && !a) phases[pair.first] = phases[pair.second] - lags[p];
      grew = grew || a != b;
    }
  }
  for (double& phase : phases) {
    if (std::isnan(phase)) phase = 0.0;
  }
  return phases;
}

// Each pair's lag, second minus first, in [0, 1), from the instances' phases.
std::vector<double> PairLagsOf(const NetworkCoupling& run, const std::vector<double>& phases) {
  std::vector<double> lags;
  for (const PairLocking& pair : run.pairs) {
    lags.push_back(WrapLag(phases[pair.second] - phases[pair.first], 1e-9));
  }
  return lags;
}

// A stable lock of the whole network: the phases of one group's stable lock, with the first
// stable lock of every other group, and the locks they come from.
struct StableConfiguration {
  std::vector<double> phases;
  std::vector<const NetworkLock*> locks;
};

// The stable locks as whole configurations. Groups of instances that no term joins lock each on
// its own (FindNetworkLocks: the others' phases nan): each group's stable locks, each with the
// first stable lock of every other group, so that every pair has its lag.
std::vector<StableConfiguration> StableConfigurations(const std::vector<NetworkLock>& locks) {
  std::vector<std::vector<const NetworkLock*>> groups;  // by the instances they lock
  for (const NetworkLock& lock : locks) {
    if (!lock.stable()) continue;
    auto same_group = [&](const std::vector<const NetworkLock*>& g) {
      for (size_t i = 0; i < lock.phases.size(); ++i) {
        if (std::isnan(lock.phases[i]) != std::isnan(g.front()->phases[i])) return false;
      }
      return true;
    };
    const auto at = std::find_if(groups.begin(), groups.end(), same_group);
    if (at == groups.end()) {
      groups.push_back({&lock});
    } else {
      at->push_back(&lock);
    }
  }
  std::vector<StableConfiguration> out;
  for (size_t g = 0; g < groups.size(); ++g) {
    for (size_t l = g == 0 ? 0 : 1; l < groups[g].size(); ++l) {
      StableConfiguration c{groups[g][l]->phases, {groups[g][l]}};
      for (size_t other = 0; other < groups.size(); ++other) {
        if (other == g) continue;
        c.locks.push_back(groups[other].front());
        for (size_t i = 0; i < c.phases.size(); ++i) {
          if (std::isnan(c.phases[i])) c.phases[i] = groups[other].front()->phases[i];
        }
      }
      out.push_back(std::move(c));
    }
  }
  return out;
}

// The stable locks as lags per pair, in the order of StableConfigurations.
std::vector<std::vector<double>> StableLockLags(const NetworkCoupling& run,
                                                const std::vector<NetworkLock>& locks) {
  std::vector<std::vector<double>> out;
  for (const StableConfiguration& c : StableConfigurations(locks)) {
    out.push_back(PairLagsOf(run, c.phases));
  }
  return out;
}

// The predicted configurations, as a lag per pair: each stable lag of a single pair, or the
// first stable lag of each pair; when the pairs are not the network (unless `pairs_only`), each
// of the whole network's stable locks.
std::vector<std::vector<double>> Configurations(const NetworkCoupling& run,
                                                bool pairs_only = false) {
  std::vector<std::vector<double>> out;
  if (!run.pairs_are_network && !pairs_only) return StableLockLags(run, run.network_locks);
  if (run.pairs.size() == 1) {
    for (const LockedLag& lock : run.pairs[0].locks) {
      if (lock.stable()) out.push_back({lock.lag});
    }
    return out;
  }
  std::vector<double> lags;
  for (const PairLocking& pair : run.pairs) {
    double first_stable = kNaN;
    for (const LockedLag& lock : pair.locks) {
      if (lock.stable() && std::isnan(first_stable)) first_stable = lock.lag;
    }
    lags.push_back(first_stable);
  }
  out.push_back(lags);
  return out;
}

// The first time instance i's own phase reference occurs on the network's cycle. An instance
// whose section the network's phase zero lies on (in phase with the instance that sets it, to
// the state's error) crosses it there: the integration counts that crossing as already past at
// t = 0 and as still ahead at T, so no event records it.
double PhaseEventTime(const HybridModel& model, const LimitCycle& cycle,
                      const NetworkInstance& instance) {
  for (const Event& e : cycle.trajectory.events) {
    if (IsPhaseReference(instance.phase, e)) return e.t;
  }
  const PhaseReference& ref = instance.phase;
  const int k = ref.surface;
  if (k < 0 || ref.liftoff_wall >= 0 || ref.sliding_exit || cycle.x0.size() == 0) return kNaN;
  Vector grad(model.num_states()), f(model.num_states());
  model.SurfaceGradient(k, cycle.discrete0, cycle.x0.data(), grad.data());
  model.FreeField(cycle.discrete0, cycle.x0.data(), f.data());
  if (grad.dot(f) * ref.direction <= 0) return kNaN;  // not crossing it the reference's way
  const double g = model.Surface(k, cycle.discrete0, cycle.x0.data());
  const double scale = std::max(1.0, cycle.x0.norm());
  // Relative to the state's size: above the integration's noise there (about 1e-9), and a lag
  // it could hide is below what the check resolves.
  constexpr double kOnSection = 1e-7;
  return std::abs(g) <= kOnSection * scale * grad.norm() ? 0.0 : kNaN;
}

// The stable zero of the pair's drift with every H times `strength` nearest `near` (nan if none).
double PredictedLag(const NetworkCoupling& run, const PairLocking& pair,
                    const std::vector<InteractionQuadrature>& terms, double strength,
                    double near) {
  double best = kNaN;
  for (const LockedLag& lock : DriftAndLocks(run, pair, terms, strength).second) {
    if (lock.stable() && (std::isnan(best) || LagDistance(lock.lag, near) < LagDistance(best, near))) {
      best = lock.lag;
    }
  }
  return best;
}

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

// False (with prepared.coupling.failed_instance set) if an instance's cycle or iPRC failed.
bool Prepare(const HybridModel& composite, const NetworkCouplingOptions& options,
             Prepared& prepared) {
  const NetworkView& network = *composite.network();
  IprcOptions iprc = options.iprc;
  iprc.record_dense = true;
  iprc.coarse_dense = options.coarse_quadrature;
  NetworkCoupling& c = prepared.coupling;
  if (!FindInstanceCycles(c, composite, network, options.cycle, iprc, options.threads)) {
    return false;
  }
  for (int k = 0; k < static_cast<int>(network.couplings().size()); ++k) {
    const CouplingTermInfo& info = network.couplings()[k];
    prepared.coupled.push_back({c.instances[info.driven].cycle.get(), c.instances[info.driven].iprc.get(),
                                c.instances[info.driver].cycle.get()});
    prepared.functions.push_back(CouplingFunctionOf(composite, network, k));
    c.terms.push_back({info.name, info.driven, info.driver, {}});
  }
  // After the two vectors above are complete: each quadrature points into them.
  std::map<std::tuple<const LimitCycle*, const Iprc*, const LimitCycle*, std::string>, int> first;
  for (size_t k = 0; k < prepared.coupled.size(); ++k) {
    prepared.terms.emplace_back(prepared.coupled[k], prepared.functions[k],
                                options.coarse_quadrature ? kStartQuadratureSteps : 1);
    const CoupledPair& pair = prepared.coupled[k];
    std::string key = network.TermKey(static_cast<int>(k), composite);
    const int index = static_cast<int>(k);
    prepared.same_as.push_back(
        key.empty() ? index
                    : first.emplace(std::make_tuple(pair.driven, pair.iprc, pair.driver, std::move(key)),
                                    index).first->second);
  }
  SetNetworkPeriods(c);
  return true;
}

// The whole network's phase model from the instances' periods and the terms' H, every H times
// `strength`.
// `zeros`: whose terms zero to accuracy are zero here (the unperturbed run's, for the models at
// p +- h: a zero term's noise has no derivative); `run` itself by default.
PhaseModel PhaseModelOf(const NetworkCoupling& run,
                        const std::vector<InteractionQuadrature>& terms, double strength = 1.0,
                        const NetworkCoupling* zeros = nullptr) {
  const NetworkCoupling& zero_source = zeros != nullptr ? *zeros : run;
  PhaseModel model;
  for (const InstanceCycle& instance : run.instances) {
    model.periods.push_back(instance.cycle->period);
  }
  for (size_t k = 0; k < run.terms.size(); ++k) {
    const CouplingTermResult& term = run.terms[k];
    model.terms.push_back({term.driven, term.driver, term.h});
    const double scale = zero_source.terms[k].zero_to_accuracy ? 0.0 : strength;
    for (double& h : model.terms.back().h) h *= scale;
  }
  model.exact = [&zero_source, &terms, strength](int k, double lag) {
    return ExactH(zero_source, terms, k, strength, lag);
  };
  return model;
}

// Each pair's stable lag with every H times `strength` nearest its lag in `near` (nan where that
// is nan or there is none).
std::vector<double> PredictedPairLags(const NetworkCoupling& run,
                                      const std::vector<InteractionQuadrature>& terms,
                                      double strength, const std::vector<double>& near) {
  std::vector<double> lags;
  for (size_t p = 0; p < run.pairs.size(); ++p) {
    lags.push_back(std::isnan(near[p]) ? kNaN
                                       : PredictedLag(run, run.pairs[p], terms, strength, near[p]));
  }
  return lags;
}

// The pair lags of the whole network's stable lock with every H times `strength` nearest the
// pair lags `near` (nan if it has none).
std::vector<double> PredictedNetworkLags(const NetworkCoupling& run,
                                         const std::vector<InteractionQuadrature>& terms,
                                         double strength, const std::vector<double>& near) {
  std::vector<double> best(run.pairs.size(), kNaN);
  double best_distance = INFINITY;
  const std::vector<NetworkLock> locks =
      FindNetworkLocks(PhaseModelOf(run, terms, strength), 1e-9, /*stable_only=*/true);
  for (const std::vector<double>& lags : StableLockLags(run, locks)) {
    double distance = 0.0;
    for (size_t p = 0; p < lags.size(); ++p) {
      // A pair without a lag (a group with no stable lock) is as far as a lag can be.
      const double d = LagDistance(lags[p], near[p]);
      distance = std::max(distance, std::isnan(d) ? 0.5 : d);
    }
    if (distance < best_distance) {
      best_distance = distance;
      best = lags;
    }
  }
  return best;
}

// The pair's drift at psi with the terms of `p` (the model at p +- h); a term zero to the
// unperturbed cycles' accuracy (in `run`) is zero there too: its noise has no derivative.
double ExactDrift(const NetworkCoupling& run, const Prepared& p, const PairLocking& pair,
                  double psi) {
  return Drift(p.coupling, pair,
               [&](int k, double lag) { return ExactH(run, p.terms, k, 1.0, lag); }, psi);
}

// The longest period of the instances on their own: about the network's, for the search's horizon.
double LongestOwnPeriod(const NetworkCoupling& run) {
  double longest = 0.0;
  for (const InstanceCycle& own : run.instances) {
    if (own.cycle->ok()) longest = std::max(longest, own.cycle->period);
  }
  return longest;
}

// Phases, in cycles, this close below 1 are read as 0 (well below the locks' 1e-9 tolerance).
constexpr double kPhaseRounding = 1e-12;

// The composite state with each instance on its own cycle at `phases` (in cycles; an instance
// without a cycle at its initial state).
Vector StateAtPhases(const NetworkCoupling& run, const HybridModel& model,
                     const std::vector<double>& phases) {
  const NetworkView& network = *model.network();
  Vector x0 = model.InitialState();
  for (size_t i = 0; i < run.instances.size(); ++i) {
    const NetworkInstance& instance = network.instances()[i];
    const InstanceCycle& own = run.instances[i];
    if (!own.cycle->ok()) continue;
    Vector xi(instance.num_states);
    // A phase a rounding short of 1 is phase 0: the state after the cycle's last events, not the
    // one arriving at them (an instance read just before its reset, on its guard, would be held
    // past the guard and never fire).
    double phase = phases[i] - std::floor(phases[i]);
    if (1.0 - phase < kPhaseRounding) phase = 0.0;
    const double t = phase * own.cycle->period;
    own.cycle->trajectory.StateAt(own.cycle->trajectory.SegmentAt(t), t, xi.data());
    x0.segment(instance.first_state, instance.num_states) = xi;
  }
  return x0;
}

// The network's cycle at `model`, started with the pairs at `lags`: the lags measured on it (nan
// where not found), and its status.
std::vector<double> MeasuredLags(const NetworkCoupling& run, const HybridModel& model,
                                 const CycleOptions& cycles, const std::vector<double>& lags,
                                 std::string& status, double* period = nullptr) {
  const NetworkView& network = *model.network();
  const LimitCycle cycle =
      FindNetworkCycleFrom(model, StateAtPhases(run, model, PhasesFromLags(run, lags)),
                           LongestOwnPeriod(run), cycles);
  // A cycle search the interrupt stopped measured nothing: the stage ends here.
  const auto& stop = cycles.simulation.stop_requested;
  if (!cycle.ok() && stop && stop()) throw Interrupted();
  status = cycle.ok() ? "ok" : std::string(ToString(cycle.status)) + ": " + cycle.message;
  if (period != nullptr) *period = cycle.period;
  std::vector<double> measured;
  for (size_t p = 0; p < run.pairs.size(); ++p) {
    double lag = kNaN;
    if (cycle.ok()) {
      const double t1 = PhaseEventTime(model, cycle, network.instances()[run.pairs[p].first]);
      const double t2 = PhaseEventTime(model, cycle, network.instances()[run.pairs[p].second]);
      lag = (t1 - t2) / cycle.period;
      lag -= std::floor(lag);
      // Beside the started lag on the circle: 0.9999999 read as -1e-7 next to a lag of 0.
      if (!std::isnan(lags[p])) {
        const double d = lag - lags[p] + 0.5;
        lag = lags[p] + (d - std::floor(d)) - 0.5;
      }
    }
    measured.push_back(lag);
  }
  return measured;
}

// Relative steps of the parameter for d psi* / dp: the drift's central difference, and the
// network's (whose lags are measured to about 1e-7 of a cycle, so the step must move them more).
constexpr double kDriftStep = 1e-4;
constexpr double kMeasuredStep = 1e-2;

double StepFor(double value, double relative) { return relative * std::max(std::abs(value), 1e-3); }

// The network's own lags at p +- kMeasuredStep p (parameter `name`, at `value`), started at
// `start`, and the status code of the first that failed ("ok" if none): what
// LagSensitivity::measured_dlag_dp differences.
std::vector<std::vector<double>> MeasuredAtSteps(const NetworkCoupling& run,
                                                 const HybridModel& model,
                                                 const CycleOptions& cycles,
                                                 const std::string& name, double value,
                                                 const std::vector<double>& start,
                                                 std::string& code) {
  std::vector<std::vector<double>> measured;
  code = "ok";
  for (double sign : {+1.0, -1.0}) {
    auto m = model.Clone();
    m->SetParameter(name, value + sign * StepFor(value, kMeasuredStep));
    std::string status;
    measured.push_back(MeasuredLags(run, *m, cycles, start, status));
    if (status != "ok" && code == "ok") code = status.substr(0, status.find(':'));
  }
  return measured;
}

void CheckLocks(NetworkCoupling& run, const HybridModel& model, const CycleOptions& cycles,
                const std::vector<double>& strengths,
                const std::vector<InteractionQuadrature>& terms) {
  const std::vector<std::vector<double>> configurations = Configurations(run);
  const double base = model.parameter(kCouplingScale);
  for (size_t c = 0; c < configurations.size(); ++c) {
    for (double strength : strengths) {
      LockCheck check;
      check.configuration = static_cast<int>(c);
      check.coupling_scale = base * strength;
      // The prediction at this strength (H scales with it, a detuning does not), started from.
      std::vector<double> start = configurations[c];
      check.predicted = run.pairs_are_network
                            ? PredictedPairLags(run, terms, strength, start)
                            : PredictedNetworkLags(run, terms, strength, start);
      bool predicted = true;
      for (size_t p = 0; p < run.pairs.size(); ++p) {
        if (!std::isnan(check.predicted[p])) start[p] = check.predicted[p];
        predicted = predicted && !(std::isnan(check.predicted[p]) && !std::isnan(configurations[c][p]));
      }
      // The lock is gone at this strength: a network started anywhere would measure some other
      // state (drifting, or a lock no prediction names).
      if (!predicted) {
        check.status = kNoLockPredicted;
        check.message = "no lock predicted at this strength";
        check.period = 0.0;  // no cycle sought
        check.measured.assign(run.pairs.size(), kNaN);
        check.error = kNaN;
        run.checks.push_back(std::move(check));
        continue;
      }
      auto composite = model.Clone();
      composite->SetParameter(kCouplingScale, base * strength);
      std::string status;
      check.measured = MeasuredLags(run, *composite, cycles, start, status, &check.period);
      check.status = status.substr(0, status.find(':'));
      check.message = status.find(": ") == std::string::npos ? "" : status.substr(status.find(": ") + 2);
      int compared = 0;
      for (size_t p = 0; p < run.pairs.size(); ++p) {
        const double predicted = check.predicted[p], measured = check.measured[p];
        if (!std::isnan(predicted) && !std::isnan(measured)) {
          check.error = std::max(check.error, LagDistance(predicted, measured));
          ++compared;
        } else if (!std::isnan(predicted)) {
          check.error = kNaN;
        }
      }
      if (compared == 0) check.error = kNaN;  // nothing measured against a prediction
      run.checks.push_back(std::move(check));
    }
  }
}


// Where the pairs are not the network: at each of the whole network's stable locks, from its
// phase model, each pair's lag moving as the difference of its instances' phases.
void FindNetworkLagSensitivities(NetworkCoupling& run, const HybridModel& model,
                                 const NetworkCouplingOptions& options,
                                 const std::vector<InteractionQuadrature>& terms, int parameter,
                                 bool ok, const std::vector<std::unique_ptr<Prepared>>& prepared) {
  const std::string& name = model.spec().parameters[parameter].name;
  const double value = model.parameters()[parameter];
  const std::vector<StableConfiguration> configurations = StableConfigurations(run.network_locks);
  const PhaseModel at = PhaseModelOf(run, terms);
  std::vector<PhaseModel> shifted;
  if (ok) {
    for (const auto& p : prepared) shifted.push_back(PhaseModelOf(p->coupling, p->terms, 1.0, &run));
  }
  for (size_t c = 0; c < configurations.size(); ++c) {
    const std::vector<double> lags = PairLagsOf(run, configurations[c].phases);
    // How each instance's phase moves: from the lock of its group.
    std::vector<double> d_phase(run.instances.size(), kNaN);
    std::string status = ok ? "ok" : "instance_failed";
    for (const NetworkLock* lock : configurations[c].locks) {
      if (!ok) break;
      const std::vector<double> d =
          LockPhaseSensitivity(at, shifted[0], shifted[1], StepFor(value, kDriftStep), *lock);
      if (d.empty()) status = "singular_lock";
      for (size_t i = 0; i < d.size(); ++i) {
        if (!std::isnan(d[i])) d_phase[i] = d[i];
      }
    }
    // With the check, the network's own lags at p +- 1%, started at this lock.
    std::vector<std::vector<double>> measured;
    std::string measured_status = "ok";
    if (options.check && ok) {
      measured = MeasuredAtSteps(run, model, options.cycle, name, value, lags, measured_status);
    }
    for (size_t p = 0; p < run.pairs.size(); ++p) {
      LagSensitivity s;
      s.parameter = parameter;
      s.pair = static_cast<int>(p);
      s.configuration = static_cast<int>(c);
      s.lag = lags[p];
      s.dlag_dp = status == "ok" ? d_phase[run.pairs[p].second] - d_phase[run.pairs[p].first] : kNaN;
      s.status = status;
      if (!measured.empty()) {
        s.measured_dlag_dp =
            (measured[0][p] - measured[1][p]) / (2 * StepFor(value, kMeasuredStep));
        if (measured_status != "ok" && s.status == "ok") s.status = measured_status;
      }
      run.lag_sensitivities.push_back(s);
    }
  }
}

void FindLagSensitivities(NetworkCoupling& run, const HybridModel& model,
                          const NetworkCouplingOptions& options,
                          const std::vector<InteractionQuadrature>& terms) {
  for (int parameter : options.lag_parameters) {
    const std::string& name = model.spec().parameters[parameter].name;
    const double value = model.parameters()[parameter];
    // The drift at p +- h, everything it depends on found again.
    std::vector<std::unique_ptr<HybridModel>> shifted;
    std::vector<std::unique_ptr<Prepared>> prepared;
    bool ok = true;
    for (double sign : {+1.0, -1.0}) {
      shifted.push_back(model.Clone());
      shifted.back()->SetParameter(name, value + sign * StepFor(value, kDriftStep));
      prepared.push_back(std::make_unique<Prepared>());
      ok = Prepare(*shifted.back(), options, *prepared.back()) && ok;
    }
    // Each pair's own lock is not the network's: the whole network's phase model decides.
    if (!run.pairs_are_network) {
      FindNetworkLagSensitivities(run, model, options, terms, parameter, ok, prepared);
      continue;
    }
    // With the check, the network's own lags at p +- 1%, started at the locks.
    std::vector<std::vector<double>> measured;
    std::string measured_status = "ok";
    if (options.check && ok) {
      std::vector<double> start;
      for (const PairLocking& pair : run.pairs) {
        double lag = kNaN;
        for (const LockedLag& l : pair.locks) {
          if (l.stable() && std::isnan(lag)) lag = l.lag;
        }
        start.push_back(lag);
      }
      measured = MeasuredAtSteps(run, model, options.cycle, name, value, start, measured_status);
    }
    for (size_t p = 0; p < run.pairs.size(); ++p) {
      const PairLocking& pair = run.pairs[p];
      bool first_stable = true;
      for (const LockedLag& lock : pair.locks) {
        if (!lock.stable()) continue;
        LagSensitivity s;
        s.parameter = parameter;
        s.pair = static_cast<int>(p);
        s.lag = lock.lag;
        if (!ok) {
          s.status = "instance_failed";
          s.dlag_dp = kNaN;
        } else {
          const double h = StepFor(value, kDriftStep);
          const double d_drift = (ExactDrift(run, *prepared[0], pair, lock.lag) -
                                  ExactDrift(run, *prepared[1], pair, lock.lag)) / (2 * h);
          s.dlag_dp = -d_drift / lock.slope;
        }
        // The network's lags were started at the first stable lag of each pair.
        if (!measured.empty() && first_stable) {
          s.measured_dlag_dp = (measured[0][p] - measured[1][p]) / (2 * StepFor(value, kMeasuredStep));
          if (measured_status != "ok") s.status = measured_status;
        }
        first_stable = false;
        run.lag_sensitivities.push_back(s);
      }
    }
  }
}

// The term's quadrature_error and state_error, and whether its H is zero to that accuracy.
void CheckQuadrature(const InteractionQuadrature& quadrature, const std::vector<double>& lags,
                     const Accuracy& accuracy, const std::vector<InstanceCycle>& instances,
                     int threads, CouplingTermResult& term) {
  const int n = static_cast<int>(lags.size());
  std::vector<double> change(kQuadratureCheckLags);
  ParallelFor(kQuadratureCheckLags, threads, [&](int, int q) {
    const int i = q * n / kQuadratureCheckLags;
    change[q] = std::abs(term.h[i] - quadrature.AtHalvedSteps(lags[i]));
  });
  term.quadrature_error = *std::max_element(change.begin(), change.end());
  auto atol = [&](int instance) {
    const InstanceCycle& c = instances[instance];
    const std::vector<double> v =
        StateAbsoluteTolerances(c.model->spec(), AccuracyForInstance(accuracy, c.name));
    return Vector(Eigen::Map<const Vector>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  term.state_error = quadrature.StateErrorFloor(accuracy.rtol, atol(term.driven), atol(term.driver));
  double largest = 0.0;
  for (double h : term.h) largest = std::max(largest, std::abs(h));  // NaN: not zero
  const bool finite = std::all_of(term.h.begin(), term.h.end(), [](double h) { return std::isfinite(h); });
  // Both H and its quadrature's change within the states' error: a singular term's quadrature
  // changes by more.
  if (finite && largest <= kZeroMargin * term.state_error &&
      term.quadrature_error <= term.state_error && term.state_error <= kStateErrorCeiling) {
    term.zero_to_accuracy = true;
    std::fill(term.h.begin(), term.h.end(), 0.0);
  }
}

}  // namespace

bool LockCheck::skipped() const { return status == kNoLockPredicted; }

bool CouplingTermResult::Resolved() const {
  double largest = 0.0;
  for (double v : h) largest = std::max(largest, std::abs(v));
  // Within the states' own error the quadrature is as good as the cycles allow.
  if (zero_to_accuracy) return true;
  if (!(state_error <= std::max(kQuadratureTolerance * largest, kStateErrorCeiling))) return false;
  return !(quadrature_error > std::max(kQuadratureTolerance * largest, state_error));
}

namespace {

// Everything after the instances' own cycles and iPRCs, stage by stage (stop_here between them).
void AnalyzePrepared(const HybridModel& composite, const NetworkCouplingOptions& options,
                     const std::function<void(int, int)>& progress,
                     const std::function<void()>& stop_here, Prepared& prepared) {
  const NetworkView* view = composite.network();
  NetworkCoupling& out = prepared.coupling;
  const std::vector<InteractionQuadrature>& terms = prepared.terms;
  const int count = static_cast<int>(view->couplings().size());
  const int phase_model =
      out.pairs_are_network ? 0 : kNetworkLockStarts * (options.stable_locks_only ? 1 : 2);
  const int total = count + phase_model + (options.check ? 1 : 0);
  std::vector<std::vector<double>> tables(count);  // before the checks zero any
  for (int k = 0; k < count; ++k) {
    const int twin = prepared.same_as[k];
    tables[k] = twin == k ? InteractionFunction(terms[k], out.lags, options.threads) : tables[twin];
    out.terms[k].h = tables[k];
    if (!options.coarse_quadrature) {
      CheckQuadrature(terms[k], out.lags, options.cycle.simulation.accuracy, out.instances,
                      options.threads, out.terms[k]);
    }
    if (progress) progress(k + 1, total);
    stop_here();
  }
  FindPairs(out, terms, prepared.same_as, options.lock_tolerance, options.stable_locks_only,
            options.threads);
  stop_here();
  if (!out.pairs_are_network) {
    // Newton on H with central differences: below 1e-9 the quadrature's own error decides.
    NetworkLockSearch search;
    out.network_locks = FindNetworkLocks(
        PhaseModelOf(out, terms), std::max(options.lock_tolerance, 1e-9),
        options.stable_locks_only, [&](int done, int) {
          if (progress) progress(count + done, total);
        }, &search);
    out.starts_tried = search.starts_tried;
    out.starts_settled = search.starts_settled;
    out.network_locks_done = true;
  }
  stop_here();
  if (options.check) CheckLocks(out, composite, options.cycle, options.check_strengths, terms);
  stop_here();
  FindLagSensitivities(out, composite, options, terms);
  stop_here();  // it may have stopped one of its cycle searches
  if (progress && total > count) progress(total, total);
}

}  // namespace

NetworkCoupling AnalyzeNetworkCoupling(const HybridModel& composite,
                                       const NetworkCouplingOptions& options,
                                       const std::function<void(int, int)>& progress) {
  const NetworkView* view = composite.network();
  if (view == nullptr || view->couplings().empty()) {
    throw std::logic_error("AnalyzeNetworkCoupling: the model shows no network with coupling terms");
  }
  Prepared prepared;
  NetworkCoupling& out = prepared.coupling;
  for (int i = 0; i < options.lags; ++i) out.lags.push_back(static_cast<double>(i) / options.lags);
  const auto& stop = options.cycle.simulation.stop_requested;
  const auto stop_here = [&] {
    if (stop && stop()) throw Interrupted();
  };
  try {
    const bool prepared_all = Prepare(composite, options, prepared);
    stop_here();  // an instance's cycle search it stopped is no failure of that instance
    if (prepared_all) AnalyzePrepared(composite, options, progress, stop_here, prepared);
  } catch (const Interrupted&) {
    out.interrupted = true;
    out.failed_instance.clear();
    // An instance whose cycle the interrupt stopped failed nothing; lag sensitivities, the last
    // stage, are kept whole or not (a check it stopped was never kept: MeasuredLags).
    if (!out.instances.empty() && !out.instances.back().cycle->ok()) out.instances.pop_back();
    out.lag_sensitivities.clear();
  }
  return std::move(out);
}

std::vector<std::vector<int>> CoupledGroups(const NetworkView& network) {
  std::vector<std::pair<int, int>> links;
  for (const CouplingTermInfo& c : network.couplings()) links.emplace_back(c.driven, c.driver);
  return ConnectedGroups(static_cast<int>(network.instances().size()), links);
}

LimitCycle FindNetworkCycleFrom(const HybridModel& model, const Vector& x0, double period,
                                 const CycleOptions& options) {
  // Weak coupling makes the lags' multipliers close to 1 and Newton's first steps from a
  // prediction short of quadratic: go on from where it stopped.
  constexpr int kNewtonRestarts = 3;
  if (!(period > 0)) throw std::logic_error("FindNetworkCycleFrom needs the instances' period");
  CycleOptions near = options;
  near.near_cycle_period = period;  // every instance starts on its own cycle
  LimitCycle cycle = FindLimitCycle(model, x0, near);
  for (int retry = 0; retry < kNewtonRestarts && cycle.status == CycleStatus::kNotConverged &&
                      cycle.x0.size() == x0.size();
       ++retry) {
    LimitCycle next = FindLimitCycle(model, cycle.x0, near);
    next.AddWorkOf(cycle);
    cycle = std::move(next);
  }
  return cycle;
}

PredictedStart PredictNetworkStart(const HybridModel& composite, const CycleOptions& options) {
  PredictedStart out;
  const NetworkView* view = composite.network();
  if (view == nullptr || view->couplings().empty()) return out;
  NetworkCouplingOptions coupling;
  coupling.cycle = options;
  coupling.iprc.accuracy = options.simulation.accuracy;  // the cycle's: its propagators serve
  coupling.iprc.phases = kStartIprcPhases;
  coupling.lags = kStartLags;
  coupling.lock_tolerance = kStartLockTolerance;
  coupling.stable_locks_only = true;
  coupling.coarse_quadrature = true;
  const NetworkCoupling run = AnalyzeNetworkCoupling(composite, coupling);
  if (!run.failed_instance.empty()) {
    out.reason = "instance '" + run.failed_instance + "' has no cycle of its own";
    return out;
  }
  // Without a stable lock of the whole network (a relative phase that no pathway sets, between
  // two undriven instances), the pairs' own locks still make a start.
  const bool stable_lock = std::any_of(run.network_locks.begin(), run.network_locks.end(),
                                       [](const NetworkLock& l) { return l.stable(); });
  const std::vector<std::vector<double>> configurations =
      Configurations(run, /*pairs_only=*/!stable_lock);
  const std::vector<double> lags =
      configurations.empty() ? std::vector<double>{} : configurations.front();
  for (size_t p = 0; p < run.pairs.size(); ++p) {
    const std::string pair = view->instances()[run.pairs[p].first].name + "-" +
                             view->instances()[run.pairs[p].second].name;
    if (lags.empty() || std::isnan(lags[p])) {
      out.reason = "the pair " + pair + " has no stable locked lag";
      return out;
    }
    out.lags.push_back({pair, lags[p]});
  }
  out.x0 = StateAtPhases(run, composite, PhasesFromLags(run, lags));
  out.period = LongestOwnPeriod(run);
  return out;
}

}  // namespace nsprc
