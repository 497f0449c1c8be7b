#include "nsprc/prc/shift_settling.h"

#include <cmath>

namespace nsprc {

ShiftSettling::ShiftSettling(int events, double decay, double tolerance)
    : last_(events),
      error_per_change_(decay >= 0 && decay < 1 ? decay / (1 - decay) : kUnknown),
      tolerance_(tolerance) {}

bool ShiftSettling::Add(int event, int occurrence, double shift) {
  if (settled_) return true;
  Reading& last = last_[event];
  const bool paired = last.occurrence >= 0 && last.occurrence == occurrence - 1;
  const double change = std::abs(shift - last.shift);
  last = {occurrence, shift};
  value_ = shift;
  if (!paired) {
    predicted_error_ = kUnknown;
    return false;
  }
  // 0 x infinity (a change of exactly 0 at rho >= 1) is not a settled shift.
  predicted_error_ = change == 0 && error_per_change_ == kUnknown ? kUnknown
                                                                  : error_per_change_ * change;
  const bool within = predicted_error_ <= tolerance_;
  settled_ = within && previous_within_ && std::abs(shift - previous_shift_) <= tolerance_;
  previous_within_ = within;
  previous_shift_ = shift;
  return settled_;
}

}  // namespace nsprc
