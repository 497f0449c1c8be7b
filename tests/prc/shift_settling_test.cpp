// ShiftSettling: when a perturbed run's phase shift counts as settled, from readings at the
// once-per-period events, on made-up sequences whose remaining error is known.

#include "nsprc/prc/shift_settling.h"

#include <gtest/gtest.h>

#include <cmath>

namespace nsprc {
namespace {

constexpr double kTolerance = 1e-6;

// A run that passes two events per period, each reading the shift with an error that decays by
// `decay` per period: event 0 sees error e0 * decay^k, event 1 sees e1 * decay^k.
struct GeometricRun {
  double shift, e0, e1, decay;
  double Reading(int event, int k) const {
    return shift + (event == 0 ? e0 : e1) * std::pow(decay, k);
  }
};

// Feeds readings until settled; returns the number of readings taken (0: never settled).
int ReadUntilSettled(ShiftSettling& settling, const GeometricRun& run, int periods) {
  int readings = 0;
  for (int k = 0; k < periods; ++k) {
    for (int e = 0; e < 2; ++e) {
      ++readings;
      if (settling.Add(e, k, run.Reading(e, k))) return readings;
    }
  }
  return 0;
}

TEST(ShiftSettling, SettlesOnceThePredictedErrorIsWithinTheTolerance) {
  const GeometricRun run{0.3, 0.1, -0.05, 1e-3};
  ShiftSettling settling(2, run.decay, kTolerance);
  const int readings = ReadUntilSettled(settling, run, 10);
  // Period 1: changes 0.1 and 0.05 predict 1e-4 and 5e-5, too much; period 2 predicts 1e-7 and
  // 5e-8, agreeing to 1.5e-7: the second reading of period 2 settles it.
  EXPECT_EQ(readings, 6);
  EXPECT_TRUE(settling.settled());
  EXPECT_LE(std::abs(settling.value() - run.shift), kTolerance);
  EXPECT_NEAR(settling.predicted_error(), 1e-3 / (1 - 1e-3) * (5e-5 - 5e-8), 1e-17);
}

// The old rule (successive returns agree to the tolerance) needed readings a period apart that
// agree; knowing the decay, a change well above the tolerance can already settle the shift.
TEST(ShiftSettling, AChangeAboveTheToleranceSettlesWhenTheDecayIsFast) {
  const GeometricRun run{1.0, 1e-2, 2e-2, 1e-5};
  ShiftSettling settling(2, run.decay, kTolerance);
  EXPECT_EQ(ReadUntilSettled(settling, run, 10), 4);  // period 1: changes 1e-2 and 2e-2
  EXPECT_LE(std::abs(settling.value() - run.shift), kTolerance);
}

// In its first period a run can read a shift that the modes vanishing within one period happen
// to cancel: event 0's change is then tiny while its error is not. The next reading, of an
// event weighted otherwise, disagrees, and the shift is not taken.
TEST(ShiftSettling, ACancellationAtOneEventDoesNotSettleTheShift) {
  const double shift = 0.2, decay = 1e-2;
  ShiftSettling settling(2, decay, kTolerance);
  EXPECT_FALSE(settling.Add(0, 0, shift + 1e-3));       // fast and slow modes: 1e-3 together
  EXPECT_FALSE(settling.Add(1, 0, shift + 0.1));
  EXPECT_FALSE(settling.Add(0, 1, shift + 1e-3 + 1e-8));  // slow mode only, 1e-3: change 1e-8
  EXPECT_LT(settling.predicted_error(), kTolerance);      // event 0 alone would be fooled
  EXPECT_FALSE(settling.Add(1, 1, shift + 1e-3));         // change 0.099: not within
  EXPECT_FALSE(settling.Add(0, 2, shift + 1e-5));         // change 1e-3: 1e-5 left, not within
  EXPECT_FALSE(settling.Add(1, 2, shift + 1e-5));
  EXPECT_FALSE(settling.Add(0, 3, shift + 1e-7));         // within, the previous one was not
  EXPECT_TRUE(settling.Add(1, 3, shift + 1e-7));
  EXPECT_NEAR(settling.value(), shift, kTolerance);
}

TEST(ShiftSettling, ReadingsPairOnlyWithTheSameEventOnePeriodEarlier) {
  ShiftSettling settling(2, 0.0, kTolerance);
  EXPECT_FALSE(settling.Add(0, 0, 1.0));
  EXPECT_FALSE(settling.Add(1, 1, 1.0));  // event 1's first reading: no pair
  EXPECT_EQ(settling.predicted_error(), ShiftSettling::kUnknown);
  EXPECT_FALSE(settling.Add(0, 2, 1.0));  // two periods after the last: no pair
  EXPECT_EQ(settling.predicted_error(), ShiftSettling::kUnknown);
  EXPECT_FALSE(settling.Add(0, 3, 1.0));  // paired, but the previous reading was not
  EXPECT_EQ(settling.predicted_error(), 0.0);
  EXPECT_TRUE(settling.Add(1, 2, 1.0));   // paired with event 1's reading at 1
}

TEST(ShiftSettling, NothingSettlesWithoutDecay) {
  ShiftSettling settling(1, 1.0, kTolerance);
  for (int k = 0; k < 20; ++k) EXPECT_FALSE(settling.Add(0, k, 0.5)) << k;
  EXPECT_EQ(settling.predicted_error(), ShiftSettling::kUnknown);
  EXPECT_EQ(settling.value(), 0.5);  // still reported
}

TEST(ShiftSettling, OneEventSettlesOnTwoPairedReadings) {
  ShiftSettling settling(1, 0.5, kTolerance);
  EXPECT_FALSE(settling.Add(0, 0, 1.0 + 1e-6));
  EXPECT_FALSE(settling.Add(0, 1, 1.0 + 5e-7));  // change 5e-7: 5e-7 left, within
  EXPECT_TRUE(settling.Add(0, 2, 1.0 + 2.5e-7));
}

}  // namespace
}  // namespace nsprc
