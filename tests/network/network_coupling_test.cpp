// The coupling analysis against closed forms: two Stuart-Landau oscillators (w = 2, b = 1, so
// Omega = w - b = 1 and T = 2 pi) on the unit circle, where z_x(theta) = (-sin theta - cos theta)
// / Omega. For a term G = k x_driver - c k x_driven added to x' of the driven, with the driver
// ahead by phi = 2 pi psi,
//   H(psi) = (k / 2) (sin phi - cos phi + c).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "models/sns_chain/sns_chain.h"
#include "nsprc/model/network.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/prc/model_cycle.h"
#include "nsprc/prc/network_coupling.h"
#include "nsprc/prc/network_phase_model.h"
#include "nsprc/prc/phase_locking.h"

namespace nsprc {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

std::unique_ptr<HybridModel> Pair(const std::string& couplings) {
  const std::string text =
      "format = \"nsprc-network 1\"\nname = \"pair\"\n"
      "[instances.a]\nmodel = \"stuart-landau\"\n"
      "[instances.b]\nmodel = \"stuart-landau\"\ninit = { x = -0.5 }\n"
      "[parameters]\nk = 0.05\n" + couplings;
  return ModelFromNetwork(CompileNetworkText(text, "pair.toml"));
}

// The term k (x_driver - x_driven) added to the driven one's x.
std::string Diffusive(const std::string& driver, const std::string& driven) {
  return "[[coupling]]\nname = \"" + driver + "_to_" + driven + "\"\ntarget = \"" + driven +
         ".x\"\nterm = \"k*(" + driver + ".x - " + driven + ".x)\"\n";
}

// Three identical Stuart-Landau oscillators a, b, c (k = 0.05) and the given coupling terms.
std::unique_ptr<HybridModel> Trio(const std::string& couplings) {
  const std::string text =
      "format = \"nsprc-network 1\"\nname = \"trio\"\n"
      "[instances.a]\nmodel = \"stuart-landau\"\n"
      "[instances.b]\nmodel = \"stuart-landau\"\ninit = { x = -0.5 }\n"
      "[instances.c]\nmodel = \"stuart-landau\"\ninit = { y = 0.5 }\n"
      "[parameters]\nk = 0.05\n" + couplings;
  return ModelFromNetwork(CompileNetworkText(text, "trio.toml"));
}

double ClosedFormH(double k, double c, double psi) {
  const double phi = kTwoPi * psi;
  return 0.5 * k * (std::sin(phi) - std::cos(phi) + c);
}

// A pathway repeated along a chain of twins is one function of the same cycles: its H is
// computed once (NetworkView::TermKey). A term that differs only in a parameter's value is
// another function, and gets its own H (shared, it would carry the first one's k).
TEST(NetworkCoupling, RepeatedPathwaysShareTheirInteractionFunctionOnly) {
  for (const double k2 : {0.05, 0.1}) {
    const std::string text =
        "format = \"nsprc-network 1\"\nname = \"twins\"\n"
        "[instances.a]\nmodel = \"stuart-landau\"\n[instances.b]\nmodel = \"stuart-landau\"\n"
        "[instances.c]\nmodel = \"stuart-landau\"\n"
        "[parameters]\nk1 = 0.05\nk2 = " + std::to_string(k2) + "\n"
        "[[coupling]]\nname = \"a_to_b\"\ntarget = \"b.x\"\nterm = \"k1*(a.x - b.x)\"\n"
        "[[coupling]]\nname = \"b_to_c\"\ntarget = \"c.x\"\nterm = \"k2*(b.x - c.x)\"\n";
    const auto m = ModelFromNetwork(CompileNetworkText(text, "twins.toml"));
    const NetworkView& view = *m->network();
    EXPECT_EQ(view.TermKey(0, *m) == view.TermKey(1, *m), k2 == 0.05) << k2;
    EXPECT_FALSE(view.TermKey(0, *m).empty());
    NetworkCouplingOptions options;
    options.lags = 20;
    const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
    ASSERT_TRUE(c.failed_instance.empty());
    ASSERT_EQ(c.terms.size(), 2u);
    for (size_t i = 0; i < c.lags.size(); ++i) {
      EXPECT_NEAR(c.terms[0].h[i], ClosedFormH(0.05, 1.0, c.lags[i]), 1e-8) << i;
      EXPECT_NEAR(c.terms[1].h[i], ClosedFormH(k2, 1.0, c.lags[i]), 1e-8) << k2 << " " << i;
    }
    // The pairs' locks follow their own terms: the same lag, one-way drives of any strength.
    ASSERT_EQ(c.pairs.size(), 2u);
    ASSERT_FALSE(c.pairs[0].locks.empty());
    ASSERT_EQ(c.pairs[0].locks.size(), c.pairs[1].locks.size());
    EXPECT_NEAR(c.pairs[0].locks[0].lag, c.pairs[1].locks[0].lag, 1e-8);
    EXPECT_EQ(c.pairs[0].drift == c.pairs[1].drift, k2 == 0.05) << k2;
  }
}

// Along sns-chain every pathway after the first meets its constants already in the network's
// graph, numbered before its states: its key is the same all the same (TermKey reads each
// program depth first from its outputs). The joints share one cycle, and the driven ones one iPRC
// (the first joint drives only).
TEST(NetworkCoupling, AChainsJointsShareOneCycleOneIprcAndOneH) {
  const auto m = ModelFromNetwork(CompileNetworkText(SnsChainNetworkText(4), "sns-chain"));
  const NetworkView& view = *m->network();
  ASSERT_EQ(view.couplings().size(), 3u);
  EXPECT_FALSE(view.TermKey(0, *m).empty());
  EXPECT_EQ(view.TermKey(1, *m), view.TermKey(0, *m));
  EXPECT_EQ(view.TermKey(2, *m), view.TermKey(0, *m));
  NetworkCouplingOptions options;  // as the network's start asks
  options.iprc.phases = kStartIprcPhases;
  options.lags = kStartLags;
  options.coarse_quadrature = true;
  options.stable_locks_only = true;
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_TRUE(c.failed_instance.empty());
  ASSERT_EQ(c.instances.size(), 4u);
  for (size_t i = 1; i < 4; ++i) EXPECT_EQ(c.instances[i].cycle, c.instances[0].cycle) << i;
  EXPECT_FALSE(c.instances[0].driven);
  for (size_t i = 2; i < 4; ++i) EXPECT_EQ(c.instances[i].iprc, c.instances[1].iprc) << i;
}

TEST(NetworkCoupling, DiffusiveCouplingOfTwoIdenticalOscillators) {
  const auto m = Pair(
      Diffusive("a", "b") + Diffusive("b", "a"));
  NetworkCouplingOptions options;
  options.lags = 40;
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_TRUE(c.failed_instance.empty());
  ASSERT_EQ(c.terms.size(), 2u);
  for (const CouplingTermResult& term : c.terms) {
    for (size_t i = 0; i < c.lags.size(); ++i) {
      // The cycles and z to rtol 1e-10, H an average of their product.
      EXPECT_NEAR(term.h[i], ClosedFormH(0.05, 1.0, c.lags[i]), 1e-8) << term.name << " at " << c.lags[i];
    }
    // The quadrature converged far below the cycles' own error, which is far below H.
    EXPECT_TRUE(term.Resolved());
    EXPECT_FALSE(term.zero_to_accuracy);
    EXPECT_LT(term.quadrature_error, 1e-12);
    EXPECT_GT(term.state_error, 1e-14);
    EXPECT_LT(term.state_error, 1e-9);
  }
  // drift = H(-psi) - H(psi) = -k sin(2 pi psi): in phase stable, antiphase unstable.
  ASSERT_EQ(c.pairs.size(), 1u);
  const PairLocking& p = c.pairs[0];
  for (size_t i = 0; i < c.lags.size(); ++i) {
    EXPECT_NEAR(p.drift[i], -0.05 * std::sin(kTwoPi * c.lags[i]), 2e-8);
  }
  ASSERT_EQ(p.locks.size(), 2u);
  EXPECT_NEAR(p.locks[0].lag, 0.0, 1e-8);
  EXPECT_NEAR(p.locks[0].slope, -kTwoPi * 0.05, 1e-6);
  EXPECT_TRUE(p.locks[0].stable());
  EXPECT_NEAR(p.locks[1].lag, 0.5, 1e-8);
  EXPECT_FALSE(p.locks[1].stable());
  EXPECT_TRUE(c.pairs_are_network);
}

// r2 = x^2 + y^2 is 1 on both cycles: the term vanishes there, and its H (some 1e-12 of
// interpolation noise) is zero to the cycles' accuracy, with no locks in that noise.
TEST(NetworkCoupling, ATermThatVanishesOnTheCyclesIsZeroToTheirAccuracy) {
  const auto m = Pair(
      "[[coupling]]\nname = \"ab\"\ntarget = \"b.x\"\nterm = \"k*(a.r2 - b.r2)\"\n"
      "[[coupling]]\nname = \"ba\"\ntarget = \"a.x\"\nterm = \"k*(b.r2 - a.r2)*a.y\"\n");
  NetworkCouplingOptions options;
  options.lags = 32;
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_EQ(c.terms.size(), 2u);
  for (const CouplingTermResult& term : c.terms) {
    EXPECT_TRUE(term.zero_to_accuracy) << term.name;
    EXPECT_TRUE(term.Resolved());
    EXPECT_TRUE(std::all_of(term.h.begin(), term.h.end(), [](double h) { return h == 0.0; }));
  }
  ASSERT_EQ(c.pairs.size(), 1u);
  EXPECT_TRUE(c.pairs[0].locks.empty());
}

// k / a.x: the driver's x crosses zero twice a cycle, where the integral of 1 / x diverges. Each
// quadrature gives a finite number, but halving its steps moves it by as much as H itself.
TEST(NetworkCoupling, ATermSingularOnTheCyclesIsNotResolved) {
  const auto m = Pair("[[coupling]]\nname = \"ab\"\ntarget = \"b.x\"\nterm = \"k/a.x\"\n");
  NetworkCouplingOptions options;
  options.lags = 32;
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_EQ(c.terms.size(), 1u);
  const CouplingTermResult& term = c.terms[0];
  EXPECT_FALSE(term.Resolved());
  EXPECT_FALSE(term.zero_to_accuracy);
  const double largest = std::abs(*std::max_element(
      term.h.begin(), term.h.end(), [](double a, double b) { return std::abs(a) < std::abs(b); }));
  EXPECT_GT(term.quadrature_error, 1e-3 * largest);
}

// k a.x / (r2 - 1): on r = 1 the denominator is rounding, and the states' own errors move the
// term by some 1e6: H is unknown, not zero (it was called zero to within that error).
TEST(NetworkCoupling, ATermTheStatesErrorsMoveByMillionsIsNotResolved) {
  const auto m = Pair("[[coupling]]\nname = \"ab\"\ntarget = \"b.x\"\n"
                      "term = \"k*a.x/(a.x*a.x + a.y*a.y - 1)\"\n");
  NetworkCouplingOptions options;
  options.lags = 32;
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_EQ(c.terms.size(), 1u);
  EXPECT_FALSE(c.terms[0].zero_to_accuracy);
  EXPECT_FALSE(c.terms[0].Resolved());
  EXPECT_GT(c.terms[0].state_error, kStateErrorCeiling);
}

// One-way drive G = k x_a: drift = H(-psi) = (k/2)(-sin phi - cos phi), locked at psi = 7/8
// (stable) and 3/8. On the network the lag differs by O(k): the check's error shrinks with it.
TEST(NetworkCoupling, OneWayDriveLocksWhereThePredictionSaysToFirstOrder) {
  const auto m = Pair("[[coupling]]\nname = \"drive\"\ntarget = \"b.x\"\nterm = \"k*a.x\"\n");
  NetworkCouplingOptions options;
  options.lags = 32;
  options.check = true;
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  for (size_t i = 0; i < c.lags.size(); ++i) {
    EXPECT_NEAR(c.terms[0].h[i], ClosedFormH(0.05, 0.0, c.lags[i]), 1e-8);
  }
  const PairLocking& p = c.pairs[0];
  ASSERT_EQ(p.locks.size(), 2u);
  EXPECT_NEAR(p.locks[0].lag, 3.0 / 8, 1e-8);
  EXPECT_FALSE(p.locks[0].stable());
  EXPECT_NEAR(p.locks[1].lag, 7.0 / 8, 1e-8);
  EXPECT_TRUE(p.locks[1].stable());
  ASSERT_EQ(c.checks.size(), 3u);
  for (const LockCheck& check : c.checks) {
    ASSERT_EQ(check.status, "ok") << check.coupling_scale;
    EXPECT_NEAR(check.predicted[0], 7.0 / 8, 1e-8);
  }
  // First order: the error halves with the strength (ratio 2, here within 1.6 to 2.5).
  const double e1 = c.checks[0].error, e2 = c.checks[1].error, e4 = c.checks[2].error;
  EXPECT_LT(e1, 0.05);
  EXPECT_GT(e1 / e2, 1.6);
  EXPECT_LT(e1 / e2, 2.5);
  EXPECT_GT(e2 / e4, 1.6);
  EXPECT_LT(e2 / e4, 2.5);
}

// Stopped at any moment, the analysis keeps whole stages: every check kept measured its lags
// (none was cut short by the stop), every instance kept has its cycle, and the lag
// sensitivities, the last stage, are all there or none.
TEST(NetworkCoupling, AnInterruptKeepsOnlyWhatWasFinished) {
  const auto m = Pair("[[coupling]]\nname = \"drive\"\ntarget = \"b.x\"\nterm = \"k*a.x\"\n");
  NetworkCouplingOptions options;
  options.lags = 16;
  options.check = true;
  options.lag_parameters = {m->spec().ParameterIndex("b.w")};
  int polls = 1 << 30;
  options.cycle.simulation.stop_requested = [&polls] { return --polls < 0; };
  const NetworkCoupling whole = AnalyzeNetworkCoupling(*m, options);
  ASSERT_FALSE(whole.interrupted);
  ASSERT_EQ(whole.checks.size(), 3u);
  const int total = (1 << 30) - polls;  // every poll of the whole run, each a place to stop at
  bool saw_checks = false;
  for (int stop_after = 0; stop_after < total; ++stop_after) {
    polls = stop_after;
    const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
    ASSERT_TRUE(c.interrupted) << stop_after;
    for (const auto& instance : c.instances) EXPECT_TRUE(instance.cycle->ok()) << stop_after;
    for (const LockCheck& check : c.checks) {
      EXPECT_EQ(check.status, "ok") << stop_after << ": " << check.message;
      saw_checks = true;
    }
    EXPECT_TRUE(c.lag_sensitivities.empty()) << stop_after;
  }
  EXPECT_TRUE(saw_checks) << "no stop fell among the checks: move the stop points";
}

// The same drive with b detuned: drift = Omega_b - 1 - (k/2)(sin phi + cos phi), locked where
// sin phi + cos phi = 2 (Omega_b - 1) / k. At w_b = 2 (Omega_b = 1), the stable lock phi = 7 pi/4
// moves with w_b at d psi*/d w_b = 1 / (sqrt(2) pi k), and not with k (H and the drift scale
// together).
TEST(NetworkCoupling, LagSensitivityMatchesTheClosedForm) {
  const auto m = Pair("[[coupling]]\nname = \"drive\"\ntarget = \"b.x\"\nterm = \"k*a.x\"\n");
  NetworkCouplingOptions options;
  options.lags = 32;
  options.lag_parameters = {m->spec().ParameterIndex("b.w"), m->spec().ParameterIndex("k")};
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_EQ(c.lag_sensitivities.size(), 2u);
  const LagSensitivity& w = c.lag_sensitivities[0];
  EXPECT_NEAR(w.lag, 7.0 / 8, 1e-8);
  // A central difference over 1e-4 relative: O(h^2) of a smooth drift, 1e-6 here.
  EXPECT_NEAR(w.dlag_dp, 1 / (std::sqrt(2.0) * std::numbers::pi * 0.05), 1e-5);
  EXPECT_NEAR(c.lag_sensitivities[1].dlag_dp, 0.0, 1e-6);
}

// The drive with b detuned to w_b = 2.02: a lock needs Omega_b - 1 = 0.02 within k s / sqrt 2 at
// strength s, so there is one at s = 1 and none at 0.5 or 0.25. Those checks are skipped, not run:
// the network, started anywhere, drifts (it was not_converged, and failed the run).
TEST(NetworkCoupling, ACheckWhereNoLockIsPredictedIsSkipped) {
  const std::string text =
      "format = \"nsprc-network 1\"\nname = \"detuned\"\n"
      "[instances.a]\nmodel = \"stuart-landau\"\n"
      "[instances.b]\nmodel = \"stuart-landau\"\nparameters = { w = 2.02 }\n"
      "[parameters]\nk = 0.05\n"
      "[[coupling]]\nname = \"drive\"\ntarget = \"b.x\"\nterm = \"k*a.x\"\n";
  const auto m = ModelFromNetwork(CompileNetworkText(text, "detuned.toml"));
  NetworkCouplingOptions options;
  options.lags = 32;
  options.check = true;
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_EQ(c.checks.size(), 3u);
  EXPECT_EQ(c.checks[0].status, "ok") << c.checks[0].message;
  EXPECT_FALSE(c.checks[0].skipped());
  EXPECT_LT(c.checks[0].error, 0.05);
  for (int i = 1; i < 3; ++i) {
    const LockCheck& check = c.checks[i];
    EXPECT_EQ(check.status, kNoLockPredicted) << check.coupling_scale << ": " << check.message;
    EXPECT_TRUE(check.skipped());
    EXPECT_EQ(check.message, "no lock predicted at this strength");
    ASSERT_EQ(check.predicted.size(), 1u);
    EXPECT_TRUE(std::isnan(check.predicted[0]));
    EXPECT_TRUE(std::isnan(check.measured[0]));
    EXPECT_TRUE(std::isnan(check.error));
  }
}

// A ring of three identical oscillators, each driven diffusively by the one before it, with
// delta_i the lag of each on the one before it (summing to 0 mod 1). A lock has the same H at
// every delta_i. H = (k/2)(sqrt 2 sin(2 pi psi - pi/4) + 1) takes each value at psi and 3/4 - psi,
// so the locks are the splay states (every delta equal: 0, 1/3, 2/3) and the three orderings of
// (1/4, 1/4, 1/2). At a splay state the eigenvalues are H'(delta) (exp(-2 pi i m / 3) - 1), real
// part -1.5 H'(delta), with H'(psi) = pi k (cos 2 pi psi + sin 2 pi psi): in phase and 1/3 are
// stable, 2/3 not. At (1/4, 1/4, 1/2) they are pi k (-1 +- sqrt 5) / 2: saddles.
// The pairs leave the ring out: the whole network's phase model finds the locks.
TEST(NetworkCoupling, RingOfThreeLocksWhereTheWholeNetworksPhaseModelSays) {
  const auto m = Trio(
      Diffusive("a", "b") + Diffusive("b", "c") + Diffusive("c", "a"));
  NetworkCouplingOptions options;
  options.lags = 40;
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_TRUE(c.failed_instance.empty());
  EXPECT_FALSE(c.pairs_are_network);
  ASSERT_EQ(c.network_locks.size(), 6u);
  const double k = 0.05, period = c.instances[0].cycle->period;
  auto slope = [k](double psi) {
    return std::numbers::pi * k * (std::cos(kTwoPi * psi) + std::sin(kTwoPi * psi));
  };
  const double saddle = std::numbers::pi * k * (std::sqrt(5.0) - 1) / 2;
  // Sorted by phase (b's, then c's); b lags a by delta_b, c lags b by delta_c.
  struct Expected {
    double b, c, growth, h;  // phases, the slowest relaxation or fastest growth, H at the lock
  };
  const Expected expected[6] = {
      {0.0, 0.0, -1.5 * slope(0.0), ClosedFormH(k, 1.0, 0.0)},
      {2.0 / 3, 1.0 / 3, -1.5 * slope(1.0 / 3), ClosedFormH(k, 1.0, 1.0 / 3)},
      {0.5, 0.25, saddle, k},
      {1.0 / 3, 2.0 / 3, -1.5 * slope(2.0 / 3), ClosedFormH(k, 1.0, 2.0 / 3)},
      {0.75, 0.25, saddle, k},
      {0.75, 0.5, saddle, k}};
  std::vector<const Expected*> order;
  for (const Expected& e : expected) order.push_back(&e);
  std::sort(order.begin(), order.end(), [](const Expected* x, const Expected* y) {
    return x->b != y->b ? x->b < y->b : x->c < y->c;
  });
  for (int l = 0; l < 6; ++l) {
    const NetworkLock& lock = c.network_locks[l];
    const Expected& e = *order[l];
    EXPECT_NEAR(lock.phases[0], 0.0, 1e-12) << l;
    EXPECT_NEAR(lock.phases[1], e.b, 1e-7) << l;
    EXPECT_NEAR(lock.phases[2], e.c, 1e-7) << l;
    EXPECT_NEAR(lock.growth, e.growth, 1e-3) << l;
    EXPECT_EQ(lock.stable(), e.growth < 0) << l;
    EXPECT_NEAR(lock.period, period / (1 + e.h), 1e-8 * period) << l;
  }
  // The network's own cycle is sought from the first of them.
  const PredictedStart start = PredictNetworkStart(*m, {});
  ASSERT_TRUE(start.ok()) << start.reason;
  ASSERT_EQ(start.lags.size(), 3u);
  for (const PredictedStart::Lag& lag : start.lags) EXPECT_NEAR(lag.lag, 0.0, 1e-7) << lag.pair;
  // Measured on the network, both stable locks, at every strength (identical oscillators: the
  // lags do not move with the strength, and the error is the measurement's).
  options.check = true;
  const NetworkCoupling checked = AnalyzeNetworkCoupling(*m, options);
  ASSERT_EQ(checked.checks.size(), 2 * NetworkCouplingOptions{}.check_strengths.size());
  for (const LockCheck& check : checked.checks) {
    EXPECT_EQ(check.status, "ok") << check.message;
    EXPECT_LT(check.error, 1e-6) << check.configuration << " at " << check.coupling_scale;
  }
}

// The ring of three with couplings of its own strength each: b.x += kab (a.x - b.x), c.x +=
// kbc (b.x - c.x), a.x += kca (c.x - a.x). With H0(psi) = (1/2)(sin 2 pi psi - cos 2 pi psi + 1)
// (H over k), a lock with b at phase theta_b and c at theta_c has kab H0(-theta_b) =
// kbc H0(theta_b - theta_c) = kca H0(theta_c), and moves with kab at -J^{-1} (H0(-theta_b), 0),
// J the Jacobian of those two differences in (theta_b, theta_c). The pairs alone know nothing of
// the splay state near (2/3, 1/3) (stable for couplings this close; at kbc = 0.04 it is gone):
// each pair's own lag moved with its own drift (b on a by
// -H0/H0' at b's own lock, c on b and c on a not at all), not as the ring's lock does.
TEST(NetworkCoupling, RingLagSensitivityIsTheWholeNetworksAtItsLock) {
  const double kab = 0.05, kbc = 0.048, kca = 0.049;
  const std::string text =
      "format = \"nsprc-network 1\"\nname = \"ring\"\n"
      "[instances.a]\nmodel = \"stuart-landau\"\n"
      "[instances.b]\nmodel = \"stuart-landau\"\ninit = { x = -0.5 }\n"
      "[instances.c]\nmodel = \"stuart-landau\"\ninit = { y = 0.5 }\n"
      "[parameters]\nkab = 0.05\nkbc = 0.048\nkca = 0.049\n"
      "[[coupling]]\nname = \"ab\"\ntarget = \"b.x\"\nterm = \"kab*(a.x - b.x)\"\n"
      "[[coupling]]\nname = \"bc\"\ntarget = \"c.x\"\nterm = \"kbc*(b.x - c.x)\"\n"
      "[[coupling]]\nname = \"ca\"\ntarget = \"a.x\"\nterm = \"kca*(c.x - a.x)\"\n";
  const auto m = ModelFromNetwork(CompileNetworkText(text, "ring.toml"));
  auto h0 = [](double psi) { return ClosedFormH(1.0, 1.0, psi); };
  auto dh0 = [](double psi) {
    return std::numbers::pi * (std::cos(kTwoPi * psi) + std::sin(kTwoPi * psi));
  };
  // The splay lock by Newton's method on the closed form, and its d theta / d kab.
  double tb = 2.0 / 3, tc = 1.0 / 3;
  double j11 = 0, j12 = 0, j21 = 0, j22 = 0;
  for (int i = 0; i < 50; ++i) {
    const double u = -tb, v = tb - tc, w = tc;
    const double f1 = kab * h0(u) - kca * h0(w), f2 = kbc * h0(v) - kca * h0(w);
    j11 = -kab * dh0(u);
    j12 = -kca * dh0(w);
    j21 = kbc * dh0(v);
    j22 = -kbc * dh0(v) - kca * dh0(w);
    const double det = j11 * j22 - j12 * j21;
    tb -= (j22 * f1 - j12 * f2) / det;
    tc -= (-j21 * f1 + j11 * f2) / det;
  }
  const double det = j11 * j22 - j12 * j21, g = h0(-tb);  // d F / d kab = (g, 0)
  const double d_tb = -(j22 * g) / det, d_tc = -(-j21 * g) / det;
  NetworkCouplingOptions options;
  options.lags = 40;
  options.lag_parameters = {m->spec().ParameterIndex("kab")};
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_FALSE(c.pairs_are_network);
  // Pairs a-b, b-c, a-c: b on a, c on b, c on a.
  const double expected_lag[3] = {tb, WrapLag(tc - tb), tc};
  const double expected[3] = {d_tb, d_tc - d_tb, d_tc};
  // Two stable locks, in phase and the splay state, three pairs each.
  ASSERT_EQ(c.lag_sensitivities.size(), 6u);
  int splay = 0, in_phase = 0;
  for (int configuration = 0; configuration < 2; ++configuration) {
    const LagSensitivity* at = &c.lag_sensitivities[3 * configuration];
    for (int p = 0; p < 3; ++p) {
      EXPECT_EQ(at[p].configuration, configuration);
      EXPECT_EQ(at[p].pair, p);
      EXPECT_EQ(at[p].status, "ok");
    }
    if (LagDistance(at[0].lag, tb) < 1e-6) {
      ++splay;
      for (int p = 0; p < 3; ++p) {
        EXPECT_NEAR(at[p].lag, expected_lag[p], 1e-7) << p;
        // H to some 1e-9 of k, its slope in the Jacobian by central differences over 1e-6.
        EXPECT_NEAR(at[p].dlag_dp, expected[p], 1e-5 * std::abs(d_tb)) << p;
      }
    } else {
      // In phase nothing moves: every H is 0 there whatever its k.
      ++in_phase;
      for (int p = 0; p < 3; ++p) {
        EXPECT_NEAR(at[p].lag, 0.0, 1e-7) << p;
        EXPECT_NEAR(at[p].dlag_dp, 0.0, 1e-6) << p;
      }
    }
  }
  EXPECT_EQ(splay, 1) << "no sensitivity at the splay lock (" << tb << ", " << tc << ")";
  EXPECT_EQ(in_phase, 1);
}

// The ring of three beside a two-way pair d, e that no term joins to it: the relative phase of
// the two groups is neutral (the whole network's Jacobian is singular there, and no lock was
// found), so each group's locks are found on their own: the ring's six, then the pair's in phase
// (stable) and in antiphase (unstable, drift -k sin 2 pi psi), each with the other group nan.
TEST(NetworkCoupling, SeparateGroupsLockEachOnItsOwn) {
  const std::string text =
      "format = \"nsprc-network 1\"\nname = \"ring-and-pair\"\n"
      "[instances.a]\nmodel = \"stuart-landau\"\n"
      "[instances.b]\nmodel = \"stuart-landau\"\ninit = { x = -0.5 }\n"
      "[instances.c]\nmodel = \"stuart-landau\"\ninit = { y = 0.5 }\n"
      "[instances.d]\nmodel = \"stuart-landau\"\n"
      "[instances.e]\nmodel = \"stuart-landau\"\ninit = { x = -0.5 }\n"
      "[parameters]\nk = 0.05\n" +
      Diffusive("a", "b") + Diffusive("b", "c") + Diffusive("c", "a") + Diffusive("d", "e") +
      Diffusive("e", "d");
  const auto m = ModelFromNetwork(CompileNetworkText(text, "ring-and-pair.toml"));
  NetworkCouplingOptions options;
  options.lags = 40;
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_TRUE(c.failed_instance.empty());
  EXPECT_FALSE(c.pairs_are_network);
  ASSERT_EQ(c.network_locks.size(), 8u);
  const auto ring = Trio(Diffusive("a", "b") + Diffusive("b", "c") + Diffusive("c", "a"));
  const NetworkCoupling alone = AnalyzeNetworkCoupling(*ring, options);
  ASSERT_EQ(alone.network_locks.size(), 6u);
  for (int l = 0; l < 6; ++l) {
    const NetworkLock& lock = c.network_locks[l];
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(lock.phases[i], alone.network_locks[l].phases[i], 1e-9) << l << " " << i;
    }
    EXPECT_TRUE(std::isnan(lock.phases[3]) && std::isnan(lock.phases[4])) << l;
    EXPECT_NEAR(lock.growth, alone.network_locks[l].growth, 1e-9) << l;
  }
  const double k = 0.05;
  for (int l = 6; l < 8; ++l) {
    const NetworkLock& lock = c.network_locks[l];
    EXPECT_TRUE(std::isnan(lock.phases[0]) && std::isnan(lock.phases[2])) << l;
    EXPECT_EQ(lock.phases[3], 0.0) << l;
    const double psi = l == 6 ? 0.0 : 0.5;
    EXPECT_NEAR(lock.phases[4], psi, 1e-7) << l;
    // d drift / d psi = -2 pi k cos 2 pi psi, per period of d.
    EXPECT_NEAR(lock.growth, -kTwoPi * k * std::cos(kTwoPi * psi), 1e-3) << l;
  }
  // The start combines a stable lock of each group: every pair has its lag, all in phase here
  // (it used to take the ring's lock alone and say the pair d-e had no stable lag).
  const PredictedStart start = PredictNetworkStart(*m, {});
  ASSERT_TRUE(start.ok()) << start.reason;
  ASSERT_EQ(start.lags.size(), 4u);
  for (const PredictedStart::Lag& lag : start.lags) EXPECT_NEAR(lag.lag, 0.0, 1e-7) << lag.pair;
}

// Two identical undriven oscillators both driving a third: nothing sets the drivers' relative
// phase, so the whole network has no stable lock, and the start falls back on the pairs' own.
TEST(NetworkCoupling, TwoUndrivenDriversLeaveTheNetworkWithoutALock) {
  const auto m = Trio(
      Diffusive("a", "b") + Diffusive("c", "b"));
  NetworkCouplingOptions options;
  options.lags = 20;
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_TRUE(c.failed_instance.empty());
  EXPECT_FALSE(c.pairs_are_network);
  EXPECT_TRUE(c.network_locks.empty());
  const PredictedStart start = PredictNetworkStart(*m, {});
  EXPECT_TRUE(start.ok()) << start.reason;
}

// Three instances that are no one's twins (their initial states differ) find their cycles and
// iPRCs side by side: the same numbers as one after the other, bit for bit.
TEST(NetworkCoupling, InstancesFoundSideBySideGiveWhatOneThreadGives) {
  const auto m = Trio(Diffusive("a", "b") + Diffusive("b", "c") + Diffusive("c", "a"));
  NetworkCouplingOptions options;
  options.lags = 16;
  options.threads = 1;
  const NetworkCoupling alone = AnalyzeNetworkCoupling(*m, options);
  options.threads = 2;
  const NetworkCoupling side_by_side = AnalyzeNetworkCoupling(*m, options);
  ASSERT_TRUE(alone.failed_instance.empty() && side_by_side.failed_instance.empty());
  ASSERT_EQ(alone.instances.size(), 3u);
  EXPECT_NE(alone.instances[1].cycle, alone.instances[0].cycle);  // each its own
  EXPECT_NE(alone.instances[2].cycle, alone.instances[0].cycle);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(alone.instances[i].cycle->period, side_by_side.instances[i].cycle->period) << i;
    EXPECT_EQ(alone.instances[i].cycle->x0, side_by_side.instances[i].cycle->x0) << i;
    EXPECT_EQ(alone.instances[i].iprc->z0, side_by_side.instances[i].iprc->z0) << i;
  }
  ASSERT_EQ(alone.terms.size(), side_by_side.terms.size());
  for (size_t k = 0; k < alone.terms.size(); ++k) {
    EXPECT_EQ(alone.terms[k].h, side_by_side.terms[k].h) << alone.terms[k].name;
  }
  ASSERT_EQ(alone.network_locks.size(), side_by_side.network_locks.size());
  for (size_t l = 0; l < alone.network_locks.size(); ++l) {
    EXPECT_EQ(alone.network_locks[l].phases, side_by_side.network_locks[l].phases) << l;
  }
}

// Where two instances have no cycle (w = b: every state on the unit circle is a fixed point),
// the first of them is named, whichever thread finished first.
TEST(NetworkCoupling, TheFirstInstanceWithoutACycleIsNamedWhateverTheThreads) {
  const std::string text =
      "format = \"nsprc-network 1\"\nname = \"trio\"\n"
      "[instances.a]\nmodel = \"stuart-landau\"\n"
      "[instances.b]\nmodel = \"stuart-landau\"\nparameters = { w = 1.0 }\n"
      "[instances.c]\nmodel = \"stuart-landau\"\nparameters = { w = 1.0 }\ninit = { y = 0.5 }\n"
      "[parameters]\nk = 0.05\n" +
      Diffusive("a", "b") + Diffusive("b", "c");
  const auto m = ModelFromNetwork(CompileNetworkText(text, "trio.toml"));
  for (int threads : {1, 2}) {
    NetworkCouplingOptions options;
    options.lags = 8;
    options.threads = threads;
    const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
    EXPECT_EQ(c.failed_instance, "b") << threads << " threads";
  }
}

// An instance that no term reads or drives: no cycle of its own is sought for it (it is no
// other instance's twin), the start leaves it at its initial state, and the network's search
// fails with a message that names the separate groups (their relative phase is neutral).
TEST(NetworkCoupling, AnInstanceInNoTermIsAGroupOfItsOwn) {
  const auto m = Trio(Diffusive("a", "b"));
  const std::vector<std::vector<int>> groups = CoupledGroups(*m->network());
  EXPECT_EQ(groups, (std::vector<std::vector<int>>{{0, 1}, {2}}));
  NetworkCouplingOptions options;
  options.lags = 20;
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_TRUE(c.failed_instance.empty());
  ASSERT_EQ(c.instances.size(), 3u);
  EXPECT_TRUE(c.instances[0].cycle->ok());
  EXPECT_FALSE(c.instances[2].cycle->ok());
  EXPECT_NE(c.instances[2].cycle->message.find("not sought"), std::string::npos);
  const PredictedStart start = PredictNetworkStart(*m, {});
  ASSERT_TRUE(start.ok()) << start.reason;
  EXPECT_EQ(start.x0.segment(4, 2), m->InitialState().segment(4, 2));  // c where it starts
  const LimitCycle cycle = FindModelCycle(*m, {});
  EXPECT_FALSE(cycle.ok());
  EXPECT_NE(cycle.message.find("no coupling term connects the instances' groups {a, b}, {c}"),
            std::string::npos)
      << cycle.message;
  // Its checks say the same, without a search of 500 periods for each.
  options.check = true;
  const NetworkCoupling checked = AnalyzeNetworkCoupling(*m, options);
  ASSERT_FALSE(checked.checks.empty());
  for (const LockCheck& check : checked.checks) {
    EXPECT_EQ(check.status, "not_converged");
    EXPECT_NE(check.message.find("no coupling term connects the instances' groups {a, b}, {c}"),
              std::string::npos)
        << check.message;
  }
}

// A per-state tolerance names a state of the network ("a.x"): each instance alone takes its own
// ("x" for a, none for b) instead of refusing a name it does not have.
TEST(NetworkCoupling, PerStateTolerancesReachTheInstancesAlone) {
  const auto m = Pair(Diffusive("a", "b"));
  CycleOptions cycle;
  cycle.simulation.accuracy.atol.by_name = {{"a.x", 1e-12}};
  NetworkCouplingOptions options;
  options.lags = 20;
  options.cycle = cycle;
  options.iprc.accuracy = cycle.simulation.accuracy;
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_TRUE(c.failed_instance.empty());
  ASSERT_EQ(c.instances.size(), 2u);
  EXPECT_TRUE(c.instances[1].cycle->ok());
  const LimitCycle found = FindModelCycle(*m, cycle);
  EXPECT_TRUE(found.ok()) << found.message;
}

// The phase model of a ring of n detuned Stuart-Landau oscillators (Omega_i = 1 + 0.001 i, each
// driven diffusively by the one before it, k = 0.05), its H in closed form: the pair's H over
// Omega of the driven (its z scales as 1 / Omega, its cycle is the unit circle still).
PhaseModel DetunedRing(int n, int table) {
  PhaseModel model;
  const double k = 0.05;
  std::vector<double> omega;
  for (int i = 0; i < n; ++i) {
    omega.push_back(1 + 0.001 * i);
    model.periods.push_back(kTwoPi / omega.back());
  }
  for (int i = 0; i < n; ++i) {
    PhaseModel::Term term;
    term.driven = (i + 1) % n;
    term.driver = i;
    for (int j = 0; j < table; ++j) {
      term.h.push_back(ClosedFormH(k, 1.0, double(j) / table) / omega[term.driven]);
    }
    model.terms.push_back(term);
  }
  model.exact = [k, omega, n](int term, double lag) {
    return ClosedFormH(k, 1.0, lag) / omega[(term + 1) % n];
  };
  return model;
}

// A ring of 30 relaxes from in phase to a stable lock at only -0.0044 per period, some 1e-2 of
// the drift's stiffness bound: the relaxation gave up after a fixed budget, and the phase model
// had "0 stable locks and 4 unstable". Relaxed here on its own (forward Euler, 30000 periods),
// the in-phase start settles on a lock the search now finds.
TEST(NetworkPhaseModel, ASlowlyRelaxingRingOfThirtyFindsItsStableLock) {
  const int n = 30;
  const PhaseModel model = DetunedRing(n, 100);
  NetworkLockSearch search;
  const std::vector<NetworkLock> locks = FindNetworkLocks(model, 1e-9, true, {}, &search);
  EXPECT_EQ(search.starts_tried, kNetworkLockStarts);
  EXPECT_GE(search.starts_settled, 1);
  std::vector<double> theta(n, 0.0);
  for (int step = 0; step < 60000; ++step) {
    std::vector<double> rate(n);
    for (int i = 0; i < n; ++i) {
      const int driver = (i + n - 1) % n;
      rate[i] = (1 + model.exact(driver, theta[driver] - theta[i])) / model.periods[i];
    }
    for (int i = 0; i < n; ++i) theta[i] += 0.5 * rate[i];
  }
  int found = 0;
  for (const NetworkLock& lock : locks) {
    EXPECT_TRUE(lock.stable());
    double distance = 0.0;
    for (int i = 1; i < n; ++i) {
      distance = std::max(distance, LagDistance(lock.phases[i], theta[i] - theta[0]));
    }
    if (distance > 1e-6) continue;
    ++found;
    EXPECT_NEAR(lock.growth, -0.0044, 2e-4);
  }
  EXPECT_EQ(found, 1);
}

// The drift -sin(2 pi (psi - 0.1)) falls through zero at 0.1 (stable) and rises at 0.6.
TEST(PhaseLocking, ZerosOfTheDriftAndTheirStability) {
  auto drift = [](double psi) { return -std::sin(2 * std::numbers::pi * (psi - 0.1)); };
  std::vector<double> grid;
  for (int i = 0; i < 16; ++i) grid.push_back(drift(i / 16.0));
  const std::vector<LockedLag> all = FindLockedLags(grid, drift, 1e-12);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_NEAR(all[0].lag, 0.1, 1e-11);
  EXPECT_TRUE(all[0].stable());
  EXPECT_NEAR(all[0].slope, -2 * std::numbers::pi, 1e-6);
  EXPECT_NEAR(all[1].lag, 0.6, 1e-11);
  EXPECT_FALSE(all[1].stable());
  const std::vector<LockedLag> stable = FindLockedLags(grid, drift, 1e-12, 1e-6, true);
  ASSERT_EQ(stable.size(), 1u);
  EXPECT_NEAR(stable[0].lag, 0.1, 1e-11);
}

// No coupling and no detuning: every lag is neutral, and none is reported as a lock (there were
// as many "locks" as grid points).
TEST(PhaseLocking, AZeroDriftHasNoLocks) {
  const std::vector<double> grid(16, 0.0);
  EXPECT_TRUE(FindLockedLags(grid, [](double) { return 0.0; }, 1e-12).empty());
}

// A drift that only touches zero, 1 - cos(2 pi psi) with rounding of 4e-14 at psi = 0: its
// sign there is the rounding's, and was reported as a stable lock at 3e-7 (slope -2.5e-7) and
// an unstable one at 0.9999997. Nothing the linear theory can decide: no lock.
TEST(PhaseLocking, ATouchingZeroIsNoLock) {
  auto drift = [](double psi) {
    return 1 - std::cos(2 * std::numbers::pi * psi) - (std::abs(psi) < 1e-3 ? 4e-14 : 0.0);
  };
  std::vector<double> grid;
  for (int i = 0; i < 16; ++i) grid.push_back(drift(i / 16.0));
  EXPECT_TRUE(FindLockedLags(grid, drift, 1e-12).empty());
}

// Two integrate-and-fire neurons that excite each other lock in phase and fire at one instant:
// the cycle stands, but a perturbation that lets a fire first and one that lets b fire first
// shift the phase differently (-1.33 and +2.02 per unit of a.v), so there is no iPRC. It was ok,
// with z and dT/dp that depended on which event was handled first.
TEST(CoincidentEvents, InstancesFiringTogetherHaveNoIprc) {
  const std::string lif = std::string(NSPRC_SOURCE_DIR) + "/models/lif/lif.toml";
  const std::string text =
      "format = \"nsprc-network 1\"\nname = \"lif-pair\"\n"
      "[instances.a]\nmodel = \"" + lif + "\"\n"
      "[instances.b]\nmodel = \"" + lif + "\"\ninit = { v = 0.5 }\n"
      "[parameters]\nk = 0.05\n"
      "[[coupling]]\nname = \"a_to_b\"\ntarget = \"b.v\"\nterm = \"k*heav(a.v - 0.8)\"\n"
      "[[coupling]]\nname = \"b_to_a\"\ntarget = \"a.v\"\nterm = \"k*heav(b.v - 0.8)\"\n";
  const auto model = ModelFromNetwork(CompileNetworkText(text, "lif-pair.toml"));
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  EXPECT_NE(cycle.coincident_events.find("a."), std::string::npos) << cycle.coincident_events;
  EXPECT_NE(cycle.coincident_events.find("b."), std::string::npos) << cycle.coincident_events;
  const Iprc iprc = ComputeIprc(*model, cycle);
  EXPECT_FALSE(iprc.ok());
  EXPECT_STREQ(iprc.code(), "not_differentiable");
  EXPECT_NE(iprc.message.find("not differentiable"), std::string::npos) << iprc.message;
  // Each neuron alone fires alone.
  const auto alone = model->network()->Alone(0, *model);
  EXPECT_EQ(FindLimitCycle(*alone, alone->InitialState()).coincident_events, "");
}

}  // namespace
}  // namespace nsprc
