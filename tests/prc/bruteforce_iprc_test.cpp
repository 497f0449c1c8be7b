// The brute-force iPRC against the closed forms, its determinism across threads, and its
// agreement with the adjoint on the flagship model.

#include "nsprc/prc/bruteforce_iprc.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "models/registry.h"
#include "nsprc/model/errors.h"
#include "nsprc/prc/iprc_agreement.h"
#include "prc/closed_forms.h"
#include "prc/computed_cycle.h"

namespace nsprc {
namespace {

using OnCycle = nsprc::testing::ComputedCycle;

// The cycle only: the brute force needs no adjoint.
OnCycle CycleOf(const std::string& name) { return nsprc::testing::ComputeCycle(name, 0); }

BruteForceOptions Central(int phases, double eps) {
  BruteForceOptions o;
  o.phases = phases;
  o.eps_rel = eps;
  o.central = true;
  return o;
}

TEST(BruteForceIprc, StuartLandauMatchesTheClosedForm) {
  const OnCycle s = CycleOf("stuart-landau");
  ASSERT_TRUE(s.cycle.ok());
  const BruteForceIprc bf = ComputeBruteForceIprc(*s.model, s.cycle, Central(24, 1e-3));
  EXPECT_EQ(bf.failed, 0) << bf.first_failure;
  const double w = s.model->parameter("w"), b = s.model->parameter("b");
  for (const BruteForceSample& sample : bf.samples) {
    const Vector exact = testing::StuartLandauIprc(w, b, sample.t);
    // The acceptance: 1e-4 relative. Central differences: O(eps^2) plus the phase
    // error of the runs (~1e-9) over the shift (~eps).
    EXPECT_LT((sample.z - exact).norm(), 1e-4 * exact.norm()) << "t = " << sample.t;
  }
}

TEST(BruteForceIprc, SquareWallsMatchesTheClosedFormAwayFromEvents) {
  const OnCycle s = CycleOf("square-walls");
  ASSERT_TRUE(s.cycle.ok());
  // While sliding, the wall forbids the outward side: the inward one-sided difference has an
  // O(eps) error (about 3 eps here), so eps must be well below the 1e-4 asked of the result.
  const BruteForceIprc bf = ComputeBruteForceIprc(*s.model, s.cycle, Central(40, 1e-5));
  EXPECT_EQ(bf.failed, 0) << bf.first_failure;
  int compared = 0;
  for (const BruteForceSample& sample : bf.samples) {
    // A finite perturbation within a few eps of a landing or liftoff straddles it.
    bool near_event = false;
    for (const Event& e : s.cycle.trajectory.events) {
      near_event |=
          std::abs(e.t - sample.t) < 1e-2 || std::abs(e.t - s.cycle.period - sample.t) < 1e-2;
    }
    if (near_event) continue;
    ++compared;
    const Vector exact = testing::SquareWallsIprc(sample.t);
    EXPECT_LT((sample.z - exact).cwiseAbs().maxCoeff(), 1e-4 * exact.cwiseAbs().maxCoeff())
        << "t = " << sample.t << " z = " << sample.z.transpose();
  }
  EXPECT_GT(compared, 30);
}

TEST(BruteForceIprc, WallForbidsTheOutwardPerturbationWhileSliding) {
  const OnCycle s = CycleOf("square-walls");
  ASSERT_TRUE(s.cycle.ok());
  const BruteForceIprc bf = ComputeBruteForceIprc(*s.model, s.cycle, Central(40, 1e-4));
  int one_sided = 0;
  for (const BruteForceSample& sample : bf.samples) {
    for (int i = 0; i < 2; ++i) one_sided += sample.side[i] != 0;
  }
  EXPECT_GT(one_sided, 5);  // about half the cycle slides along a wall
}

// With one return to the section allowed, no shift can be seen to settle: every sample says so,
// and is still reported.
TEST(BruteForceIprc, EachSampleTellsItsStatus) {
  const OnCycle s = CycleOf("stuart-landau");
  ASSERT_TRUE(s.cycle.ok());
  BruteForceOptions options = Central(4, 1e-3);
  const BruteForceIprc settled = ComputeBruteForceIprc(*s.model, s.cycle, options);
  options.settle_periods = 1;
  const BruteForceIprc unsettled = ComputeBruteForceIprc(*s.model, s.cycle, options);
  EXPECT_EQ(unsettled.unsettled, 4 * 2);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(settled.samples[j].StatusCode(), std::string("ok")) << j;
    EXPECT_EQ(unsettled.samples[j].StatusCode(), std::string("unsettled")) << j;
    EXPECT_TRUE(unsettled.samples[j].done);
    EXPECT_EQ(unsettled.samples[j].failed, 0);
    EXPECT_TRUE(unsettled.samples[j].z.allFinite());
  }
}

TEST(BruteForceIprc, IdenticalWithOneAndTwoThreads) {
  const OnCycle s = CycleOf("square-walls");
  ASSERT_TRUE(s.cycle.ok());
  BruteForceOptions options = Central(16, 1e-3);
  options.threads = 1;
  const BruteForceIprc one = ComputeBruteForceIprc(*s.model, s.cycle, options);
  options.threads = 2;
  std::vector<int> done;  // serialised: no lock needed
  const BruteForceIprc two =
      ComputeBruteForceIprc(*s.model, s.cycle, options, [&](int d, int total) {
        EXPECT_EQ(total, 16);
        done.push_back(d);
      });
  ASSERT_EQ(one.samples.size(), two.samples.size());
  EXPECT_EQ(two.threads, 2);
  EXPECT_EQ(done, (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16}));
  EXPECT_EQ(one.simulations, two.simulations);
  EXPECT_EQ(one.unsettled, two.unsettled);
  EXPECT_EQ(one.failed, two.failed);
  EXPECT_EQ(one.first_failure, two.first_failure);
  for (size_t j = 0; j < one.samples.size(); ++j) {
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(one.samples[j].z[i], two.samples[j].z[i]) << "phase " << j;  // bit for bit
    }
  }
}

// A caller cancels by throwing from the progress callback: the exception leaves the call.
TEST(BruteForceIprc, ExceptionFromTheProgressCallbackCancels) {
  const OnCycle s = CycleOf("square-walls");
  ASSERT_TRUE(s.cycle.ok());
  BruteForceOptions options = Central(16, 1e-3);
  options.threads = 2;
  int calls = 0;
  EXPECT_THROW(ComputeBruteForceIprc(*s.model, s.cycle, options,
                                     [&](int, int) {
                                       if (++calls == 3) throw std::runtime_error("interrupted");
                                     }),
               std::runtime_error);
  EXPECT_EQ(calls, 3);  // stopped: no progress after the exception
}

// An unperturbed run that stops is not called a perturbed one.
TEST(BruteForceIprc, FailedRunsSayWhichRunsStopped) {
  BruteForceIprc bf;
  EXPECT_EQ(bf.FailedRuns(), "");
  EXPECT_STREQ(bf.StatusCode(), "ok");
  bf.failed = 1;
  bf.unperturbed_failed = 1;
  EXPECT_EQ(bf.FailedRuns(), "1 unperturbed run failed");
  bf.failed = 3;
  EXPECT_EQ(bf.FailedRuns(), "2 perturbed runs and 1 unperturbed run failed");
  bf.unperturbed_failed = 0;
  EXPECT_EQ(bf.FailedRuns(), "3 perturbed runs failed");
  EXPECT_STREQ(bf.StatusCode(), "perturbed_runs_failed");
}

TEST(BruteForceIprc, BadOptionsAreRejected) {
  BruteForceOptions o;
  o.phases = 0;
  EXPECT_THROW(o.Validate(), InputError);
  o = {};
  o.eps_rel = 0.0;
  EXPECT_THROW(o.Validate(), InputError);
  o.eps_rel = -1e-3;
  EXPECT_THROW(o.Validate(), InputError);
  o = {};
  o.settle_periods = 0;
  EXPECT_THROW(o.Validate(), InputError);
  o = {};
  o.threads = -1;
  EXPECT_THROW(o.Validate(), InputError);
}

// The acceptance on sns-hip: central differences, eps = 1e-3, within 1% of each
// component's max |z| at every phase not within 0.5 ms of an event. CI runs 50 phases; set
// NSPRC_VALIDATION_PHASES=250 for the full comparison.
TEST(BruteForceIprc, SnsHipAgreesWithTheAdjointWithinOnePercent) {
  const OnCycle s = CycleOf("sns-hip");
  ASSERT_TRUE(s.cycle.ok());
  const char* env = std::getenv("NSPRC_VALIDATION_PHASES");
  const int phases = env ? std::atoi(env) : 50;
  IprcOptions iprc_options;
  iprc_options.phases = phases;
  const Iprc adjoint = ComputeIprc(*s.model, s.cycle, iprc_options);
  const BruteForceIprc bf = ComputeBruteForceIprc(*s.model, s.cycle, Central(phases, 1e-3));
  EXPECT_EQ(bf.failed, 0) << bf.first_failure;
  const IprcAgreement agreement = CompareIprcs(s.cycle, adjoint, bf, 0.5);
  EXPECT_GT(agreement.phases_compared, phases / 2);
  for (int i = 0; i < s.model->num_states(); ++i) {
    EXPECT_LT(agreement.components[i].max_difference, 0.01) << s.model->spec().states[i].name;
  }
}

}  // namespace
}  // namespace nsprc
