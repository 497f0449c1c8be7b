// Models from the field that exist only as files (models/<name>/<name>.toml), each checked against
// a second method: McKean's piecewise-linear FitzHugh-Nagumo neuron against its closed form
// (matrix exponentials) and the brute force; the SNS triphasic CPG against the brute force. Both
// also check the surfaces the loader inferred from min/max/clip and comparisons.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "model_file/mckean_closed_form.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/prc/adjoint_iprc.h"
#include "nsprc/prc/bruteforce_iprc.h"
#include "nsprc/prc/iprc_agreement.h"
#include "nsprc/prc/period_sensitivity.h"

namespace nsprc {
namespace {

std::string ModelPath(const std::string& folder) {
  std::string path = NSPRC_SOURCE_DIR;
  path += "/models/";
  path += folder;
  path += "/";
  path += folder;
  path += ".toml";
  return path;
}

int SurfaceIndex(const ModelSpec& spec, const std::string& name) {
  for (size_t k = 0; k < spec.surfaces.size(); ++k) {
    if (spec.surfaces[k].name == name) return static_cast<int>(k);
  }
  return -1;
}

// The surfaces by name and kind, as `nsprc check` lists them.
std::map<std::string, SurfaceKind> SurfaceKinds(const ModelSpec& spec) {
  std::map<std::string, SurfaceKind> kinds;
  for (const SurfaceInfo& s : spec.surfaces) kinds[s.name] = s.kind;
  return kinds;
}

struct FileCycle {
  std::unique_ptr<HybridModel> model;
  LimitCycle cycle;
  Iprc iprc;
};

FileCycle ComputeFileCycle(const std::string& folder, int phases) {
  FileCycle c;
  c.model = LoadModelFile(ModelPath(folder));
  c.cycle = FindLimitCycle(*c.model, c.model->InitialState());
  if (c.cycle.ok()) {
    IprcOptions options;
    options.phases = phases;
    c.iprc = ComputeIprc(*c.model, c.cycle, options);
  }
  return c;
}

// The brute force at few phases (central differences, eps = 1e-3), compared with the adjoint at
// the same phases away from events (0.1% of the period, the compare command's default window).
IprcAgreement AgreementWithBruteForce(const HybridModel& model, const LimitCycle& cycle, int phases,
                                      BruteForceIprc* bruteforce) {
  IprcOptions iprc_options;
  iprc_options.phases = phases;
  const Iprc adjoint = ComputeIprc(model, cycle, iprc_options);
  BruteForceOptions options;
  options.phases = phases;
  options.eps_rel = 1e-3;
  options.central = true;
  *bruteforce = ComputeBruteForceIprc(model, cycle, options);
  return CompareIprcs(cycle, adjoint, *bruteforce, 1e-3 * cycle.period);
}

// Per crossing of a surface: the largest jump of z across it relative to max |z| there.
double RelativeJump(const IprcSample& before, const IprcSample& after) {
  const double scale = std::max(before.z.cwiseAbs().maxCoeff(), after.z.cwiseAbs().maxCoeff());
  return (after.z - before.z).cwiseAbs().maxCoeff() / scale;
}

// ---------------------------------------------------------------------------------------------
// McKean's caricature: f(v) = 2 clip(v, a/2, (1+a)/2) - v - a has two corners, both kinks.

class McKeanFhn : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { c_ = new FileCycle(ComputeFileCycle("mckean_fhn", 250)); }
  static void TearDownTestSuite() { delete c_; }

  static testing::McKeanParameters Parameters() {
    const HybridModel& m = *c_->model;
    return {m.parameter("a"), m.parameter("I"), m.parameter("eps"), m.parameter("gamma")};
  }
  // The closed-form cycle, Newton started from the library's crossings (the matching
  // conditions alone decide where it converges; the band check below makes sure it is this
  // cycle).
  static testing::McKeanCycle ClosedForm() {
    const auto& events = c_->cycle.trajectory.events;
    EXPECT_EQ(events.size(), 4u);
    std::array<double, 4> durations{};
    double previous = 0.0;
    for (size_t k = 0; k < 4 && k < events.size(); ++k) {
      durations[k] = events[k].t - previous;
      previous = events[k].t;
    }
    return testing::SolveMcKeanCycle(Parameters(), c_->cycle.x0[1], durations);
  }
  static FileCycle* c_;
};
FileCycle* McKeanFhn::c_ = nullptr;

TEST_F(McKeanFhn, SurfacesAreTheTwoCornersOfTheActivation) {
  const model_file::CompiledModel compiled = CompileModelFile(ModelPath("mckean_fhn"));
  const std::map<std::string, SurfaceKind> expected = {
      {"v = a/2", SurfaceKind::kKink},
      {"v = (1 + a)/2", SurfaceKind::kKink},
  };
  EXPECT_EQ(SurfaceKinds(compiled.spec), expected);
  // The phase surface v - a/2 is the lower corner itself, not a marker beside it.
  EXPECT_EQ(compiled.spec.phase_reference.surface, SurfaceIndex(compiled.spec, "v = a/2"));
  EXPECT_EQ(compiled.spec.phase_reference.direction, +1);
}

TEST_F(McKeanFhn, CycleSolvesTheMatchingConditions) {
  ASSERT_TRUE(c_->cycle.ok()) << c_->cycle.message;
  const testing::McKeanCycle cf = ClosedForm();
  EXPECT_LT(cf.residual, 1e-13);
  // The cycle crosses the lower corner where v' is small (0.007: the corner is the knee of the
  // v-nullcline), so the crossing time, and the period, are right to 1e-8 at rtol = 1e-10
  // (3.5e-7 here; 5e-9 at rtol = 1e-12).
  EXPECT_NEAR(c_->cycle.period, cf.Period(), 3e-8 * cf.Period());
  EXPECT_NEAR(c_->cycle.x0[0], cf.p.a / 2, 1e-10);
  EXPECT_NEAR(c_->cycle.x0[1], cf.w0, 1e-8);
  // Each piece stays in its band: the solution is the first return, not a later crossing.
  for (int k = 0; k < 4; ++k) {
    const int band = testing::McKeanCycle::kBands[k];
    const auto [lo, hi] = testing::McKeanBandLimits(cf.p, band);
    for (int j = 1; j < 50; ++j) {
      const double v = testing::McKeanFlow(cf.p, band, cf.durations[k] * j / 50, cf.starts[k])[0];
      EXPECT_GT(v, lo) << "piece " << k;
      EXPECT_LT(v, hi) << "piece " << k;
    }
  }
}

TEST_F(McKeanFhn, AdjointIprcMatchesTheClosedForm) {
  ASSERT_TRUE(c_->cycle.ok()) << c_->cycle.message;
  ASSERT_TRUE(c_->iprc.ok()) << c_->iprc.message;
  const testing::McKeanCycle cf = ClosedForm();
  double max_z = 0.0, max_error = 0.0;
  for (const IprcSample& s : c_->iprc.samples) {
    const Eigen::Vector2d exact = testing::McKeanIprc(cf, s.t);
    max_z = std::max(max_z, exact.cwiseAbs().maxCoeff());
    max_error = std::max(max_error, (s.z - exact).cwiseAbs().maxCoeff());
  }
  // 3e-7 at the default tolerances, as the trivial multiplier's error.
  EXPECT_LT(max_error, 2e-6 * max_z) << "max |z| " << max_z;
  // Kinks only: z is continuous at every crossing.
  const auto& samples = c_->iprc.samples;
  for (size_t i = 0; i + 1 < samples.size(); ++i) {
    if (samples[i].event < 0 || samples[i + 1].event != samples[i].event) continue;
    EXPECT_LT(RelativeJump(samples[i], samples[i + 1]), 1e-6) << "t = " << samples[i].t;
  }
}

// dT/dp by the adjoint against central differences of the closed-form period. The threshold a
// moves both corners and the phase surface: its dT/da is mostly the surfaces' event terms.
TEST_F(McKeanFhn, PeriodSensitivitiesMatchTheClosedForm) {
  ASSERT_TRUE(c_->cycle.ok()) << c_->cycle.message;
  ASSERT_TRUE(c_->iprc.ok()) << c_->iprc.message;
  const testing::McKeanCycle cf = ClosedForm();
  const std::vector<std::string> names = {"a", "I", "eps", "gamma"};
  std::vector<int> indices;
  for (const std::string& name : names) indices.push_back(ParameterIndexOrThrow(*c_->model, name));
  const PeriodSensitivities dT =
      ComputePeriodSensitivities(*c_->model, c_->cycle, c_->iprc, indices);
  ASSERT_TRUE(dT.ok()) << dT.message;
  for (size_t i = 0; i < names.size(); ++i) {
    const auto period_at = [&](double delta) {
      testing::McKeanParameters p = cf.p;
      double* value = i == 0 ? &p.a : i == 1 ? &p.I : i == 2 ? &p.eps : &p.gamma;
      *value += delta;
      const testing::McKeanCycle moved = testing::SolveMcKeanCycle(p, cf.w0, cf.durations);
      EXPECT_LT(moved.residual, 1e-13);
      return moved.Period();
    };
    const double h = 1e-5;
    const double exact = (period_at(h) - period_at(-h)) / (2 * h);
    EXPECT_NEAR(dT.entries[i].dT_dp, exact, 1e-5 * std::abs(exact)) << names[i];
  }
}

TEST_F(McKeanFhn, AdjointAgreesWithTheBruteForceWithinOnePercent) {
  ASSERT_TRUE(c_->cycle.ok()) << c_->cycle.message;
  BruteForceIprc bf;
  const IprcAgreement agreement = AgreementWithBruteForce(*c_->model, c_->cycle, 20, &bf);
  EXPECT_EQ(bf.failed, 0) << bf.first_failure;
  EXPECT_GE(agreement.phases_compared, 18);
  EXPECT_LT(agreement.worst, 0.01);
}

// ---------------------------------------------------------------------------------------------
// The SNS triphasic CPG: six kinks from the clamped synapses of U1..U3 (each shared by every
// synapse the neuron makes), one jump where the motor neuron crosses its feedback threshold, and
// the phase marker U1 = R/2.

class SnsTriphasic : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { c_ = new FileCycle(ComputeFileCycle("sns_triphasic", 250)); }
  static void TearDownTestSuite() { delete c_; }
  static FileCycle* c_;
};
FileCycle* SnsTriphasic::c_ = nullptr;

TEST_F(SnsTriphasic, SurfacesAreTheSynapseClampsTheFeedbackAndThePhaseMarker) {
  const model_file::CompiledModel compiled = CompileModelFile(ModelPath("sns_triphasic"));
  const auto kink = SurfaceKind::kKink;
  const std::map<std::string, SurfaceKind> expected = {
      {"U1 = 0", kink},
      {"U1 = R", kink},
      {"U2 = 0", kink},
      {"U2 = R", kink},
      {"U3 = 0", kink},
      {"U3 = R", kink},
      {"feedback", SurfaceKind::kJump},
      {"U1 - R/2 = 0", SurfaceKind::kMarker},
  };
  EXPECT_EQ(SurfaceKinds(compiled.spec), expected);
  EXPECT_EQ(compiled.spec.surfaces.size(), expected.size());  // no two with the same name
  EXPECT_EQ(compiled.spec.phase_reference.surface, SurfaceIndex(compiled.spec, "U1 - R/2 = 0"));
}

TEST_F(SnsTriphasic, CycleIsTriphasicAndCrossesEverySurfaceTwice) {
  ASSERT_TRUE(c_->cycle.ok()) << c_->cycle.message;
  EXPECT_NEAR(c_->cycle.period, 428.556, 0.01);  // ms; 516.900 without the feedback
  EXPECT_LT(c_->cycle.trivial_multiplier_error, 1e-6);
  const ModelSpec& spec = c_->model->spec();
  std::map<std::string, int> crossings;
  std::vector<double> bursts(3, -1.0);  // when each neuron reaches R
  for (const Event& e : c_->cycle.trajectory.events) {
    ASSERT_EQ(e.kind, EventKind::kCrossing);
    const std::string& name = spec.surfaces[e.index].name;
    ++crossings[name];
    for (int i = 0; i < 3; ++i) {
      std::string up = "U";
      up += std::to_string(i + 1);
      up += " = R";
      if (name == up && e.direction > 0) bursts[i] = e.t;
    }
  }
  for (const SurfaceInfo& s : spec.surfaces) {
    EXPECT_EQ(crossings[s.name], 2) << s.name;  // the marker too: U1 = R/2 up and down
  }
  // Each neuron in turn, 1 -> 3 -> 2: the one inhibited longest ago has the most sodium
  // de-inactivated and escapes first.
  EXPECT_LT(bursts[0], bursts[2]);
  EXPECT_LT(bursts[2], bursts[1]);
}

TEST_F(SnsTriphasic, IprcJumpsOnlyAtTheFeedbackThreshold) {
  ASSERT_TRUE(c_->cycle.ok()) << c_->cycle.message;
  ASSERT_TRUE(c_->iprc.ok()) << c_->iprc.message;
  const int feedback = SurfaceIndex(c_->model->spec(), "feedback");
  const int m = c_->model->spec().StateIndex("M");
  const auto& samples = c_->iprc.samples;
  int jumps = 0;
  for (size_t i = 0; i + 1 < samples.size(); ++i) {
    if (samples[i].event < 0 || samples[i + 1].event != samples[i].event) continue;
    const Event& e = c_->cycle.trajectory.events[samples[i].event];
    if (e.index == feedback) {
      // U3' jumps across M = M_th: only z_M changes, by z_U3 [U3'] / M'.
      Vector dz = samples[i + 1].z - samples[i].z;
      EXPECT_GT(std::abs(dz[m]), 1e-3 * samples[i].z.cwiseAbs().maxCoeff()) << "t = " << e.t;
      dz[m] = 0.0;
      EXPECT_LT(dz.cwiseAbs().maxCoeff(), 1e-9 * samples[i].z.cwiseAbs().maxCoeff());
      ++jumps;
    } else {
      EXPECT_LT(RelativeJump(samples[i], samples[i + 1]), 1e-6)
          << c_->model->spec().surfaces[e.index].name << " at t = " << e.t;
    }
    ++i;
  }
  EXPECT_EQ(jumps, 2);
}

TEST_F(SnsTriphasic, AdjointAgreesWithTheBruteForceWithinOnePercent) {
  ASSERT_TRUE(c_->cycle.ok()) << c_->cycle.message;
  BruteForceIprc bf;
  const IprcAgreement agreement = AgreementWithBruteForce(*c_->model, c_->cycle, 20, &bf);
  EXPECT_EQ(bf.failed, 0) << bf.first_failure;
  EXPECT_GE(agreement.phases_compared, 18);
  for (size_t i = 0; i < agreement.components.size(); ++i) {
    EXPECT_LT(agreement.components[i].max_difference, 0.01) << c_->model->spec().states[i].name;
  }
}

}  // namespace
}  // namespace nsprc
