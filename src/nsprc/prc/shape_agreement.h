#pragma once

#include <vector>

#include "nsprc/prc/finite_difference_sensitivity.h"
#include "nsprc/prc/shape_response.h"

namespace nsprc {

// How well the iSRC agrees with the central difference of two simulated cycles, per state
// component, at the iSRC's samples away from events: near an event the two perturbed cycles cross
// it at shifted times and their difference straddles the jump. "Near" is within the event window
// of the event, or of the span it moves over between the perturbed cycles
// (FiniteDifferenceSensitivity::event_spans).
struct ShapeComponentAgreement {
  double max_abs_gamma1 = 0.0;       // over every iSRC sample
  double max_difference = 0.0;       // absolute, at the samples compared
  double relative_difference = 0.0;  // max_difference / max_abs_gamma1 (0 if both are 0)
  // The differences' truncation estimate at those samples, its largest, absolute and on the same
  // scale as relative_difference (0 unless the differences were extrapolated): the check allows
  // that much more.
  double max_truncation = 0.0;
  double relative_truncation = 0.0;
};

struct ShapeAgreement {
  std::vector<ShapeComponentAgreement> components;
  double event_window = 0.0;
  int samples_compared = 0;
  int samples_near_events = 0;  // event sides included
  double worst = 0.0;           // max over components of relative_difference
  int worst_component = -1;     // the component it is at (-1 with none)
};

// The times of the iSRC samples to compare: not an event side, and farther than `event_window`
// from every event (around phase zero too).
std::vector<double> ShapeTimesAwayFromEvents(const LimitCycle& cycle, const ShapeResponse& shape,
                                             double event_window);

// `fd` must have been computed at ShapeTimesAwayFromEvents(cycle, shape, event_window); throws
// std::logic_error if its times differ.
ShapeAgreement CompareShapes(const LimitCycle& cycle, const ShapeResponse& shape,
                             const FiniteDifferenceSensitivity& fd, double event_window);

}  // namespace nsprc
