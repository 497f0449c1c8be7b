#include "nsprc/sim/simulate.h"

#include <chrono>
#include <cmath>

#include "nsprc/model/errors.h"
#include "nsprc/sim/hybrid_integrator.h"

namespace nsprc {

const char* ToString(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::kOk: return "ok";
    case SimulationStatus::kGrazing: return "grazing";
    case SimulationStatus::kSurfaceSliding: return "surface_sliding";
    case SimulationStatus::kChattering: return "chattering";
    case SimulationStatus::kZeno: return "zeno";
    case SimulationStatus::kBadReset: return "bad_reset";
    case SimulationStatus::kStepTooSmall: return "step_too_small";
    case SimulationStatus::kNonFinite: return "non_finite";
    case SimulationStatus::kTooManySteps: return "too_many_steps";
    case SimulationStatus::kSolverFailure: return "solver_failure";
    case SimulationStatus::kInterrupted: return "interrupted";
  }
  return "?";
}

const char* ToString(EventKind kind) {
  switch (kind) {
    case EventKind::kCrossing: return "crossing";
    case EventKind::kLanding: return "landing";
    case EventKind::kLiftoff: return "liftoff";
    case EventKind::kSurfaceEntry: return "surface_entry";
    case EventKind::kSurfaceExit: return "surface_exit";
  }
  return "?";
}

SimulationCounters& SimulationCounters::operator+=(const SimulationCounters& o) {
  steps += o.steps;
  rhs_evaluations += o.rhs_evaluations;
  jacobian_evaluations += o.jacobian_evaluations;
  root_evaluations += o.root_evaluations;
  restarts += o.restarts;
  events += o.events;
  return *this;
}

void SimulationOptions::Validate() const {
  accuracy.Validate();
  if (!std::isfinite(max_step) || max_step < 0) {
    throw InputError("max_step must be finite and non-negative");
  }
  if (max_steps <= 0) throw InputError("max_steps must be positive");
  if (chatter_events < 2) throw InputError("chatter_events must be at least 2");
  if (!std::isfinite(chatter_window) || !(chatter_window > 0)) {
    throw InputError("chatter_window must be positive");
  }
}

SimulationResult Simulate(const HybridModel& model, const Vector& x0, double t0, double t_end,
                          const SimulationOptions& options) {
  if (!std::isfinite(t0) || !std::isfinite(t_end) || !(t_end > t0)) {
    throw InputError("the end time must be finite and after the start time");
  }
  const auto clock_start = std::chrono::steady_clock::now();
  HybridIntegrator integrator(model, options);
  integrator.Start(t0, x0, t_end - t0);
  while (integrator.Advance(t_end) == HybridIntegrator::Progress::kEvent) {
  }
  SimulationResult result = integrator.TakeResult(t0);
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return result;
}

}  // namespace nsprc

namespace nsprc {

bool IsPhaseReference(const ModelSpec& spec, const Event& event) {
  return IsPhaseReference(spec.phase_reference, event);
}

bool IsPhaseReference(const PhaseReference& ref, const Event& event) {
  if (ref.liftoff_wall >= 0) {
    return event.kind == EventKind::kLiftoff && event.index == ref.liftoff_wall;
  }
  const EventKind kind = ref.sliding_exit ? EventKind::kSurfaceExit : EventKind::kCrossing;
  return event.kind == kind && event.index == ref.surface && event.direction == ref.direction;
}

}  // namespace nsprc
