// OncePerPeriodEvents: the cycle's events that happen once per period, and the largest non-trivial
// Floquet multiplier.

#include "nsprc/prc/once_per_period_events.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace nsprc {
namespace {

Event MakeEvent(EventKind kind, int index, int direction) {
  Event e;
  e.kind = kind;
  e.index = index;
  e.direction = direction;
  return e;
}

TEST(OncePerPeriodEvents, OnlyEventsThatHappenOncePerPeriod) {
  const Event up = MakeEvent(EventKind::kCrossing, 0, +1);
  const Event down = MakeEvent(EventKind::kCrossing, 0, -1);
  const Event other_surface = MakeEvent(EventKind::kCrossing, 1, +1);
  const Event landing = MakeEvent(EventKind::kLanding, 0, -1);
  const Event liftoff = MakeEvent(EventKind::kLiftoff, 0, +1);
  // Surface 1 is crossed upward twice per period: which crossing a run's one is, is ambiguous.
  const OncePerPeriodEvents events({up, other_surface, landing, liftoff, other_surface, down});
  EXPECT_EQ(events.size(), 4);
  EXPECT_EQ(events.Find(up), 0);
  EXPECT_EQ(events.Find(landing), 1);
  EXPECT_EQ(events.Find(liftoff), 2);
  EXPECT_EQ(events.Find(down), 3);
  EXPECT_EQ(events.Find(other_surface), -1);
  EXPECT_EQ(events.Find(MakeEvent(EventKind::kLanding, 1, -1)), -1);  // another wall
}

TEST(OncePerPeriodEvents, LargestNontrivialMultiplierSkipsTheTrivialOne) {
  LimitCycle cycle;
  cycle.multipliers = {{1.0, 1e-9}, {-0.3, 0.4}, {0.1, 0.0}};
  cycle.trivial_multiplier = cycle.multipliers[0];
  EXPECT_DOUBLE_EQ(cycle.LargestNontrivialMultiplier(), 0.5);
  // A weakly stable cycle: the trivial multiplier need not be the largest.
  cycle.multipliers = {{0.999, 0.0}, {0.99, 0.0}};
  cycle.trivial_multiplier = cycle.multipliers[1];
  EXPECT_DOUBLE_EQ(cycle.LargestNontrivialMultiplier(), 0.999);
  cycle.multipliers = {{1.0, 0.0}};
  cycle.trivial_multiplier = cycle.multipliers[0];
  EXPECT_TRUE(std::isnan(cycle.LargestNontrivialMultiplier()));
}

}  // namespace
}  // namespace nsprc
