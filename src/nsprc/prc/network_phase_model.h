#pragma once

// The whole network's phase model (docs/method.md, "Coupling"), for networks whose pairs are not
// the network (an instance driven by two others, a loop of three or more): every coupled
// instance's phase theta_i, in cycles, advances at
//
//   (1 + sum over the terms k driving i of H_k(theta_driver(k) - theta_i)) / T_i
//
// per unit time, and a locked state is one where every instance advances at the same rate.

#include <functional>
#include <vector>

namespace nsprc {

struct NetworkLock {
  std::vector<double> phases;  // per instance, in cycles in [0, 1), the first coupled one's 0
                               // (nan for an instance no term touches, or of another group)
  double period = 0.0;         // the locked network's (group's): 1 / the common rate
  // The largest real part of the eigenvalues of the relative phases' Jacobian, per period of the
  // first coupled instance: negative for a stable lock (the slowest relaxation's rate).
  double growth = 0.0;
  bool stable() const { return growth < 0.0; }
};

struct PhaseModel {
  std::vector<double> periods;                // per instance, its own cycle's
  struct Term {
    int driven = -1, driver = -1;
    std::vector<double> h;                    // H on the lags i / h.size()
  };
  std::vector<Term> terms;
  // H of term k at any lag, exactly (the quadrature): the locks are refined on it.
  std::function<double(int term, double lag)> exact;
};

// How many starts the search tried (each group's, summed: kNetworkLockStarts each, relaxed and,
// unless stable_only, Newton's method from the same ones) and how many relaxations settled on a
// lock. The locks found are those the starts reach: a count of locks is no more complete.
struct NetworkLockSearch {
  int starts_tried = 0;
  int starts_settled = 0;
};

// The locks of the phase model, found from a fixed set of starts (the in-phase state and
// quasi-random ones): the stable ones where the starts relax to, and (unless `stable_only`) the
// unstable ones Newton's method reaches from them; each refined by Newton's method on the exact H
// to `tolerance` in cycles, each once, sorted by their phases (group by group, below). Empty if
// fewer than two instances
// are coupled. A lock whose basin (of relaxation, or of Newton's method) holds none of the starts
// is missed. Instances in groups that no term connects keep their groups' relative phase
// wherever it starts: each group's locks are found on their own, listed group by group (in the
// order of their first terms), with the other groups' instances nan.
// `progress(done, total)` counts the starts: kNetworkLockStarts, twice unless `stable_only`
// (shared among the groups).
inline constexpr int kNetworkLockStarts = 16;
std::vector<NetworkLock> FindNetworkLocks(const PhaseModel& model, double tolerance = 1e-9,
                                          bool stable_only = false,
                                          const std::function<void(int, int)>& progress = {},
                                          NetworkLockSearch* search = nullptr);

// How a lock of `model` moves with a parameter: d phases / dp = -J^{-1} d drift / dp, J the
// relative phases' Jacobian on the exact H at the lock, d drift / dp the central difference
// (drift of `plus` - drift of `minus`) / (2 step) at the lock, `plus` and `minus` the model at
// p +- step. Per instance as in lock.phases (0 for the first coupled one, nan where the lock's
// phase is nan: another group's instances); empty if J is singular there.
std::vector<double> LockPhaseSensitivity(const PhaseModel& model, const PhaseModel& plus,
                                         const PhaseModel& minus, double step,
                                         const NetworkLock& lock);

}  // namespace nsprc
