#include "nsprc/prc/network_coupling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "nsprc/model/network.h"
#include "nsprc/prc/interaction_function.h"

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
    thread_local Point p;
    p.x.setZero(composite.num_states());
    for (int i = 0; i < driven.num_states; ++i) p.x[driven.first_state + i] = xd[i];
    for (int i = 0; i < driver.num_states; ++i) p.x[driver.first_state + i] = xD[i];
    p.d.side.assign(composite.num_surfaces(), 1);
    p.d.sliding.assign(composite.num_walls(), 0);
    p.d.choice = composite.choices();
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

// The instances' own cycles (and iPRCs of the driven ones); false with the run's status set if
// one fails.
bool FindInstanceCycles(NetworkCoupling& run, const HybridModel& composite,
                        const NetworkView& network, const CycleOptions& cycles,
                        const IprcOptions& iprc) {
  for (size_t i = 0; i < network.instances().size(); ++i) {
    InstanceCycle instance;
    instance.name = network.instances()[i].name;
    instance.model = network.Alone(static_cast<int>(i), composite);
    bool used = false;
    for (const CouplingTermInfo& c : network.couplings()) {
      used = used || c.driven == static_cast<int>(i) || c.driver == static_cast<int>(i);
      instance.driven = instance.driven || c.driven == static_cast<int>(i);
    }
    run.instances.push_back(std::move(instance));
    InstanceCycle& added = run.instances.back();
    if (!used) continue;
    added.cycle = FindLimitCycle(*added.model, added.model->InitialState(), cycles);
    if (!added.cycle.ok()) {
      run.failed_instance = added.name;
      return false;
    }
    if (added.driven) {
      added.iprc = ComputeIprc(*added.model, added.cycle, iprc);
      if (!added.iprc.ok()) {
        run.failed_instance = added.name;
        return false;
      }
    }
  }
  return true;
}

// d psi / dt times T_first for the pair's terms at lag psi, from H at the lag each term sees.
double Drift(const NetworkCoupling& run, const PairLocking& pair,
             const std::function<double(int term, double lag)>& h, double psi) {
  const double t_first = run.instances[pair.first].cycle.period;
  const double t_second = run.instances[pair.second].cycle.period;
  double first = 1.0, second = 1.0;  // 1 + the H each instance receives
  for (size_t k = 0; k < run.terms.size(); ++k) {
    const CouplingTermResult& term = run.terms[k];
    if (term.driven == pair.first && term.driver == pair.second) first += h(static_cast<int>(k), psi);
    if (term.driven == pair.second && term.driver == pair.first) second += h(static_cast<int>(k), -psi);
  }
  return t_first * (second / t_second - first / t_first);
}

void FindPairs(NetworkCoupling& run, const std::vector<CoupledPair>& coupled,
               const std::vector<CouplingFunction>& functions) {
  std::set<std::pair<int, int>> seen;
  for (const CouplingTermResult& term : run.terms) {
    const auto key = std::minmax(term.driven, term.driver);
    if (!seen.insert(key).second) continue;
    PairLocking pair;
    pair.first = key.first;
    pair.second = key.second;
    const int n = static_cast<int>(run.lags.size());
    // On the grid, H from the table: psi and -psi are both grid points.
    auto tabulated = [&](int k, double lag) {
      const int i = static_cast<int>(std::lround(lag * n)) % n;
      return run.terms[k].h[(i + n) % n];
    };
    for (double psi : run.lags) pair.drift.push_back(Drift(run, pair, tabulated, psi));
    auto exact = [&](int k, double lag) { return InteractionAt(coupled[k], functions[k], lag); };
    pair.locks = FindLockedLags(pair.drift,
                                [&](double psi) { return Drift(run, pair, exact, psi); });
    run.pairs.push_back(std::move(pair));
  }
  std::map<int, std::set<int>> drivers;
  for (const CouplingTermResult& term : run.terms) drivers[term.driven].insert(term.driver);
  for (const auto& [driven, of] : drivers) run.pairs_are_network = run.pairs_are_network && of.size() <= 1;
}

// The predicted configurations: instance phases from the first instance along the pairs, one
// configuration per stable lag of a single pair, or the first stable lag of each pair.
std::vector<std::vector<double>> Configurations(const NetworkCoupling& run) {
  const size_t n = run.instances.size();
  std::vector<std::vector<double>> out;
  if (run.pairs.size() == 1) {
    for (const LockedLag& lock : run.pairs[0].locks) {
      if (!lock.stable()) continue;
      std::vector<double> phases(n, 0.0);
      phases[run.pairs[0].second] = lock.lag;
      out.push_back(phases);
    }
    return out;
  }
  std::vector<double> phases(n, kNaN);
  phases[run.pairs.empty() ? 0 : run.pairs[0].first] = 0.0;
  for (bool grew = true; grew;) {
    grew = false;
    for (const PairLocking& pair : run.pairs) {
      const LockedLag* stable = nullptr;
      for (const LockedLag& lock : pair.locks) {
        if (lock.stable() && stable == nullptr) stable = &lock;
      }
      if (stable == nullptr) continue;
      const bool a = !std::isnan(phases[pair.first]), b = !std::isnan(phases[pair.second]);
      if (a && !b) phases[pair.second] = phases[pair.first] + stable->lag;
      if (b && !a) phases[pair.first] = phases[pair.second] - stable->lag;
      grew = grew || a != b;
    }
  }
  for (double& p : phases) {
    if (std::isnan(p)) p = 0.0;
  }
  out.push_back(phases);
  return out;
}

// The first time instance i's own phase reference occurs on the network's cycle.
double PhaseEventTime(const LimitCycle& cycle, const NetworkInstance& instance) {
  for (const Event& e : cycle.trajectory.events) {
    if (IsPhaseReference(instance.phase, e)) return e.t;
  }
  return kNaN;
}

void CheckLocks(NetworkCoupling& run, const HybridModel& model, const CycleOptions& cycles) {
  const NetworkView& network = *model.network();
  const std::vector<std::vector<double>> configurations = Configurations(run);
  const double base = model.parameter(kCouplingScale);
  for (size_t c = 0; c < configurations.size(); ++c) {
    Vector x0(model.num_states());
    for (size_t i = 0; i < run.instances.size(); ++i) {
      const NetworkInstance& instance = network.instances()[i];
      const InstanceCycle& own = run.instances[i];
      Vector xi = own.model->InitialState();
      if (own.cycle.ok()) {
        double phase = configurations[c][i] - std::floor(configurations[c][i]);
        const double t = phase * own.cycle.period;
        own.cycle.trajectory.StateAt(own.cycle.trajectory.SegmentAt(t), t, xi.data());
      }
      x0.segment(instance.first_state, instance.num_states) = xi;
    }
    for (double strength : kCheckStrengths) {
      auto composite = model.Clone();
      composite->SetParameter(kCouplingScale, base * strength);
      const LimitCycle cycle = FindLimitCycle(*composite, x0, cycles);
      LockCheck check;
      check.configuration = static_cast<int>(c);
      check.coupling_scale = base * strength;
      check.status = cycle.ok() ? "ok" : ToString(cycle.status);
      check.period = cycle.period;
      for (const PairLocking& pair : run.pairs) {
        double predicted = kNaN;
        for (const LockedLag& lock : pair.locks) {
          if (!lock.stable()) continue;
          const double configured = configurations[c][pair.second] - configurations[c][pair.first];
          if (std::isnan(predicted) || LagDistance(lock.lag, configured) < LagDistance(predicted, configured)) {
            predicted = lock.lag;
          }
        }
        double measured = kNaN;
        if (cycle.ok()) {
          const double t1 = PhaseEventTime(cycle, network.instances()[pair.first]);
          const double t2 = PhaseEventTime(cycle, network.instances()[pair.second]);
          measured = (t1 - t2) / cycle.period;
          measured -= std::floor(measured);
        }
        check.predicted.push_back(predicted);
        check.measured.push_back(measured);
        if (!std::isnan(predicted) && !std::isnan(measured)) {
          check.error = std::max(check.error, LagDistance(predicted, measured));
        } else if (!std::isnan(predicted)) {
          check.error = kNaN;
        }
      }
      run.checks.push_back(std::move(check));
    }
  }
}

}  // namespace


NetworkCoupling AnalyzeNetworkCoupling(const HybridModel& composite,
                                       const NetworkCouplingOptions& options,
                                       const std::function<void(int, int)>& progress) {
  const NetworkView* view = composite.network();
  if (view == nullptr || view->couplings().empty()) {
    throw std::logic_error("AnalyzeNetworkCoupling: the model shows no network with coupling terms");
  }
  const NetworkView& network = *view;
  IprcOptions iprc = options.iprc;
  iprc.record_dense = true;
  NetworkCoupling out;
  for (int i = 0; i < options.lags; ++i) out.lags.push_back(static_cast<double>(i) / options.lags);
  if (!FindInstanceCycles(out, composite, network, options.cycle, iprc)) return out;
  std::vector<CoupledPair> coupled;
  std::vector<CouplingFunction> functions;
  const int count = static_cast<int>(network.couplings().size());
  for (int k = 0; k < count; ++k) {
    const CouplingTermInfo& info = network.couplings()[k];
    coupled.push_back({&out.instances[info.driven].cycle, &out.instances[info.driven].iprc,
                       &out.instances[info.driver].cycle});
    functions.push_back(CouplingFunctionOf(composite, network, k));
  }
  const int total = count + (options.check ? 1 : 0);
  for (int k = 0; k < count; ++k) {
    const CouplingTermInfo& info = network.couplings()[k];
    out.terms.push_back({info.name, info.driven, info.driver,
                         InteractionFunction(coupled[k], functions[k], out.lags, options.threads)});
    if (progress) progress(k + 1, total);
  }
  FindPairs(out, coupled, functions);
  if (options.check) {
    CheckLocks(out, composite, options.cycle);
    if (progress) progress(total, total);
  }
  return out;
}

}  // namespace nsprc
