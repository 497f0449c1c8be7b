#include "nsprc/prc/internal/network_stages.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "nsprc/prc/parallel_for.h"
#include "nsprc/prc/phase_locking.h"

namespace nsprc {
namespace network_internal {
namespace {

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

// The stable locks as lags per pair, in the order of StableConfigurations.
std::vector<std::vector<double>> StableLockLags(const NetworkCoupling& run,
                                                const std::vector<NetworkLock>& locks) {
  std::vector<std::vector<double>> out;
  for (const StableConfiguration& c : StableConfigurations(locks)) {
    out.push_back(PairLagsOf(run, c.phases));
  }
  return out;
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

}  // namespace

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

std::vector<double> PairLagsOf(const NetworkCoupling& run, const std::vector<double>& phases) {
  std::vector<double> lags;
  for (const PairLocking& pair : run.pairs) {
    lags.push_back(WrapLag(phases[pair.second] - phases[pair.first], 1e-9));
  }
  return lags;
}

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

std::vector<double> FirstStableLags(const NetworkCoupling& run) {
  std::vector<double> lags;
  for (const PairLocking& pair : run.pairs) {
    double first_stable = kNaN;
    for (const LockedLag& lock : pair.locks) {
      if (lock.stable() && std::isnan(first_stable)) first_stable = lock.lag;
    }
    lags.push_back(first_stable);
  }
  return lags;
}

std::vector<std::vector<double>> Configurations(const NetworkCoupling& run,
                                                bool pairs_only) {
  std::vector<std::vector<double>> out;
  if (!run.pairs_are_network && !pairs_only) return StableLockLags(run, run.network_locks);
  if (run.pairs.size() == 1) {
    for (const LockedLag& lock : run.pairs[0].locks) {
      if (lock.stable()) out.push_back({lock.lag});
    }
    return out;
  }
  out.push_back(FirstStableLags(run));
  return out;
}

PhaseModel PhaseModelOf(const NetworkCoupling& run,
                        const std::vector<InteractionQuadrature>& terms, double strength,
                        const NetworkCoupling* zeros) {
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

double ExactDrift(const NetworkCoupling& run, const Prepared& p, const PairLocking& pair,
                  double psi) {
  return Drift(p.coupling, pair,
               [&](int k, double lag) { return ExactH(run, p.terms, k, 1.0, lag); }, psi);
}

}  // namespace network_internal

}  // namespace nsprc
