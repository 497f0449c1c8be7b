#include "nsprc/prc/finite_difference_sensitivity.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "nsprc/model/errors.h"

namespace nsprc {
namespace {

// Where the perturbed cycles start: the middle of the cycle's longest segment that slides along
// nothing, away from every event. Phase zero itself may be a tangency (a sliding exit), which
// the perturbed model's moved surface turns into a grazing start.
Vector StartAwayFromEvents(const LimitCycle& cycle) {
  const Trajectory& tr = cycle.trajectory;
  int best = -1;
  for (int s = 0; s < static_cast<int>(tr.segments.size()); ++s) {
    const Segment& seg = tr.segments[s];
    if (seg.discrete.AnySliding() || seg.end_piece <= seg.first_piece) continue;
    if (best < 0 || seg.t_end - seg.t_begin > tr.segments[best].t_end - tr.segments[best].t_begin) {
      best = s;
    }
  }
  if (best < 0) return cycle.x0;
  Vector x(cycle.x0.size());
  tr.StateAt(best, 0.5 * (tr.segments[best].t_begin + tr.segments[best].t_end), x.data());
  return x;
}

// FiniteDifferenceSensitivity::event_spans: each event's counterpart in a perturbed cycle is
// the nearest one of the same kind on the same surface or wall.
std::vector<std::pair<double, double>> EventSpans(const LimitCycle& cycle,
                                                  const LimitCycle (&sides)[2]) {
  std::vector<std::pair<double, double>> spans;
  for (const Event& e : cycle.trajectory.events) {
    double low = e.t, high = e.t;
    for (const LimitCycle& side : sides) {
      const double scale = cycle.period / side.period;
      double nearest = e.t, distance = INFINITY;  // none found: the event itself
      for (const Event& f : side.trajectory.events) {
        if (f.kind != e.kind || f.index != e.index) continue;
        // Around the cycle: an event moved across phase zero is a period away in t.
        for (const double shift : {-cycle.period, 0.0, cycle.period}) {
          const double t = f.t * scale + shift;
          if (std::abs(t - e.t) < distance) {
            distance = std::abs(t - e.t);
            nearest = t;
          }
        }
      }
      low = std::min(low, nearest);
      high = std::max(high, nearest);
    }
    spans.emplace_back(low, high);
  }
  return spans;
}

// The differences at one absolute step, central or one-sided as asked; `step_name` names it in
// messages ("h", "h/2").
FiniteDifferenceSensitivity DifferencesAtStep(const HybridModel& model, const LimitCycle& cycle,
                                              int parameter, const std::vector<double>& times,
                                              const CycleOptions& options, double step,
                                              bool one_sided, const std::string& step_name) {
  const std::string& name = model.spec().parameters.at(parameter).name;
  const double p = model.parameters()[parameter];
  // The cycle's phase zero may lie on a wall the parameter moves (phase zero at a liftoff): the
  // perturbed cycles start on the moved wall, not behind it.
  const auto OnPerturbedWalls = [](const HybridModel& m, Vector x) {
    const DiscreteState d = m.DiscreteAt(x);
    Vector grad(m.num_states());
    for (int j = 0; j < m.num_walls(); ++j) {
      const double c = m.Wall(j, d, x.data());
      if (c >= 0) continue;
      m.WallGradient(j, d, x.data(), grad.data());
      if (grad.squaredNorm() > 0) x -= (c / grad.squaredNorm()) * grad;  // affine: exact
    }
    return x;
  };
  FiniteDifferenceSensitivity result;
  result.parameter = parameter;
  result.step = step;
  result.one_sided = one_sided;
  result.times = times;
  LimitCycle sides[2];
  if (result.one_sided) sides[1] = cycle;
  for (int side = 0; side < (result.one_sided ? 1 : 2); ++side) {
    const std::unique_ptr<HybridModel> perturbed = model.Clone();
    perturbed->SetParameter(name, p + (side == 0 ? result.step : -result.step));
    sides[side] =
        FindLimitCycle(*perturbed, OnPerturbedWalls(*perturbed, StartAwayFromEvents(cycle)), options);
    if (!sides[side].ok()) {
      result.status = sides[side].status;
      result.message = name + (side == 0 ? " + " : " - ") + step_name + ": " + sides[side].message;
      return result;
    }
  }
  const double h2 = (result.one_sided ? 1.0 : 2.0) * result.step;
  result.dT_dp = (sides[0].period - sides[1].period) / h2;
  const int n = model.num_states();
  const Accuracy& accuracy = options.simulation.accuracy;
  // A period's integration error in units of one step's tolerance, as a return is allowed.
  const double period_error_factor = accuracy.ReturnTolerance() / accuracy.rtol;
  const std::vector<double> atol = StateAbsoluteTolerances(model.spec(), accuracy);
  result.dT_dp_resolution = accuracy.rtol * cycle.period / result.step;
  result.gamma1_resolution = Vector::Zero(n);
  for (const Vector& x : cycle.trajectory.states) {
    for (int i = 0; i < n; ++i) {
      result.gamma1_resolution[i] =
          std::max(result.gamma1_resolution[i],
                   period_error_factor * (accuracy.rtol * std::abs(x[i]) + atol[i]) / result.step);
    }
  }
  result.event_spans = EventSpans(cycle, sides);
  Vector plus(n), minus(n);
  for (double t : times) {
    sides[0].trajectory.dense.Evaluate(t * sides[0].period / cycle.period, plus.data());
    sides[1].trajectory.dense.Evaluate(t * sides[1].period / cycle.period, minus.data());
    result.gamma1.push_back((plus - minus) / h2);
  }
  return result;
}

}  // namespace

FiniteDifferenceSensitivity FiniteDifferenceSensitivityOf(const HybridModel& model,
                                                          const LimitCycle& cycle, int parameter,
                                                          const std::vector<double>& times,
                                                          const CycleOptions& options,
                                                          double relative_step) {
  if (!cycle.ok()) throw std::logic_error("FiniteDifferenceSensitivityOf needs a stable cycle");
  if (!(relative_step > 0.0 && relative_step < 1.0)) {
    throw InputError("the finite-difference step must be in (0, 1), got " +
                     std::to_string(relative_step));
  }
  const double p = model.parameters()[parameter];
  const double step = p != 0.0 ? relative_step * std::abs(p) : relative_step;
  // At the edge of its domain (e = 0 of a nonnegative restitution) p - h is no model: the
  // difference is one-sided there, from the unperturbed cycle.
  const ParameterDomain domain = model.spec().parameters.at(parameter).domain;
  const double below = p - step;
  const bool one_sided = (domain == ParameterDomain::kPositive && !(below > 0)) ||
                         (domain == ParameterDomain::kNonNegative && !(below >= 0));
  return DifferencesAtStep(model, cycle, parameter, times, options, step, one_sided, "h");
}

FiniteDifferenceSensitivity ExtrapolatedFromHalfStep(const HybridModel& model,
                                                     const LimitCycle& cycle,
                                                     const FiniteDifferenceSensitivity& at_h,
                                                     const CycleOptions& options) {
  if (!cycle.ok() || !at_h.ok() || at_h.extrapolated) {
    throw std::logic_error("ExtrapolatedFromHalfStep needs a stable cycle and differences at h");
  }
  // The same sidedness as at h: Richardson's weights assume one order of truncation error.
  const FiniteDifferenceSensitivity at_half_h =
      DifferencesAtStep(model, cycle, at_h.parameter, at_h.times, options, 0.5 * at_h.step,
                        at_h.one_sided, "h/2");
  if (!at_half_h.ok()) return at_half_h;
  return RichardsonExtrapolation(at_h, at_half_h);
}

FiniteDifferenceSensitivity RichardsonExtrapolation(const FiniteDifferenceSensitivity& at_h,
                                                    const FiniteDifferenceSensitivity& at_half_h) {
  if (at_h.parameter != at_half_h.parameter || at_h.one_sided != at_half_h.one_sided ||
      at_h.times != at_half_h.times || at_h.gamma1.size() != at_half_h.gamma1.size() ||
      at_h.gamma1_resolution.size() != at_half_h.gamma1_resolution.size() ||
      !(std::abs(at_half_h.step - 0.5 * at_h.step) <= 1e-12 * at_h.step)) {
    throw std::logic_error("RichardsonExtrapolation needs one parameter's differences at h, h/2");
  }
  // The error is c h^k + O(h^(k+1)), k = 2 central and 1 one-sided: (2^k D(h/2) - D(h)) / (2^k - 1)
  // cancels c h^k. Integration error adds up with the weights' magnitudes.
  const double fine = at_h.one_sided ? 2.0 : 4.0 / 3.0, coarse = fine - 1.0;
  FiniteDifferenceSensitivity result = at_h;
  result.extrapolated = true;
  result.dT_dp = fine * at_half_h.dT_dp - coarse * at_h.dT_dp;
  result.dT_dp_resolution = fine * at_half_h.dT_dp_resolution + coarse * at_h.dT_dp_resolution;
  result.dT_dp_truncation = std::abs(at_h.dT_dp - at_half_h.dT_dp);
  result.gamma1_resolution =
      fine * at_half_h.gamma1_resolution + coarse * at_h.gamma1_resolution;
  result.gamma1_truncation.clear();
  for (size_t k = 0; k < at_h.gamma1.size(); ++k) {
    result.gamma1[k] = fine * at_half_h.gamma1[k] - coarse * at_h.gamma1[k];
    result.gamma1_truncation.push_back((at_h.gamma1[k] - at_half_h.gamma1[k]).cwiseAbs());
  }
  return result;
}

}  // namespace nsprc
