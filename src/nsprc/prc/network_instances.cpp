#include "nsprc/prc/internal/network_stages.h"

#include <exception>
#include <map>
#include <memory>
#include <set>
#include <tuple>
#include <utility>

#include "nsprc/model/network.h"
#include "nsprc/prc/parallel_for.h"

namespace nsprc {
namespace network_internal {
namespace {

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

}  // namespace

Accuracy AccuracyForInstance(Accuracy accuracy, const std::string& name) {
  const std::string prefix = name + ".";
  std::vector<std::pair<std::string, double>> own;
  for (const auto& [state, value] : accuracy.atol.by_name) {
    if (state.starts_with(prefix)) own.emplace_back(state.substr(prefix.size()), value);
  }
  accuracy.atol.by_name = std::move(own);
  return accuracy;
}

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

}  // namespace network_internal

using namespace network_internal;

std::shared_ptr<const LimitCycle> NotSoughtCycle() {
  static const std::shared_ptr<const LimitCycle> not_sought = [] {
    LimitCycle cycle;
    cycle.status = CycleStatus::kNotConverged;
    cycle.message = "not sought: no coupling term reads or drives this instance";
    return std::make_shared<const LimitCycle>(std::move(cycle));
  }();
  return not_sought;
}

}  // namespace nsprc
