// Networks against a second method and against the model they extend: the one-joint chain is
// sns-hip exactly; a composite model's adjoint iPRC equals its brute force; for two sns-hip
// joints coupled by a weak angle-gated pathway, the lag measured on the network differs from the
// predicted one by O(strength); a chain's cycle is found from the predicted locks in a few
// periods, where its lags would relax from the in-phase initial state for hundreds.

#include <gtest/gtest.h>

#include <algorithm>

#include <random>

#include "models/registry.h"
#include "models/sns_chain/sns_chain.h"
#include "nsprc/model/network.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/orbit/limit_cycle.h"
#include "nsprc/orbit/monodromy.h"
#include "nsprc/prc/adjoint_iprc.h"
#include "nsprc/prc/bruteforce_iprc.h"
#include "nsprc/prc/iprc_agreement.h"
#include "nsprc/prc/model_cycle.h"
#include "nsprc/prc/network_coupling.h"

namespace nsprc {
namespace {

std::unique_ptr<HybridModel> Chain(int joints) {
  return ModelFromNetwork(CompileNetworkText(SnsChainNetworkText(joints), "sns-chain"));
}

// The same equations in a network of one: field and Jacobian as the compiled model's (the file
// model's agreement, 1e-12, see model_file/equivalence_test.cpp), and the same iPRC.
TEST(NetworkValidation, OneJointChainIsSnsHip) {
  const auto chain = Chain(1);
  const auto hip = MakeBuiltinModel("sns-hip");
  ASSERT_EQ(chain->num_states(), hip->num_states());
  std::mt19937 random(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    Vector x = hip->InitialState();
    for (int i = 0; i < x.size(); ++i) x[i] += 10 * u(random);
    Vector f(7), g(7);
    Matrix a(7, 7), b(7, 7);
    chain->FreeField(chain->DiscreteAt(x), x.data(), f.data());
    hip->FreeField(hip->DiscreteAt(x), x.data(), g.data());
    chain->FreeJacobian(chain->DiscreteAt(x), x.data(), a.data());
    hip->FreeJacobian(hip->DiscreteAt(x), x.data(), b.data());
    EXPECT_LE((f - g).norm(), 1e-12 * (1 + g.norm()));
    EXPECT_LE((a - b).norm(), 1e-12 * (1 + b.norm()));
  }
  const LimitCycle c1 = FindLimitCycle(*chain, chain->InitialState());
  const LimitCycle c2 = FindLimitCycle(*hip, hip->InitialState());
  ASSERT_TRUE(c1.ok() && c2.ok());
  EXPECT_NEAR(c1.period, c2.period, 1e-7 * c2.period);  // both closed to rtol 1e-10
  const Iprc z1 = ComputeIprc(*chain, c1), z2 = ComputeIprc(*hip, c2);
  ASSERT_EQ(z1.samples.size(), z2.samples.size());
  for (size_t j = 0; j < z1.samples.size(); ++j) {
    EXPECT_LE((z1.samples[j].z - z2.samples[j].z).norm(), 1e-6 * (1 + z2.samples[j].z.norm()));
  }
}

// Two Stuart-Landau oscillators coupled both ways (the network's phase-difference multiplier is
// 0.73, so the brute force settles quickly): every state's iPRC within 1% of its largest value.
TEST(NetworkValidation, CompositeIprcEqualsItsBruteForce) {
  const auto m = ModelFromNetwork(CompileNetworkText(
      "format = \"nsprc-network 1\"\nname = \"pair\"\n"
      "[instances.a]\nmodel = \"stuart-landau\"\n"
      "[instances.b]\nmodel = \"stuart-landau\"\nparameters = { w = 2.05 }\n"
      "[[coupling]]\nname = \"ab\"\ntarget = \"b.x\"\nterm = \"0.2*(a.x - b.x)\"\n"
      "[[coupling]]\nname = \"ba\"\ntarget = \"a.y\"\nterm = \"0.2*(b.y - a.y)\"\n",
      "pair.toml"));
  const LimitCycle cycle = FindLimitCycle(*m, m->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  IprcOptions options;
  options.phases = 24;
  const Iprc adjoint = ComputeIprc(*m, cycle, options);
  BruteForceOptions bf_options;
  bf_options.phases = 24;
  bf_options.central = true;
  bf_options.eps_rel = 1e-3;
  bf_options.settle_periods = 60;
  const BruteForceIprc bf = ComputeBruteForceIprc(*m, cycle, bf_options);
  ASSERT_EQ(bf.failed, 0) << bf.first_failure;
  const IprcAgreement agreement = CompareIprcs(cycle, adjoint, bf, 0.0);
  for (int i = 0; i < m->num_states(); ++i) {
    EXPECT_LT(agreement.components[i].max_difference, 0.01) << m->spec().states[i].name;
  }
}

// Two identical sns-hip joints, the first gating an excitatory synapse onto the second's
// flexor: no detuning, so the predicted lag is the same at every strength, and the network's
// own lag is within O(strength) of it.
TEST(NetworkValidation, TwoSnsHipJointsLockWherePredictedToFirstOrder) {
  const auto m = Chain(2);
  NetworkCouplingOptions options;
  options.lags = 50;
  options.check = true;
  const NetworkCoupling c = AnalyzeNetworkCoupling(*m, options);
  ASSERT_TRUE(c.failed_instance.empty());
  ASSERT_EQ(c.pairs.size(), 1u);
  ASSERT_EQ(c.checks.size(), 3u);
  for (const LockCheck& check : c.checks) {
    ASSERT_EQ(check.status, "ok") << check.coupling_scale << ": " << check.message;
    EXPECT_NEAR(check.predicted[0], c.checks[0].predicted[0], 1e-9);
  }
  // Measured: 4e-7 cycles at every strength: the first-order term of the error is below the
  // measurement's floor (event times to about 1e-7 of a period), the joints' other multipliers
  // being 0.003 per period. Within O(strength) then means: small, and not growing as it weakens.
  for (const LockCheck& check : c.checks) EXPECT_LT(check.error, 1e-5) << check.coupling_scale;
  EXPECT_LE(c.checks[2].error, c.checks[0].error + 1e-6);
}

// The start's coarse H (z between the step propagators, the quadrature over runs of steps) puts
// the locks where the exact one does, far inside the 1e-4 of a cycle they are refined to.
TEST(NetworkValidation, TheStartsCoarseInteractionFunctionIsCloseToTheExactOne) {
  const auto m = Chain(2);
  NetworkCouplingOptions options;
  options.lags = 32;
  const NetworkCoupling exact = AnalyzeNetworkCoupling(*m, options);
  options.coarse_quadrature = true;
  const NetworkCoupling coarse = AnalyzeNetworkCoupling(*m, options);
  ASSERT_TRUE(exact.failed_instance.empty() && coarse.failed_instance.empty());
  const std::vector<double>& h = exact.terms[0].h;
  const double range = *std::max_element(h.begin(), h.end()) - *std::min_element(h.begin(), h.end());
  double worst = 0.0;
  for (size_t i = 0; i < h.size(); ++i) worst = std::max(worst, std::abs(coarse.terms[0].h[i] - h[i]));
  // Measured: 3e-4 of H's range (z's stiff boundary layers in long steps), the lock 1e-8.
  EXPECT_LT(worst, 1e-3 * range);
  ASSERT_FALSE(exact.pairs[0].locks.empty());
  EXPECT_NEAR(coarse.pairs[0].locks[0].lag, exact.pairs[0].locks[0].lag, 1e-6);
}

// From the in-phase initial state sns-chain-4's transient lasts 193 periods; from the predicted
// locks the fast modes die in a few and Newton closes the rest.
TEST(NetworkValidation, ChainCycleStartsAtThePredictedLocks) {
  const auto m = Chain(4);
  const PredictedStart predicted = PredictNetworkStart(*m, {});
  ASSERT_TRUE(predicted.ok()) << predicted.reason;
  ASSERT_EQ(predicted.lags.size(), 3u);
  EXPECT_EQ(predicted.lags[0].pair, "j1-j2");
  const LimitCycle cycle = FindModelCycle(*m, {});
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  EXPECT_NE(cycle.start.find("predicted lags j1-j2"), std::string::npos) << cycle.start;
  EXPECT_LE(cycle.transient_periods, 10);
  // The lags on the network's own cycle are the predicted ones to O(strength).
  const NetworkView& network = *m->network();
  auto first_time = [&](int instance) {
    for (const Event& e : cycle.trajectory.events) {
      if (IsPhaseReference(network.instances()[instance].phase, e)) return e.t;
    }
    return -1.0;
  };
  for (int p = 0; p < 3; ++p) {
    double lag = (first_time(p) - first_time(p + 1)) / cycle.period;
    lag -= std::floor(lag);
    EXPECT_NEAR(lag, predicted.lags[p].lag, 1e-2) << predicted.lags[p].pair;
  }
}

// From the predicted start Newton's first iterate is integrated at a looser tolerance (the
// coarse return is some 2e-5 from the cycle); the cycle is still the one a settled transient
// closes: same period and phase-zero state, and a period integrated as accurately.
TEST(NetworkValidation, ChainCycleFromTheRoughStartIsTheSettledOne) {
  const auto m = Chain(4);
  const LimitCycle rough = FindModelCycle(*m, {});
  ASSERT_TRUE(rough.ok()) << rough.message;
  const LimitCycle settled = FindLimitCycle(*m, rough.x0, {});
  ASSERT_TRUE(settled.ok()) << settled.message;
  EXPECT_NEAR(rough.period, settled.period, 1e-9 * settled.period);
  EXPECT_LT((rough.x0 - settled.x0).cwiseAbs().maxCoeff(), 1e-7 * settled.x0.cwiseAbs().maxCoeff());
  const double steps = static_cast<double>(settled.trajectory.times.size());
  EXPECT_NEAR(static_cast<double>(rough.trajectory.times.size()), steps, 0.02 * steps);
}

// Between events the chain's joints are coupled only through the gated synapses' jumps: the
// Magnus sweep takes one 7 x 7 exponential per joint (StateGroups). CVODES on the whole linear
// flow, with its own steps, must agree.
TEST(NetworkValidation, ChainMonodromyByJointsEqualsTheWholeLinearFlow) {
  const auto m = Chain(3);
  const LimitCycle cycle = FindModelCycle(*m, {});
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  const MonodromyResult by_linear_flow = MonodromyByLinearFlow(*m, cycle.trajectory, Accuracy{});
  ASSERT_TRUE(by_linear_flow.ok()) << by_linear_flow.message;
  const double scale = cycle.monodromy.cwiseAbs().maxCoeff();
  EXPECT_LT((by_linear_flow.matrix - cycle.monodromy).cwiseAbs().maxCoeff(), 1e-6 * scale);
  // The joints' rows are coupled: the monodromy is not block diagonal, the steps were.
  EXPECT_GT(cycle.monodromy.block(7, 0, 7, 7).cwiseAbs().maxCoeff(), 1e-6 * scale);
}

// The sweep keeps each step's propagator as its joints' 7 x 7 blocks, and the adjoint runs back
// along them: it must agree with the adjoint integrated by CVODES (a dense z(t) integrates).
TEST(NetworkValidation, ChainAdjointAlongTheJointsBlocksEqualsTheIntegratedOne) {
  const auto m = Chain(3);
  const LimitCycle cycle = FindModelCycle(*m, {});
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  ASSERT_NE(cycle.propagators, nullptr);
  size_t blocks_of_a_joint = 0;
  for (const auto& groups : cycle.propagators->group_sets) {
    blocks_of_a_joint += std::count_if(groups.begin(), groups.end(),
                                       [](const std::vector<int>& g) { return g.size() == 7; });
  }
  EXPECT_GT(blocks_of_a_joint, 0u);
  IprcOptions options;
  options.phases = 40;
  const Iprc stored = ComputeIprc(*m, cycle, options);
  options.record_dense = true;
  const Iprc integrated = ComputeIprc(*m, cycle, options);
  ASSERT_TRUE(stored.ok()) << stored.message;
  ASSERT_TRUE(integrated.ok()) << integrated.message;
  EXPECT_EQ(stored.counters.steps, 0);  // nothing integrated
  EXPECT_GT(integrated.counters.steps, 0);
  ASSERT_EQ(stored.samples.size(), integrated.samples.size());
  double scale = 0, worst = 0;
  for (size_t k = 0; k < stored.samples.size(); ++k) {
    scale = std::max(scale, integrated.samples[k].z.cwiseAbs().maxCoeff());
    worst = std::max(worst, (stored.samples[k].z - integrated.samples[k].z).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-7 * scale);  // measured 2e-8 at sns-chain-8: the integration's own error
  EXPECT_LT(stored.periodicity_error, 1e-7);
}

// A model that is not a network has no predicted start: the cycle is sought from its initial
// state, and says nothing about where it started.
TEST(NetworkValidation, ModelsThatAreNotNetworksStartFromTheirInitialState) {
  const auto hip = MakeBuiltinModel("sns-hip");
  EXPECT_FALSE(PredictNetworkStart(*hip, {}).ok());
  EXPECT_TRUE(PredictNetworkStart(*hip, {}).reason.empty());
  const LimitCycle cycle = FindModelCycle(*hip, {});
  ASSERT_TRUE(cycle.ok());
  EXPECT_TRUE(cycle.start.empty());
}

// From the in-phase initial state the lags relax at about 0.98 per period: 121 periods until the
// returns agree to 1e-4. Newton takes over once they contract slowly and steadily and are
// estimated within its reach, and closes the cycle.
TEST(NetworkValidation, FromTheInPhaseStartNewtonTakesOverTheSlowTransient) {
  const auto m = Chain(2);
  const LimitCycle cycle = FindLimitCycle(*m, m->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  EXPECT_LT(cycle.transient_periods, 100);
  EXPECT_GE(cycle.newton_iterations, 1);
}

}  // namespace
}  // namespace nsprc
