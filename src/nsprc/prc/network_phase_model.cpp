#include "nsprc/prc/network_phase_model.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "nsprc/model/hybrid_model.h"
#include "nsprc/prc/connected_groups.h"
#include "nsprc/prc/phase_locking.h"

namespace nsprc {
namespace {

// H from its table on the lags i / n, interpolated linearly (periodic): enough to find which lock
// a start relaxes to, which the exact H then refines.
double Tabulated(const std::vector<double>& h, double lag) {
  const int n = static_cast<int>(h.size());
  const double u = WrapLag(lag) * n;
  const int i = std::min(static_cast<int>(u), n - 1);
  const double f = u - i;
  return (1 - f) * h[i] + f * h[(i + 1) % n];
}

// The relative phases psi_j = theta(coupled[j + 1]) - theta(coupled[0]) and their drift, in
// cycles per period of coupled[0].
class RelativePhases {
 public:
  explicit RelativePhases(const PhaseModel& model) : model_(model) {
    std::vector<bool> in(model.periods.size(), false);
    for (const PhaseModel::Term& t : model.terms) in[t.driven] = in[t.driver] = true;
    for (size_t i = 0; i < in.size(); ++i) {
      if (in[i]) coupled_.push_back(static_cast<int>(i));
    }
  }
  int size() const { return static_cast<int>(coupled_.size()) - 1; }
  const std::vector<int>& coupled() const { return coupled_; }

  // Each instance's rate (cycles per unit time) at relative phases psi.
  std::vector<double> Rates(const Vector& psi, bool exact) const {
    std::vector<double> theta(model_.periods.size(), 0.0);
    for (int j = 0; j < size(); ++j) theta[coupled_[j + 1]] = psi[j];
    std::vector<double> rate(model_.periods.size(), 1.0);
    for (size_t k = 0; k < model_.terms.size(); ++k) {
      const PhaseModel::Term& t = model_.terms[k];
      const double lag = theta[t.driver] - theta[t.driven];
      rate[t.driven] += exact ? model_.exact(static_cast<int>(k), lag) : Tabulated(t.h, lag);
    }
    for (size_t i = 0; i < rate.size(); ++i) rate[i] /= model_.periods[i];
    return rate;
  }
  Vector Drift(const Vector& psi, bool exact) const {
    const std::vector<double> rate = Rates(psi, exact);
    const double reference = model_.periods[coupled_[0]];
    Vector d(size());
    for (int j = 0; j < size(); ++j) d[j] = reference * (rate[coupled_[j + 1]] - rate[coupled_[0]]);
    return d;
  }
  // d drift / d psi by central differences over `step`.
  Matrix Jacobian(const Vector& psi, bool exact, double step) const {
    Matrix j(size(), size());
    for (int c = 0; c < size(); ++c) {
      Vector plus = psi, minus = psi;
      plus[c] += step;
      minus[c] -= step;
      j.col(c) = (Drift(plus, exact) - Drift(minus, exact)) / (2 * step);
    }
    return j;
  }
  // A bound on the tabulated drift's eigenvalues in psi (cycles per cycle per period): its
  // Jacobian's largest absolute row sum. Each relative phase's drift moves only with the terms
  // driving its instance and those driving the reference, so a ring of 30 is as stiff as a pair.
  double Stiffness() const {
    std::vector<double> into(model_.periods.size(), 0.0);  // 2 max |H'| / T over the terms driving i
    for (const PhaseModel::Term& t : model_.terms) {
      const int n = static_cast<int>(t.h.size());
      double slope = 0.0;
      for (int i = 0; i < n; ++i) slope = std::max(slope, std::abs(t.h[(i + 1) % n] - t.h[i]) * n);
      into[t.driven] += 2 * slope / model_.periods[t.driven];
    }
    double largest = 0.0;
    for (int j = 0; j < size(); ++j) {
      largest = std::max(largest, model_.periods[coupled_[0]] * (into[coupled_[j + 1]] + into[coupled_[0]]));
    }
    return largest;
  }

 private:
  const PhaseModel& model_;
  std::vector<int> coupled_;
};

// Relaxes psi along the tabulated drift (classical Runge-Kutta, steps well inside its stability
// for the drift's stiffness) until the drift is below 1e-9 of the stiffness; false if it does not
// settle. No fixed budget: a slow relaxation (a ring of 30 detuned oscillators relaxes at 1e-3
// of its stiffness) goes on while each window of steps brings the drift lower. A relative phase
// that drifts or is neutral (two undriven instances) is given up after kPatience windows that
// bring it no lower than half the best before.
bool Relax(const RelativePhases& phases, Vector& psi) {
  const double stiffness = phases.Stiffness();
  if (!(stiffness > 0)) return false;
  const double ds = 0.5 / stiffness;
  constexpr int kWindow = 20000;  // 1e4 / stiffness in time: rates down to 1e-4 of it halve
  constexpr int kMaxWindows = 25;
  constexpr int kPatience = 2;    // passing close by a saddle, the drift rises for a while
  double best_before = std::numeric_limits<double>::infinity();
  int idle = 0;
  for (int w = 0; w < kMaxWindows; ++w) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < kWindow; ++i) {
      const Vector k1 = phases.Drift(psi, false);
      const double size = k1.cwiseAbs().maxCoeff();
      if (!std::isfinite(size)) return false;
      if (size < 1e-9 * stiffness) return true;
      best = std::min(best, size);
      const Vector k2 = phases.Drift(psi + 0.5 * ds * k1, false);
      const Vector k3 = phases.Drift(psi + 0.5 * ds * k2, false);
      const Vector k4 = phases.Drift(psi + ds * k3, false);
      psi += ds / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    if (best < 0.5 * best_before) {
      best_before = best;
      idle = 0;
    } else if (++idle >= kPatience) {
      return false;
    }
  }
  return false;
}

// Newton's method on the exact drift; false if it does not converge to `tolerance`.
bool Refine(const RelativePhases& phases, Vector& psi, double tolerance) {
  constexpr int kMaxIterations = 12;
  for (int i = 0; i < kMaxIterations; ++i) {
    const Eigen::FullPivLU<Matrix> lu(phases.Jacobian(psi, true, 1e-6));
    if (!lu.isInvertible()) return false;
    const Vector step = lu.solve(phases.Drift(psi, true));
    psi -= step;
    if (!step.allFinite()) return false;
    if (step.cwiseAbs().maxCoeff() < tolerance) return true;
  }
  return false;
}

// The model's terms in groups that no term connects, each group's terms in their order (one
// group for a connected network), the groups in the order of their first terms.
std::vector<std::vector<int>> TermGroups(const PhaseModel& model) {
  std::vector<std::pair<int, int>> links;
  for (const PhaseModel::Term& t : model.terms) links.emplace_back(t.driven, t.driver);
  const auto instances = ConnectedGroups(static_cast<int>(model.periods.size()), links);
  std::vector<int> group_of(model.periods.size());
  for (size_t g = 0; g < instances.size(); ++g) {
    for (int i : instances[g]) group_of[i] = static_cast<int>(g);
  }
  std::vector<int> order;  // instance groups, by their first term
  std::vector<std::vector<int>> groups;
  for (size_t k = 0; k < model.terms.size(); ++k) {
    const int g = group_of[model.terms[k].driven];
    const auto at = std::find(order.begin(), order.end(), g);
    if (at == order.end()) {
      order.push_back(g);
      groups.push_back({static_cast<int>(k)});
    } else {
      groups[at - order.begin()].push_back(static_cast<int>(k));
    }
  }
  return groups;
}

std::vector<NetworkLock> FindConnectedLocks(const PhaseModel& model, double tolerance,
                                            bool stable_only,
                                            const std::function<void(int, int)>& progress,
                                            int* tried, int* settled);

// The model with only `terms` (numbered anew: the exact H is the whole model's term of that
// number). `model` must outlive it.
PhaseModel WithTerms(const PhaseModel& model, const std::vector<int>& terms) {
  PhaseModel part = model;
  part.terms.clear();
  for (int k : terms) part.terms.push_back(model.terms[k]);
  part.exact = [&model, terms](int term, double lag) { return model.exact(terms[term], lag); };
  return part;
}

}  // namespace

std::vector<double> LockPhaseSensitivity(const PhaseModel& model, const PhaseModel& plus,
                                         const PhaseModel& minus, double step,
                                         const NetworkLock& lock) {
  // The lock's own group: the terms whose instances it has phases for (the whole model's
  // Jacobian is singular along the groups' neutral relative phase).
  std::vector<int> own;
  for (size_t k = 0; k < model.terms.size(); ++k) {
    if (!std::isnan(lock.phases[model.terms[k].driven])) own.push_back(static_cast<int>(k));
  }
  const PhaseModel group = WithTerms(model, own), group_plus = WithTerms(plus, own),
                   group_minus = WithTerms(minus, own);
  const RelativePhases phases(group), phases_plus(group_plus), phases_minus(group_minus);
  const int m = phases.size();
  std::vector<double> out(model.periods.size(), std::numeric_limits<double>::quiet_NaN());
  if (m < 1) return {};
  Vector psi(m);
  for (int j = 0; j < m; ++j) psi[j] = lock.phases[phases.coupled()[j + 1]];
  const Eigen::FullPivLU<Matrix> lu(phases.Jacobian(psi, true, 1e-6));
  if (!lu.isInvertible()) return {};
  const Vector d_drift = (phases_plus.Drift(psi, true) - phases_minus.Drift(psi, true)) / (2 * step);
  const Vector d_psi = -lu.solve(d_drift);
  out[phases.coupled()[0]] = 0.0;
  for (int j = 0; j < m; ++j) out[phases.coupled()[j + 1]] = d_psi[j];
  return out;
}

std::vector<NetworkLock> FindNetworkLocks(const PhaseModel& model, double tolerance,
                                          bool stable_only,
                                          const std::function<void(int, int)>& progress,
                                          NetworkLockSearch* search) {
  int* tried = search ? &search->starts_tried : nullptr;
  int* settled = search ? &search->starts_settled : nullptr;
  const std::vector<std::vector<int>> groups = TermGroups(model);
  if (groups.size() < 2) {
    return FindConnectedLocks(model, tolerance, stable_only, progress, tried, settled);
  }
  // Separate groups keep their relative phase wherever it starts (a neutral direction, which
  // leaves the whole network's Jacobian singular): each group's locks are found on its own.
  const int total = kNetworkLockStarts * (stable_only ? 1 : 2);
  const int count = static_cast<int>(groups.size());
  std::vector<NetworkLock> locks;
  for (int g = 0; g < count; ++g) {
    const PhaseModel group = WithTerms(model, groups[g]);
    const auto each = [&](int done, int of) {
      if (progress) progress((g * of + done) * total / (count * of), total);
    };
    for (NetworkLock& lock : FindConnectedLocks(group, tolerance, stable_only, each, tried, settled)) {
      locks.push_back(std::move(lock));
    }
  }
  return locks;
}

namespace {

std::vector<NetworkLock> FindConnectedLocks(const PhaseModel& model, double tolerance,
                                            bool stable_only,
                                            const std::function<void(int, int)>& progress,
                                            int* tried, int* settled) {
  const RelativePhases phases(model);
  std::vector<NetworkLock> locks;
  const int m = phases.size();
  if (m < 1) return locks;
  // The in-phase state, then quasi-random starts (mt19937_64's output is the same everywhere).
  constexpr int kStarts = kNetworkLockStarts;
  std::vector<Vector> starts(kStarts, Vector::Zero(m));
  std::mt19937_64 random(1);
  for (int s = 1; s < kStarts; ++s) {
    for (int j = 0; j < m; ++j) starts[s][j] = static_cast<double>(random() >> 11) * 0x1.0p-53;
  }
  const int count = stable_only ? kStarts : 2 * kStarts;
  if (tried != nullptr) *tried += kStarts;  // relaxed, and (unstable ones) Newton from the same
  int done = 0;
  auto step = [&] {
    if (progress) progress(++done, count);
  };
  // A refined zero of the drift, kept once (and only if stable, with `stable_only`).
  auto add = [&](Vector psi) {
    for (int j = 0; j < m; ++j) psi[j] = WrapLag(psi[j], tolerance);
    for (const NetworkLock& l : locks) {
      double distance = 0.0;
      for (int j = 0; j < m; ++j) {
        distance = std::max(distance, LagDistance(l.phases[phases.coupled()[j + 1]], psi[j]));
      }
      if (distance < 1e3 * tolerance) return;
    }
    NetworkLock lock;
    lock.phases.assign(model.periods.size(), std::numeric_limits<double>::quiet_NaN());
    lock.phases[phases.coupled()[0]] = 0.0;
    for (int j = 0; j < m; ++j) lock.phases[phases.coupled()[j + 1]] = psi[j];
    lock.period = 1.0 / phases.Rates(psi, true)[phases.coupled()[0]];
    const Eigen::EigenSolver<Matrix> eigen(phases.Jacobian(psi, true, 1e-6), false);
    lock.growth = eigen.eigenvalues().real().maxCoeff();
    if (lock.stable() || !stable_only) locks.push_back(std::move(lock));
  };
  // The stable locks: where the starts relax to. A start that relaxes where an earlier one did
  // is not refined again (each refinement evaluates every H at the exact lag some 4 m + 1 times
  // per step).
  std::vector<Vector> relaxed;
  auto near = [m](const Vector& a, const Vector& b) {
    for (int j = 0; j < m; ++j) {
      if (LagDistance(a[j], b[j]) > 1e-4) return false;
    }
    return true;
  };
  for (Vector psi : starts) {
    step();
    if (!Relax(phases, psi)) continue;
    if (settled != nullptr) ++*settled;
    const bool again = std::any_of(relaxed.begin(), relaxed.end(),
                                   [&](const Vector& r) { return near(r, psi); });
    if (again) continue;
    relaxed.push_back(psi);
    if (Refine(phases, psi, tolerance)) add(psi);
  }
  // The unstable ones (saddles and sources, which relaxing never reaches): Newton's method from
  // the same starts finds zeros of either kind.
  if (!stable_only) {
    for (Vector psi : starts) {
      step();
      if (Refine(phases, psi, tolerance)) add(psi);
    }
  }
  // By the phases as far as they are known: 0.7499999998 and 0.7500000002 are one phase.
  const double grain = 1e3 * tolerance;
  std::sort(locks.begin(), locks.end(),
            [grain](const NetworkLock& a, const NetworkLock& b) {
              for (size_t i = 0; i < a.phases.size(); ++i) {
                if (std::isnan(a.phases[i])) continue;
                const double x = std::round(a.phases[i] / grain), y = std::round(b.phases[i] / grain);
                if (x != y) return x < y;
              }
              return false;
            });
  return locks;
}

}  // namespace

}  // namespace nsprc
