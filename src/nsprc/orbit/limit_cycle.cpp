#include "nsprc/orbit/limit_cycle.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/orbit/coincident_events.h"
#include "nsprc/orbit/cycle_clearances.h"
#include "nsprc/orbit/cycle_measures.h"
#include "nsprc/orbit/newton_shooting.h"
#include "nsprc/sim/hybrid_integrator.h"

namespace nsprc {
namespace {

using Clock = std::chrono::steady_clock;

std::string PhaseReferenceName(const ModelSpec& spec) {
  const PhaseReference& ref = spec.phase_reference;
  if (ref.liftoff_wall >= 0) return "liftoff from '" + spec.walls[ref.liftoff_wall].name + "'";
  return "'" + spec.surfaces[ref.surface].name + "' crossed " +
         (ref.direction > 0 ? "upward" : "downward");
}

struct SectionReturn {
  double t;
  Vector x;
  DiscreteState discrete;
};

}  // namespace

const char* ToString(CycleStatus status) {
  switch (status) {
    case CycleStatus::kOk:
      return "ok";
    case CycleStatus::kNoOscillation:
      return "no_oscillation";
    case CycleStatus::kNotConverged:
      return "not_converged";
    case CycleStatus::kConvergedToEquilibrium:
      return "converged_to_equilibrium";
    case CycleStatus::kUnstable:
      return "unstable";
    case CycleStatus::kNearGrazing:
      return "near_grazing";
    case CycleStatus::kSimulationFailed:
      return "simulation_failed";
    case CycleStatus::kLinearFlowFailed:
      return "linear_flow_failed";
  }
  return "?";
}

bool LimitCycle::SlidesAlongASurface() const {
  for (const Segment& s : trajectory.segments) {
    if (s.discrete.SlidingOnSurface()) return true;
  }
  return false;
}

double LimitCycle::LargestNontrivialMultiplier() const {
  // Sorted by decreasing modulus: the first that is not the trivial one.
  const auto trivial = std::find(multipliers.begin(), multipliers.end(), trivial_multiplier);
  for (auto it = multipliers.begin(); it != multipliers.end(); ++it) {
    if (it != trivial) return std::abs(*it);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void LimitCycle::AddWorkOf(const LimitCycle& earlier) {
  transient_periods += earlier.transient_periods;
  transient_time += earlier.transient_time;
  newton_iterations += earlier.newton_iterations;
  counters += earlier.counters;
  seconds += earlier.seconds;
}

const Clearance* LimitCycle::NearGrazing() const {
  const Clearance* worst = nullptr;
  for (const Clearance& c : clearances) {
    if (c.near_grazing() && (!worst || c.distance * worst->threshold < worst->distance * c.threshold)) {
      worst = &c;
    }
  }
  return worst;
}

void CycleOptions::Validate() const {
  simulation.Validate();
  if (!std::isfinite(transient_tolerance) || !(transient_tolerance > 0)) {
    throw InputError("transient_tolerance must be positive");
  }
  if (max_transient_periods < 1) throw InputError("max_transient_periods must be at least 1");
  if (!std::isfinite(max_quiet_time_factor) || !(max_quiet_time_factor > 0)) {
    throw InputError("max_quiet_time_factor must be positive");
  }
  if (max_newton_iterations < 1) throw InputError("max_newton_iterations must be at least 1");
  if (!std::isfinite(near_cycle_period) || near_cycle_period < 0) {
    throw InputError("near_cycle_period must be finite and not negative");
  }
}

SimulationResult IntegrateOnePeriod(const HybridModel& model, const Vector& x0,
                                    const DiscreteState& discrete0, double max_time,
                                    const SimulationOptions& options, MonodromyStream* stream) {
  HybridIntegrator integrator(model, options);
  bool returned = false;
  SimulationResult result;
  try {
    integrator.Start(0.0, x0, discrete0, max_time);
    while (!returned && integrator.Advance(max_time) == HybridIntegrator::Progress::kEvent) {
      const auto& events = integrator.trajectory().events;
      for (size_t i = events.size() - integrator.new_events(); i < events.size(); ++i) {
        returned |= IsPhaseReference(model.spec(), events[i]);
      }
      if (stream && !returned) stream->Recorded(integrator.trajectory());
    }
    result = integrator.TakeResult(0.0);
    if (result.ok() && !returned) {
      result.status = SimulationStatus::kTooManySteps;
      result.message = "no return to the phase section within " +
                       WithUnit(FormatNumber(max_time), model.spec().time_unit);
    }
  } catch (...) {
    if (stream) stream->Stop();  // it reads the recording, which goes with the integrator
    throw;
  }
  return result;
}

namespace {

// Newton shooting converges from this far (relative distance from the cycle, estimated from
// the returns' contraction) once only slow modes are left.
constexpr double kNewtonReach = 1e-2;

// Whether the last returns contract slowly and steadily: the fast modes have died and what is
// left is nearly linear, where Newton closes the cycle in a few steps and the returns would take
// hundreds of periods (weakly coupled oscillators, whose relative phases relax slowly).
bool SlowAndSteady(const std::vector<SectionReturn>& returns, size_t first, const Vector& weights) {
  const size_t k = returns.size();
  if (k < first + 4) return false;
  double d[3];  // d[0]: the latest distance between successive returns
  for (int i = 0; i < 3; ++i) {
    d[i] = RelativeDistance(returns[k - 1 - i].x, returns[k - 2 - i].x, weights);
  }
  if (!(d[0] < d[1] && d[1] < d[2] && d[0] > 0.3 * d[1] && d[1] > 0.3 * d[2])) return false;
  // Returns contracting by rho per period are d rho / (1 - rho) from the cycle.
  const double rho = d[0] / d[1];
  return d[0] * rho / (1 - rho) < kNewtonReach;
}

// Below this contraction per period the returns are taken at their word: the next would agree
// with the last to d rho.
constexpr double kFastContraction = 0.1;

// Whether the last returns contract so fast that the next one would agree with the last to the
// tolerance: the coarse pass can stop one return early (a strongly contracting cycle, sns-hip's
// multipliers are 0.003, is at the coarse accuracy's floor by then).
bool NextWouldAgree(const std::vector<SectionReturn>& returns, size_t first, const Vector& weights,
                    double tolerance) {
  const size_t k = returns.size();
  if (k < first + 3) return false;
  const double d0 = RelativeDistance(returns[k - 1].x, returns[k - 2].x, weights);
  const double d1 = RelativeDistance(returns[k - 2].x, returns[k - 3].x, weights);
  if (!(d1 > 0)) return false;
  const double rho = d0 / d1;
  return rho < kFastContraction && d0 * rho < tolerance;
}

LimitCycle FindLimitCycleFrom(const HybridModel& model, const Vector& x0,
                              const CycleOptions& options, bool newton_early);

}  // namespace

LimitCycle FindLimitCycle(const HybridModel& model, const Vector& x0, const CycleOptions& options) {
  options.Validate();
  return FindLimitCycleFrom(model, x0, options, /*newton_early=*/true);
}

namespace {

LimitCycle FindLimitCycleFrom(const HybridModel& model, const Vector& x0,
                              const CycleOptions& options, bool newton_early) {
  const auto clock_start = Clock::now();
  const ModelSpec& spec = model.spec();
  LimitCycle cycle;
  const Accuracy& accuracy = options.simulation.accuracy;
  const Vector weights = StateWeights(model, accuracy);
  auto finish = [&](CycleStatus status, std::string message) {
    cycle.status = status;
    cycle.message = std::move(message);
    cycle.seconds = std::chrono::duration<double>(Clock::now() - clock_start).count();
    return std::move(cycle);  // the last use: a copy of its trajectory would cost a period
  };

  // 1. Transient: run until successive returns to the section agree, first at a coarse accuracy
  // (it only has to approach the cycle), then for one more return at the requested accuracy,
  // compared with the last coarse one.
  const double time_scale = spec.default_t_end > 0 ? spec.default_t_end : 100.0;
  const double quiet_limit = options.max_quiet_time_factor * time_scale;
  std::vector<SectionReturn> returns;
  bool coarse_failed = false;
  bool handed_over_early = false;
  const bool near = newton_early && options.near_cycle_period > 0;
  for (const bool coarse : {true, false}) {
    // Near the cycle, Newton starts from the coarse pass's last return.
    if (!coarse && near && !coarse_failed) break;
    SimulationOptions transient_options = options.simulation;
    transient_options.recording = Recording::kEvents;
    if (coarse) transient_options.accuracy = transient_options.accuracy.Coarse();
    HybridIntegrator transient(model, transient_options);
    if (coarse || coarse_failed) {
      transient.Start(0.0, x0, quiet_limit);
    } else {
      transient.Start(returns.back().t, returns.back().x, returns.back().discrete, quiet_limit);
    }
    const size_t first_return = returns.size();
    const size_t needed = near ? 1 : coarse || coarse_failed ? 3 : 1;
    bool settled = false;
    while (!settled) {
      const double last = returns.empty() ? 0.0 : returns.back().t;
      const auto progress = transient.Advance(last + quiet_limit);
      if (coarse && progress != HybridIntegrator::Progress::kEvent) {
        // The coarse pass is only a shortcut: if it fails, the transient runs again, accurately.
        coarse_failed = true;
        returns.clear();
        break;
      }
      if (progress == HybridIntegrator::Progress::kFailed) {
        cycle.counters += transient.counters();
        return finish(CycleStatus::kSimulationFailed, "transient: " + transient.message());
      }
      if (progress == HybridIntegrator::Progress::kReached) {
        cycle.counters += transient.counters();
        std::ostringstream s;
        const std::string unit = UnitSuffix(spec.time_unit);
        s << "no phase-reference event (" << PhaseReferenceName(spec) << ") for " << quiet_limit
          << unit << " after t = " << last
          << ": the model settles to a fixed point or wanders off without oscillating";
        // Still switching in the window's second half, it may oscillate without ever crossing
        // its phase reference that way.
        const auto& seen = transient.trajectory().events;
        const auto others = std::count_if(seen.begin(), seen.end(), [&](const Event& e) {
          return e.t > last + 0.5 * quiet_limit;
        });
        if (others > 0) {
          s << ", or oscillates without crossing its phase reference that way (" << others
            << " other events in the last " << 0.5 * quiet_limit << unit
            << ": check [phase], a surface it crosses in the direction it crosses it)";
        }
        return finish(CycleStatus::kNoOscillation, s.str());
      }
      const auto& events = transient.trajectory().events;
      for (size_t i = events.size() - transient.new_events(); i < events.size() && !settled; ++i) {
        if (!IsPhaseReference(spec, events[i])) continue;
        // The state after every event of that instant (another instance's reset may follow),
        // as a period's return ends.
        size_t instant_end = i;
        while (instant_end + 1 < events.size() && events[instant_end + 1].t == events[i].t) {
          ++instant_end;
        }
        returns.push_back({events[i].t, events[instant_end].x, events[instant_end].after});
        const size_t k = returns.size();
        // From a start near the cycle the one return must come after most of a period: one just
        // after the start (not on the section) leaves the fast modes as they were.
        const bool enough = k - first_return >= needed &&
                            !(near && k == 1 && returns[0].t < 0.5 * options.near_cycle_period);
        const bool close = enough && k >= 2 &&
                           RelativeDistance(returns[k - 1].x, returns[k - 2].x, weights) <
                               options.transient_tolerance;
        const bool slow = coarse && newton_early && SlowAndSteady(returns, first_return, weights);
        // The prediction stands for the next return, which must be within the budget.
        const bool fast = enough && coarse && newton_early && !close &&
                          static_cast<int>(k) <= options.max_transient_periods &&
                          NextWouldAgree(returns, first_return, weights, options.transient_tolerance);
        // Near the cycle Newton always starts early (from a coarse return, or from the first
        // accurate ones if the coarse pass failed): the transient goes on if it does not close.
        if (coarse || coarse_failed) handed_over_early = near || ((slow || fast) && !close);
        // Handed over early, the accurate pass only has to bring one return to full accuracy.
        settled = enough && (close || slow || fast || near || (!coarse && handed_over_early));
        if (!settled && static_cast<int>(k) > options.max_transient_periods) {
          cycle.counters += transient.counters();
          std::ostringstream s;
          s << "the transient did not settle within " << options.max_transient_periods
            << " periods (returns to the section still differ by "
            << RelativeDistance(returns[k - 1].x, returns[k - 2].x, weights)
            << ", relative to the state)";
          return finish(CycleStatus::kNotConverged, s.str());
        }
      }
    }
    cycle.counters += transient.counters();
  }
  cycle.transient_time = returns.back().t;
  // Periods between returns; from a start near the cycle, the way to its one return counts too.
  cycle.transient_periods = static_cast<int>(returns.size()) - (returns.size() == 1 ? 0 : 1);
  // From the start near a cycle there is one return (the start itself need not be on the section).
  const double period_guess = returns.size() >= 2
                                  ? returns.back().t - returns[returns.size() - 2].t
                                  : std::max(returns.back().t, options.near_cycle_period);

  // 2. Newton shooting on the section.
  Shooting shot = Shoot(model, returns.back().x, returns.back().discrete, period_guess, options,
                        weights, /*rough_start=*/near && !coarse_failed, cycle.counters);
  if (shot.failure != CycleStatus::kOk) {
    cycle.newton_iterations = shot.iterations;
    return finish(shot.failure, shot.message);
  }
  Vector x = std::move(shot.x);
  DiscreteState d = std::move(shot.d);
  SimulationResult one = std::move(shot.one);
  const bool shrunk = shot.shrunk;
  const double residual = shot.residual;
  cycle.newton_iterations = shot.iterations;
  if (!shrunk) {
    cycle.monodromy = std::move(shot.monodromy);
    cycle.propagators = std::move(shot.propagators);
  }

  // 3. What was computed, kept whatever the status.
  cycle.x0 = x;
  cycle.discrete0 = d;
  cycle.period = one.trajectory.events.back().t;
  cycle.closure_residual = RelativeDistance(one.trajectory.events.back().x, x, weights);
  cycle.extent = Extent(one.trajectory, x, weights);
  cycle.trajectory = std::move(one.trajectory);
  if (shrunk) {
    std::ostringstream s;
    s << "the returns to the phase section shrink to a point near x = (" << x.transpose()
      << "): over one return the state moves by at most " << cycle.extent
      << " (relative), below " << accuracy.StallTolerance()
      << "; the transient converged to an equilibrium, and any cycle it circled is unstable (or "
         "the cycle is too small for the tolerances: give its states an atol far below its size, "
         "in the model file or per state in the atol option)";
    cycle.period = 0.0;  // no number that could be mistaken for a period
    return finish(CycleStatus::kConvergedToEquilibrium, s.str());
  }

  // 4. The Floquet multipliers. The Magnus sweep steps along the integrator's steps, which
  // resolve the state; where the state moves slowly round a cycle that contracts fast and with
  // shear, they can be too long for the linear flow (Stuart-Landau with w - b = 0.1: its trivial
  // multiplier off by 1e-4, with the cycle closed to 1e-12). Off by more than a tenth of the
  // tolerance, the monodromy is integrated by CVODES to the accuracy as well, and taken if its
  // trivial multiplier is ten times closer to 1; the adjoint then integrates too (no propagators).
  const auto set_multipliers = [&](Multipliers mu) {
    cycle.trivial_multiplier = *Trivial(mu);
    cycle.trivial_multiplier_error = std::abs(cycle.trivial_multiplier - 1.0);
    cycle.multipliers = std::move(mu);
  };
  set_multipliers(SortedMultipliers(cycle.monodromy));
  if (cycle.trivial_multiplier_error > 0.1 * accuracy.InvariantTolerance()) {
    MonodromyResult integrated = MonodromyByLinearFlow(model, cycle.trajectory, accuracy);
    Multipliers mu = integrated.ok() ? SortedMultipliers(integrated.matrix) : Multipliers();
    if (!mu.empty() && std::abs(*Trivial(mu) - 1.0) < 0.1 * cycle.trivial_multiplier_error) {
      cycle.swept_trivial_multiplier_error = cycle.trivial_multiplier_error;
      cycle.monodromy = std::move(integrated.matrix);
      cycle.propagators = nullptr;
      set_multipliers(std::move(mu));
    }
  }
  const auto trivial = std::find(cycle.multipliers.begin(), cycle.multipliers.end(),
                                 cycle.trivial_multiplier);
  cycle.clearances = FindClearances(model, accuracy, cycle.trajectory);
  cycle.coincident_events = CoincidentEvents(model, accuracy, cycle.trajectory);

  // 5. The tests a cycle must pass, in the order of what they rule out.
  if (!(residual < accuracy.ReturnTolerance()) && handed_over_early) {
    // Newton did not close it from where the transient was handed over: the transient goes on
    // from its last return, to the full tolerance. The work of both counts.
    cycle.seconds = std::chrono::duration<double>(Clock::now() - clock_start).count();
    LimitCycle rest =
        FindLimitCycleFrom(model, returns.back().x, options, /*newton_early=*/false);
    rest.AddWorkOf(cycle);
    return rest;
  }
  if (!(residual < accuracy.ReturnTolerance())) {
    std::ostringstream s;
    s << "Newton shooting stopped after " << cycle.newton_iterations
      << " steps with a closure residual of " << residual << ", above the tolerance "
      << accuracy.ReturnTolerance();
    return finish(CycleStatus::kNotConverged, s.str());
  }
  const double invariant = accuracy.InvariantTolerance();
  if (!(cycle.trivial_multiplier_error <= invariant)) {
    std::ostringstream s;
    s << "no Floquet multiplier is 1 to " << invariant << ": the nearest, " << *trivial
      << ", is off by " << cycle.trivial_multiplier_error << " (the orbit is not a periodic orbit "
      << "of the flow to the requested accuracy)";
    return finish(CycleStatus::kNotConverged, s.str());
  }
  for (auto it = cycle.multipliers.begin(); it != cycle.multipliers.end(); ++it) {
    if (it != trivial && std::abs(*it) >= 1.0 - invariant) {
      std::ostringstream s;
      s << "the cycle is not stable: Floquet multiplier " << *it << " has modulus "
        << std::abs(*it) << (std::abs(*it) >= 1.0 ? " >= 1" : ", within the tolerance of 1");
      return finish(CycleStatus::kUnstable, s.str());
    }
  }
  if (const Clearance* c = cycle.NearGrazing()) {
    std::ostringstream s;
    const std::string what = c->kind == Clearance::Kind::kSurface
                                 ? "surface '" + spec.surfaces[c->index].name + "'"
                                 : "hard wall '" + spec.walls[c->index].name + "'";
    if (c->beyond > c->threshold) {
      // The recorded path went through it and back between two steps' ends.
      s << "the cycle crosses " << what << " and back within one integration step near t = "
        << c->t << " (" << c->beyond << " beyond it), which the event location cannot see: "
        << "tighten --rtol and --atol so that the crossings are located";
    } else {
      s << "the cycle comes within " << c->distance << " of " << what << " at t = " << c->t
        << " without crossing it, below what the integration resolves (" << c->threshold
        << "): the iPRC is ill-defined where the cycle nearly grazes it";
    }
    return finish(CycleStatus::kNearGrazing, s.str());
  }
  return finish(CycleStatus::kOk, "");
}

}  // namespace

}  // namespace nsprc
