#pragma once

#include <limits>
#include <vector>

namespace nsprc {

// When a perturbed run's phase shift has settled, from the shifts read at the events the cycle
// passes once per period (OncePerPeriodEvents; see PhaseShiftMeter).
//
// A reading at occurrence k of an event, with that event's reading at occurrence k - 1 one period
// earlier, shows how much the shift still changes per period: d. The perturbation decays by at
// most rho per period (the largest non-trivial Floquet multiplier), so the error left in the
// reading is about rho |d| / (1 - rho). One reading can mislead: in the first period the
// perturbation still holds the modes that vanish within one period, and their share can cancel
// the slow modes' in d. So the shift counts as settled at the first reading whose predicted
// error is within the tolerance and that agrees, to the tolerance, with the previous paired
// reading (another event's, weighted differently by the modes), whose error was predicted within
// the tolerance as well.
class ShiftSettling {
 public:
  static constexpr double kUnknown = std::numeric_limits<double>::infinity();

  // `events`: how many once-per-period events there are; `decay`: rho, in [0, 1) for a stable
  // cycle (at or above 1 nothing settles); `tolerance`: in time units.
  ShiftSettling(int events, double decay, double tolerance);

  // The shift read at occurrence `occurrence` (counted from the start of the run, 0 first) of
  // event `event`. Returns settled().
  bool Add(int event, int occurrence, double shift);

  bool settled() const { return settled_; }
  // The latest reading (NaN before the first one).
  double value() const { return value_; }
  // The predicted error of value(): kUnknown when the latest reading has no reading one period
  // before it.
  double predicted_error() const { return predicted_error_; }

 private:
  struct Reading {
    int occurrence = -1;
    double shift = 0.0;
  };

  std::vector<Reading> last_;  // per event
  double error_per_change_;    // rho / (1 - rho)
  double tolerance_;
  double value_ = std::numeric_limits<double>::quiet_NaN();
  double predicted_error_ = kUnknown;
  // The previous paired reading, if its predicted error was within the tolerance.
  bool previous_within_ = false;
  double previous_shift_ = 0.0;
  bool settled_ = false;
};

}  // namespace nsprc
